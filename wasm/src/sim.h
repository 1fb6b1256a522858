// What an mc_sim handle is (internal to the core; mocon.h keeps it opaque):
// one mjModel + mjData, and for a character its PD controller.
#ifndef MOCON_SIM_H_
#define MOCON_SIM_H_

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "character.h"

struct mc_sim {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  // set when the sim was made from a character
  bool has_pd = false;
  std::array<mocon::PdJoint, mocon::kMovableJoints> pd{};
  std::array<double, 4 * mocon::kMovableJoints> target_quats{};
  std::array<double, 3 * mocon::kMovableJoints> pd_torques{};  // of the last control step
  bool mujoco_damps = true;  // MuJoCo's joint damping carries Kd (character.h mujoco_damps_joints)
  int substeps = 1;

  ~mc_sim() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// What an mc_character handle is.
struct mc_character {
  std::unique_ptr<mocon::Character> ch;
};

namespace mocon {
// Compiles MJCF held in memory; nullptr with MuJoCo's message on failure.
mjModel* compile_mjcf(const std::string& xml, std::string* error);

// Counts the warnings that mean the simulation blew up (MuJoCo then resets
// the data itself, so callers must be told).
int instability_count(const mjData* d);

// mc_character_build with the character standing in a scene (null: the flat
// ground plane).
mc_character* build_character_handle(const double* joints, int n_values, const double* options,
                                     std::shared_ptr<const Scene> scene);
}  // namespace mocon

#endif  // MOCON_SIM_H_
