// mocon.h against the core's own constants: the C++ writes records, steps and
// skeletons with its internal constants, TypeScript reads them with the
// header's (web/src/engine/contract.ts is generated from it), so the two must
// be the same numbers. A mismatch fails the build of this test.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../../wasm/src/cost.h"
#include "../../wasm/src/sampler.h"
#include "../../wasm/src/skeleton.h"
#include "mocon.h"

static_assert(mocon::kMovableJoints == MC_MOVABLE_JOINTS, "movable joints");
static_assert(mocon::kSmplJoints == MC_SMPL_JOINTS, "SMPL joints");
static_assert(mocon::kControlStepsPerFrame == MC_CONTROL_STEPS, "control steps per frame");
static_assert(mocon::kRecordOffset == MC_RECORD_OFFSET, "record offset");
static_assert(mocon::kRecordTorques == MC_RECORD_TORQUES, "record torques");
static_assert(mocon::kRecordTerms == MC_RECORD_TERMS, "record cost terms");
static_assert(mocon::kRecordHeader == MC_RECORD_STATE, "record header");
static_assert(sizeof(mocon::CostWeights) == MC_COST_COUNT * sizeof(double), "one weight per cost term");

namespace {

TEST(Contract, ReportsTheHeadersConstants) {
  const std::string json = mc_contract();
  // a sample of names and values as the compiler sees them; the full
  // comparison with TypeScript's copy is tests/unit/contract.test.ts
  EXPECT_NE(json.find("\"MC_RECORD_STATE\":" + std::to_string(MC_RECORD_STATE)), std::string::npos) << json;
  EXPECT_NE(json.find("\"MC_DIMS_COUNT\":" + std::to_string(MC_DIMS_COUNT)), std::string::npos) << json;
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
}

TEST(Contract, RecordIsHeaderThenState) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  ASSERT_NE(ch, nullptr) << mc_last_error();
  mc_sim* sim = mc_sim_from_character(ch);
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  EXPECT_EQ(dims[MC_DIM_STATE], 1 + dims[MC_DIM_NQ] + 2 * dims[MC_DIM_NV] + dims[MC_DIM_NA]);
  mc_sampler* s = mc_sampler_create(ch, 1, 1);
  EXPECT_EQ(mc_sampler_record_size(s), MC_RECORD_STATE + dims[MC_DIM_STATE]);

  // one frame standing, offset 0: each field where the header says
  std::vector<double> start(dims[MC_DIM_STATE]), zeros(MC_TARGET_DOF, 0.0);
  mc_sim_get_state(sim, start.data());
  std::vector<double> quats(MC_STEP_QUATS, 0.0);
  for (int q = 0; q < MC_STEP_QUATS; q += 4) quats[q] = 1;
  const double* qpos = start.data() + MC_STATE_QPOS;
  std::vector<double> qvel(dims[MC_DIM_NV], 0.0);
  ASSERT_EQ(mc_sampler_set_reference(s, qpos, qpos, qvel.data(), quats.data()), 0) << mc_last_error();
  ASSERT_EQ(mc_sampler_set_starts(s, 1, start.data(), zeros.data(), zeros.data()), 0) << mc_last_error();
  double cost = 0;
  std::vector<double> rec(mc_sampler_record_size(s));
  ASSERT_EQ(mc_sampler_run(s, 1, 1, 0, 1, 1, &cost, rec.data()), 1);
  EXPECT_EQ(rec[MC_RECORD_SAMPLE], 0);
  EXPECT_EQ(rec[MC_RECORD_START], 0);
  EXPECT_EQ(rec[MC_RECORD_COST], cost);
  for (int i = 0; i < MC_TARGET_DOF; i++) EXPECT_EQ(rec[MC_RECORD_OFFSET + i], 0) << i;
  EXPECT_NEAR(rec[MC_RECORD_STATE + MC_STATE_TIME], start[MC_STATE_TIME] + MC_CONTROL_STEPS / 240.0, 1e-12);

  mc_sampler_free(s);
  mc_sim_free(sim);
  mc_character_free(ch);
}

}  // namespace
