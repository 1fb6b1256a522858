// The kinematic refinement part of the C ABI (mocon.h): create, pose prior, run.
#include <memory>
#include <string>
#include <vector>

#include "mocon.h"
#include "mocon_error.h"
#include "refine.h"
#include "sdf.h"
#include "sim.h"

struct mc_refine {
  std::unique_ptr<mocon::Refiner> r;
};

extern "C" {

mc_refine* mc_refine_create(const mc_character* ch) {
  return mocon::guarded<mc_refine*>(nullptr, [&]() -> mc_refine* {
    if (!ch) return mocon::fail<mc_refine*>(nullptr, "mc_refine_create: character is NULL");
    auto out = new mc_refine{std::make_unique<mocon::Refiner>(*ch->ch)};
    mocon::clear_error();
    return out;
  });
}

void mc_refine_free(mc_refine* r) { delete r; }

int mc_refine_set_pose_prior(mc_refine* r, const double* mean, const double* whitening) {
  std::string error;
  if (!r->r->SetPrior(mean, whitening, &error)) return mocon::fail(-1, error);
  mocon::clear_error();
  return 0;
}

int mc_refine_run(mc_refine* r, const double* qpos, int frames, double fps, const double* stages, int n_stages,
                  const mc_sdf* sdf, double* out, double* report) {
  return mocon::guarded<int>(-1, [&]() -> int {
    if (n_stages < 1 || n_stages > 16) {
      return mocon::fail(-1, "refine: 1..16 stages expected, got " + std::to_string(n_stages));
    }
    std::vector<mocon::RefineWeights> w(n_stages);
    for (int s = 0; s < n_stages; s++) {
      const double* row = stages + s * MC_REFINE_STAGE_COUNT;
      const double sweeps = row[MC_REFINE_SWEEPS];
      if (!(sweeps >= 0 && sweeps <= 1000 && sweeps == (int)sweeps)) {
        return mocon::fail(-1, "refine: stage " + std::to_string(s + 1) + " sweeps must be a whole number 0..1000");
      }
      w[s] = {row[MC_REFINE_W_DATA], row[MC_REFINE_W_PRIOR], row[MC_REFINE_W_KINETIC], row[MC_REFINE_W_INTERACTION],
              (int)sweeps};
    }
    std::vector<mocon::RefineTerms> terms;
    std::string error;
    if (!r->r->Run(qpos, frames, fps, w, sdf ? sdf->sdf.get() : nullptr, out, &terms, &error)) {
      return mocon::fail(-1, error);
    }
    for (int s = 0; s < n_stages; s++) {
      double* o = report + s * MC_REFINE_REPORT_COUNT;
      o[MC_REFINE_R_DATA] = terms[s].data;
      o[MC_REFINE_R_PRIOR] = terms[s].prior;
      o[MC_REFINE_R_KINETIC] = terms[s].kinetic;
      o[MC_REFINE_R_INTERACTION] = terms[s].interaction;
      o[MC_REFINE_R_TOTAL] = terms[s].total;
      o[MC_REFINE_R_SWEEPS] = terms[s].sweeps;
    }
    mocon::clear_error();
    return 0;
  });
}

}  // extern "C"
