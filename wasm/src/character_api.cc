// The character part of the C ABI (mocon.h): build, describe, simulate with PD.
#include <cmath>
#include <memory>
#include <string>

#include "character.h"
#include "mocon.h"
#include "mocon_error.h"
#include "pd.h"
#include "sim.h"

namespace {

mocon::CharacterOptions options_from(const double* o) {
  mocon::CharacterOptions opt;
  if (!o) return opt;
  opt.total_mass = o[MC_OPT_TOTAL_MASS];
  opt.friction = o[MC_OPT_FRICTION];
  opt.rolling_friction = o[MC_OPT_ROLLING_FRICTION];
  opt.substeps = std::isfinite(o[MC_OPT_SUBSTEPS]) ? (int)o[MC_OPT_SUBSTEPS] : 0;
  opt.implicit_damping = o[MC_OPT_IMPLICIT_DAMPING] != 0;
  opt.gain_scale = o[MC_OPT_GAIN_SCALE];
  opt.target_velocity = o[MC_OPT_TARGET_VELOCITY] != 0;
  opt.solver_iterations = std::isfinite(o[MC_OPT_SOLVER_ITERATIONS]) ? (int)o[MC_OPT_SOLVER_ITERATIONS] : 0;
  opt.self_contacts = o[MC_OPT_SELF_CONTACTS] != 0;
  opt.damping_in_mass = o[MC_OPT_DAMPING_IN_MASS] != 0;
  opt.force_scale = o[MC_OPT_FORCE_SCALE];
  return opt;
}

}  // namespace

extern "C" {

void mc_character_default_options(double* out) {
  const mocon::CharacterOptions d;
  out[MC_OPT_TOTAL_MASS] = d.total_mass;
  out[MC_OPT_FRICTION] = d.friction;
  out[MC_OPT_ROLLING_FRICTION] = d.rolling_friction;
  out[MC_OPT_SUBSTEPS] = d.substeps;
  out[MC_OPT_IMPLICIT_DAMPING] = d.implicit_damping ? 1 : 0;
  out[MC_OPT_GAIN_SCALE] = d.gain_scale;
  out[MC_OPT_TARGET_VELOCITY] = d.target_velocity ? 1 : 0;
  out[MC_OPT_SOLVER_ITERATIONS] = d.solver_iterations;
  out[MC_OPT_SELF_CONTACTS] = d.self_contacts ? 1 : 0;
  out[MC_OPT_DAMPING_IN_MASS] = d.damping_in_mass ? 1 : 0;
  out[MC_OPT_FORCE_SCALE] = d.force_scale;
}

}  // extern "C"

namespace mocon {
mc_character* build_character_handle(const double* joints, int n_values, const double* options,
                                     std::shared_ptr<const Scene> scene) {
  return mocon::guarded<mc_character*>(nullptr, [&]() -> mc_character* {
    mocon::Skeleton sk = mocon::neutral_skeleton();
    if (joints) {
      if (n_values != 3 * mocon::kSmplJoints) {
        return mocon::fail<mc_character*>(nullptr, "skeleton: expected 72 values (24 joints x 3), got " +
                                                       std::to_string(n_values));
      }
      for (int j = 0; j < mocon::kSmplJoints; j++) {
        sk.joints[j] = {joints[3 * j], joints[3 * j + 1], joints[3 * j + 2]};
      }
    }
    std::string error;
    mocon::CharacterOptions opt = options_from(options);
    opt.scene = std::move(scene);
    auto ch = mocon::build_character(sk, opt, &error);
    if (!ch) return mocon::fail<mc_character*>(nullptr, error);
    mocon::clear_error();
    return new mc_character{std::move(ch)};
  });
}
}  // namespace mocon

extern "C" {

mc_character* mc_character_build(const double* joints, int n_values, const double* options) {
  return mocon::build_character_handle(joints, n_values, options, nullptr);
}

void mc_character_free(mc_character* ch) { delete ch; }

const char* mc_character_mjcf(const mc_character* ch) { return ch->ch->mjcf.c_str(); }
const char* mc_character_json(const mc_character* ch) { return ch->ch->json.c_str(); }

void mc_character_rest_joints(const mc_character* ch, double* out) {
  for (int j = 0; j < mocon::kSmplJoints; j++) {
    for (int k = 0; k < 3; k++) out[3 * j + k] = ch->ch->rest.joints[j][k];
  }
}

mc_sim* mc_sim_from_character(const mc_character* ch) {
  return mocon::guarded<mc_sim*>(nullptr, [&]() -> mc_sim* {
    auto sim = std::make_unique<mc_sim>();
    sim->m = mj_copyModel(nullptr, ch->ch->model);
    sim->d = mj_makeData(sim->m);
    sim->has_pd = true;
    sim->pd = ch->ch->pd;
    sim->mujoco_damps = mocon::mujoco_damps_joints(ch->ch->options);
    sim->substeps = ch->ch->options.substeps;
    for (int i = 0; i < mocon::kMovableJoints; i++) {
      sim->target_quats[4 * i] = 1;  // rest pose
    }
    mj_forward(sim->m, sim->d);
    mocon::clear_error();
    return sim.release();
  });
}

int mc_sim_set_pd_targets(mc_sim* sim, const double* axis_angle) {
  if (!sim->has_pd) return mocon::fail(-1, "mc_sim_set_pd_targets: this sim has no character");
  for (int i = 0; i < MC_TARGET_DOF; i++) {
    if (!std::isfinite(axis_angle[i])) {
      return mocon::fail(-1, "mc_sim_set_pd_targets: target " + std::to_string(i) + " (joint " +
                                 mocon::kSmplNames[mocon::kMovableSmpl[i / 3]] + ") is not finite");
    }
  }
  mocon::pd_targets_from_axis_angle(axis_angle, sim->target_quats.data());
  mocon::clear_error();
  return 0;
}

int mc_sim_control_step(mc_sim* sim, int n) {
  if (!sim->has_pd) return mocon::fail(-1, "mc_sim_control_step: this sim has no character");
  return mocon::guarded<int>(-1, [&]() {
    const int before = mocon::instability_count(sim->d);
    for (int i = 0; i < n; i++) {
      mocon::pd_control_step(sim->m, sim->d, sim->pd.data(), sim->target_quats.data(), sim->mujoco_damps,
                             sim->substeps, sim->pd_torques.data());
      if (mocon::instability_count(sim->d) != before) {
        return mocon::fail<int>(-1, "simulation unstable at t=" + std::to_string(sim->d->time) +
                                        " (MuJoCo reset the state)");
      }
    }
    mocon::clear_error();
    return 0;
  });
}

void mc_sim_pd_torques(const mc_sim* sim, double* out) {
  for (int i = 0; i < MC_TARGET_DOF; i++) out[i] = sim->pd_torques[i];
}

}  // extern "C"
