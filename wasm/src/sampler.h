// Sampling-based motion control, one 30 Hz frame at a time (Neural MoCon,
// Huang et al., CVPR 2022, supplementary Sec. 1.4):
// from K saved start states, draw target-pose offsets around the reference,
// simulate each for one frame (8 control steps of 1/240 s, PD recomputed at
// each), score the end state, keep the best. A small class with a fixed cycle
// (as MuJoCo MPC's planners): construct (allocates everything once) ->
// SetReference -> SetStarts -> Run (the hot loop, allocation-free), repeated
// per frame. One Sampler per worker; workers split the sample ids.
#ifndef MOCON_SAMPLER_H_
#define MOCON_SAMPLER_H_

#include <cstdint>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "character.h"
#include "cost.h"

namespace mocon {

constexpr int kControlStepsPerFrame = 8;  // 240 Hz control / 30 Hz frames

// One kept sample, written into a flat record (see Sampler::RecordSize):
//   [0] sample id  [1] start index  [2] cost  [3] left-foot contacts
//   [4] right-foot contacts  [5] contacts of other bodies with the floor
//   [6 .. 6+51)   offset (axis-angle, after clamping to Table 3)
//   [57 .. 57+51) PD torques of the last control step
//   [108 .. 108+6) cost terms (pose, root, effector, balance, com, stance)
//   [114 ..)      end state (mc_sim state layout)
// mocon.h's MC_RECORD_* say the same to TypeScript (tests/native/contract_test.cc).
constexpr int kRecordOffset = 6;
constexpr int kRecordTorques = kRecordOffset + 3 * kMovableJoints;
constexpr int kRecordTerms = kRecordTorques + 3 * kMovableJoints;
constexpr int kRecordHeader = kRecordTerms + kCostTerms;

// Where the time of Run goes, summed over its samples while a profile is set
// (the benchmark's profile; none by default, and then each phase boundary
// costs one test of a null pointer). Seconds.
struct SamplerProfile {
  long samples = 0;
  double draw = 0;  // offsets: counter-based normals, clamping, axis-angle to quaternions
  double load = 0;  // the start state into mjData
  double pd = 0;    // PD targets and torques of the control steps
  double step = 0;  // mj_step
  double cost = 0;  // instability check and tracking cost
  double keep = 0;  // records and the sorted best-`keep` list
  // MuJoCo's own phase timers (mjTIMER_*) over the same steps, through mjcb_time
  double mujoco[mjNTIMER] = {};
  // contacts at the end of each sample, with the world's geoms and between
  // the character's bodies; self_pairs[b1 * nbody + b2] (b1 < b2) by body pair
  long world_contacts = 0, self_contacts = 0;
  std::vector<long> self_pairs;
};

class Sampler {
 public:
  // max_starts / max_keep bound the buffers allocated here.
  Sampler(const Character& ch, int max_starts, int max_keep);
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  int state_size() const { return state_size_; }
  int record_size() const { return kRecordHeader + state_size_; }
  int starts() const { return starts_; }
  const mjModel* model() const { return m_; }

  // The frame to reach: reference qpos at the previous and the target frame
  // (CoM velocity by difference), reference qvel at the target, and the PD
  // reference of each of the 8 control steps: 8 x 17 joint quaternions
  // (the 240 Hz interpolation, slerped between the two frames).
  bool SetReference(const double* qpos_prev, const double* qpos, const double* qvel, const double* step_quats,
                    std::string* error);

  // Which feet (left, right) the reference has planted at the frame to
  // reach, for the stance term; none until set. Kept until the next call.
  void SetPlanted(bool left, bool right) { ref_.planted = {left ? 1.0 : 0.0, right ? 1.0 : 0.0}; }

  // K start states (mc_sim layout) and, per start state, the sampling
  // distribution of the 51-D offset: mean and standard deviation.
  bool SetStarts(int k, const double* states, const double* mean, const double* std, std::string* error);

  // Evaluates sample ids [first, first + count): sample s starts from state
  // s mod K; its offset is mean + std * N(0, 1) keyed by (seed, frame, s),
  // clamped to Table 3. costs[i] is the cost of sample first + i (+inf if
  // the simulation went unstable). The best `keep` samples of this batch are
  // written to `records` (keep x record_size), best first; returns how many.
  int Run(uint64_t seed, int frame, int first, int count, int keep, double* costs, double* records);

  // CMA-ES on this frame's cost from start state `start` (the paper's Sec. 1.2): the
  // search runs over the 51-D offset inside the Table 3 bounds, from mean 0
  // with step size sigma0. Writes the final mean and per-coordinate standard
  // deviation (51 each) and the best sample as a record; returns the number
  // of rollouts it took.
  long Optimize(int start, uint64_t seed, int frame, int generations, int population, double sigma0, double* mean,
                double* std, double* record);

  CostWeights weights;

  // Starts adding Run's phase times into *p (MuJoCo's timers too: this sets
  // the process-wide mjcb_time); nullptr stops. Benchmarks only.
  void SetProfile(SamplerProfile* p);

 private:
  // Adds the time since the previous lap to a field of the profile, if any.
  void Lap(double SamplerProfile::*field);
  void CountContacts();

  double Rollout(uint64_t seed, int frame, int sample, double* offset);
  // Simulates one frame from start state `start` with a given (in-bounds) offset.
  double Simulate(int start, const double* offset);
  void WriteRecord(int sample, int start, double cost, const double* offset, double* rec);

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjData* scratch_ = nullptr;
  std::array<PdJoint, kMovableJoints> pd_{};
  bool mujoco_damps_ = true;
  bool target_velocity_ = true;
  int substeps_ = 1;
  int state_size_ = 0;
  int max_starts_, max_keep_;
  CostModel cost_;
  CostReference ref_;

  // per frame
  std::vector<double> step_quats_;  // 8 x 17 x 4
  int starts_ = 0;
  std::vector<double> start_states_, mean_, std_;
  // per sample scratch
  std::vector<double> offset_, targets_, torques_, terms_;
  FeetStart feet_start_{};
  std::vector<int> left_foot_geoms_, right_foot_geoms_;
  // Run's best-`keep` list: max_keep records, and their order by cost
  std::vector<double> slots_;
  std::vector<size_t> order_;
  std::vector<double> lower_, upper_;  // Table 3 bounds, 51 each
  SamplerProfile* profile_ = nullptr;
  double lap_ = 0;
};

// Copies a flat state (mc_sim layout) into d / out of d.
void state_to_data(const mjModel* m, const double* state, mjData* d);
void data_to_state(const mjModel* m, const mjData* d, double* state);

}  // namespace mocon

#endif  // MOCON_SAMPLER_H_
