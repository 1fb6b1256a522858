// Kinematic refinement of a reference motion before tracking (Neural MoCon,
// Huang et al., CVPR 2022, supplementary Sec. 1.5, Table 4): per-frame
// character poses (root translation + joint rotations)
// optimised in four stages that differ only in their loss weights, the
// interaction term (penetration and contact from the scene SDF) in the last
// stage only. Kinematics and Jacobians are MuJoCo's (mj_kinematics, mj_comPos,
// mj_jac, mj_jacBody) on the character's own model; updates go through
// mj_integratePos, so quaternions stay on the sphere.
//
// Solver: Gauss-Newton per frame, frames visited in block Gauss-Seidel sweeps
// (alternating forward and backward); each frame's step solves the 57 x 57
// normal equations of every term that contains that frame (the kinetic term
// couples it to its two neighbours on each side, held fixed during the step)
// with a backtracking line search on that frame's exact objective. Every
// accepted step lowers the whole objective, so a stage never gets worse.
//
// Terms, each a sum of squared residuals divided by a scale (the paper gives
// the weights but not the units; docs/scenes.md, "Refinement"):
//   data        positions of the 24 SMPL joints (bodies and toe/hand sites)
//               against the input's, per kDataScale; and each body's world
//               orientation against the input's, as kRotationLever metres per
//               radian (so joints whose position the data cannot see -- head,
//               limb twist -- stay where the input has them, not at the prior)
//   prior       ||W (a - mean)||^2, a the 51 axis-angle values of the movable
//               joints (a Gaussian pose prior, W its whitening matrix)
//   kinetic     second differences of the joint positions, per kKineticScale
//   interaction per contact point of the shapes: min(0, sdf - radius)^2 per
//               kInteractionScale (penetration), and for each foot the input
//               marks as planted (slow, near the scene, the body's lowest
//               part) its clearance^2 (contact: pulls a floating planted
//               foot onto the scene)
#ifndef MOCON_REFINE_H_
#define MOCON_REFINE_H_

#include <array>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "character.h"
#include "contact_points.h"
#include "sdf.h"

namespace mocon {

constexpr double kDataScale = 0.001;        // m: a 1 mm joint offset is a residual of 1
constexpr double kRotationLever = 0.05;     // m per radian of body orientation error
constexpr double kKineticScale = 0.02;      // m per frame^2 (30 Hz): stage 4 smooths above ~6 Hz
constexpr double kInteractionScale = 0.001; // m of penetration or contact gap
constexpr double kContactSpeed = 0.3;       // m/s: a foot slower than this in the input is planted
constexpr double kContactBand = 0.15;       // m: ... if its clearance in the input is below this
constexpr double kContactLowest = 0.02;     // m: ... and within this of the body's lowest point (it bears weight)
constexpr int kPriorDim = 3 * kMovableJoints;

struct RefineWeights {
  double data = 1, prior = 0, kinetic = 0, interaction = 0;
  int sweeps = 10;  // at most; a stage stops early once a sweep gains < 1e-6 of the objective
};

// Unweighted term sums (in the scaled units above) after a stage.
struct RefineTerms {
  double data = 0, prior = 0, kinetic = 0, interaction = 0;
  double total = 0;  // weighted with the stage's weights
  int sweeps = 0;
};

class Refiner {
 public:
  explicit Refiner(const Character& ch);
  ~Refiner();
  Refiner(const Refiner&) = delete;
  Refiner& operator=(const Refiner&) = delete;

  int nq() const { return m_->nq; }

  // Gaussian pose prior: mean (51) and whitening W (51 x 51, row-major).
  bool SetPrior(const double* mean, const double* whitening, std::string* error);

  // Refines frames x nq qpos sampled at fps into out through the stages in
  // order; sdf null means the flat ground z = 0. report gets one RefineTerms
  // per stage.
  bool Run(const double* qpos, int frames, double fps, const std::vector<RefineWeights>& stages, const Sdf* sdf,
           double* out, std::vector<RefineTerms>* report, std::string* error);

 private:
  struct Point {  // one of the 24 SMPL joints: a body origin or a site
    int body = -1, site = -1;
  };
  // Objective of the terms that contain frame t, for the pose qpos; with H
  // and g also its Gauss-Newton Hessian and gradient. Leaves the joint
  // positions of qpos in joints_ (72) and the unweighted terms in *terms.
  // kinetic: include the second differences this frame is part of.
  double FrameObjective(int t, const double* qpos, const RefineWeights& w, bool kinetic, double* H, double* g,
                        RefineTerms* terms);
  // One Gauss-Newton step on frame t, neighbours fixed, kept only if it
  // lowers that frame's objective (backtracking).
  void Step(int t, const RefineWeights& w);
  RefineTerms Totals(const RefineWeights& w);
  void Kinematics(const double* qpos, bool jacobians);
  void JointPosition(int j, double* out) const;
  void JointJacobian(int j, double* jacp);
  double Clearance(const double* x, double* grad) const;
  // planted_ from the input's foot speeds and clearances (frames x 3: left
  // foot, right foot, whole body).
  void ContactFlags(const std::vector<double>& input_clearance);

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  const Sdf* sdf_ = nullptr;
  int frames_ = 0;
  double fps_ = 30;
  Point points_[kSmplJoints];
  std::array<PdJoint, kMovableJoints> pd_{};  // where each movable joint sits in qpos/qvel
  int feet_[2] = {0, 0};  // ankle body ids (the foot boxes)
  std::vector<ContactPoint> contacts_;
  bool has_prior_ = false;
  std::vector<double> prior_mean_, prior_w_;

  // per frame: input joints and body orientations, current qpos and joints
  std::vector<double> target_joints_, target_quats_, q_, x_;
  std::vector<unsigned char> planted_;  // frames x 2 (left, right foot)
  // scratch, allocated once per Run
  std::vector<double> joints_, jac_, jac2_, hess_, grad_, step_, trial_;
};

}  // namespace mocon

#endif  // MOCON_REFINE_H_
