// Tracking cost of a simulated end state against the reference frame
// (SamCon-style terms, see docs/tracking.md for the weights and sources).
// Reference features are computed once per frame; scoring a state
// allocates nothing (it runs once per sample).
#ifndef MOCON_COST_H_
#define MOCON_COST_H_

#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "character.h"

namespace mocon {

struct CostWeights {
  double pose = 2.0;      // joint orientations (+0.1 x angular velocities)
  double root = 5.0;      // root orientation (+0.1 x angular velocity)
  double effector = 20.0; // hands and feet: height, and position relative to the root
  double balance = 50.0;  // horizontal (CoM - end effector), sim vs reference, / 1.65 m
  double com = 20.0;      // centre-of-mass position (+0.1 x velocity)
  double stance = 0.0;    // horizontal slip over the frame of each foot the reference has planted (off by default)
};

// one weight, and one unweighted term in a record, per cost term
constexpr int kCostTerms = 6;
static_assert(sizeof(CostWeights) == kCostTerms * sizeof(double), "a weight per cost term");

constexpr int kEffectors = 4;  // left/right ankle, left/right wrist bodies

// What a state is compared against: the reference's kinematic features.
struct CostReference {
  std::vector<double> qpos, qvel;           // nq, nv
  std::array<double, 3> com{}, com_vel{};
  std::array<double, 3 * kEffectors> effector{};  // world positions
  std::array<double, 3> root{};                   // pelvis world position
  // 1 for each foot (left, right) the reference has planted at this frame
  // (contact labels, web/src/tracking/contacts.ts): the stance term's feet
  std::array<double, 2> planted{};
};

// Where the feet (left, right ankle bodies) were, horizontally, when a sample
// started: x, y of each. The stance term is their slip from there.
using FeetStart = std::array<double, 4>;

// Scratch and body ids, made once per model.
class CostModel {
 public:
  CostModel(const mjModel* m, const std::array<PdJoint, kMovableJoints>& pd);

  // Reference features of qpos (velocities given, CoM velocity from the
  // difference to the previous frame's qpos over dt). Uses `scratch`.
  void Reference(const mjModel* m, mjData* scratch, const double* qpos_prev, const double* qpos,
                 const double* qvel, double dt, CostReference* out) const;

  // Cost of the state in d (positions and velocities current; kinematics
  // are recomputed here), for a sample whose feet started at `feet`.
  // Per-term values go to `terms` if not null.
  double Score(const mjModel* m, mjData* d, const CostReference& ref, const CostWeights& w, const FeetStart& feet,
               double* terms) const;

  // The feet's horizontal positions in d's current kinematics (d->xpos).
  void Feet(const mjData* d, FeetStart* out) const;

 private:
  void Features(const mjModel* m, mjData* d, double* com, double* effector, double* root) const;

  std::array<PdJoint, kMovableJoints> pd_;
  std::array<double, kMovableJoints> joint_weight_{};
  std::array<int, kEffectors> effector_body_{};
  int root_body_ = 1;
  mutable std::vector<double> jac_;  // 3 x nv, CoM Jacobian scratch
};

}  // namespace mocon

#endif  // MOCON_COST_H_
