// The physical character (Neural MoCon, Huang et al., CVPR 2022,
// supplementary Sec. 1.1, Tables 1-2): an MJCF body generated
// from an SMPL skeleton, compiled by MuJoCo, plus the PD table the controller
// needs. Built once per shape; every simulation of that shape copies its model.
#ifndef MOCON_CHARACTER_H_
#define MOCON_CHARACTER_H_

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "skeleton.h"
#include "scene.h"

namespace mocon {

constexpr int kMovableJoints = 17;  // ball joints, 51 target DoF

// SMPL indices of the movable joints, in the order of every 51-D target pose
// (SMPL order with pelvis, feet, wrists and hands left out).
extern const int kMovableSmpl[kMovableJoints];

struct CharacterOptions {
  double total_mass = 53.5;       // Table 2, the same for every shape
  double friction = 0.9;          // Table 2, lateral (sliding) friction
  double rolling_friction = 0.0;  // metres; > 0 switches contacts to condim 6
  int substeps = 1;               // MuJoCo steps per 1/240 s control step (Table 2's NumSubSteps is 2; docs/character.md)
  bool implicit_damping = true;   // Kd as joint damping, integrated implicitly
  double gain_scale = 1.0;        // multiplies Table 1's Kp and Kd (not the force limits)
  bool target_velocity = true;    // sampler: Kd acts on the velocity error against the reference's
  int solver_iterations = 10;     // PGS iterations per MuJoCo step (Table 2 NumSolverIterations)
  double solver_tolerance = 1e-8; // PGS stops early below this improvement (MuJoCo's default)
  bool self_contacts = true;      // false: the body's geoms touch only the world's (floor, scene)
  bool damping_in_mass = false;   // implicit Kd as armature h*Kd instead of MuJoCo's joint damping (docs/character.md)
  double force_scale = 1.0;       // multiplies Table 1's force limits (the PD torque's clamp)
  std::shared_ptr<const Scene> scene;  // world geoms; none: the flat ground plane at z = 0
};

// Whether MuJoCo damps the joints itself (dof_damping), so that PD control
// adds Kd * qvel back to its explicit torque (pd.cc).
inline bool mujoco_damps_joints(const CharacterOptions& o) { return o.implicit_damping && !o.damping_in_mass; }

// One row per movable joint: where it sits in qpos/qvel, its Table 1 gains
// and the Table 3 sampling bounds of its axis-angle offset.
struct PdJoint {
  int smpl;
  int qposadr;
  int dofadr;
  double kp, kd, force_limit;
  double lower[3], upper[3];  // radians, per axis x, y, z
};

struct Character {
  Skeleton rest;  // symmetrised joints the body was built on (SMPL frame)
  CharacterOptions options;
  std::string mjcf;
  std::string json;  // description for the viewer, see character.cc
  std::array<PdJoint, kMovableJoints> pd;
  mjModel* model = nullptr;
  ~Character() {
    if (model) mj_deleteModel(model);
  }
};

// Builds and compiles the character. On failure returns nullptr and says why
// in *error (bad skeleton, or MuJoCo's compiler message).
std::unique_ptr<Character> build_character(const Skeleton& skeleton, const CharacterOptions& options,
                                           std::string* error);

}  // namespace mocon

#endif  // MOCON_CHARACTER_H_
