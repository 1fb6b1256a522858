// The simulation part of the C ABI (mocon.h): model loading, stepping, state.
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "balance.h"
#include "contact_points.h"
#include "mocon.h"
#include "mocon_error.h"
#include "sampler.h"
#include "sim.h"

namespace mocon {

mjModel* compile_mjcf(const std::string& xml, std::string* error) {
  // MuJoCo 2.2.2 loads MJCF from a file name only; a virtual file system
  // holding one file turns the string into one. mjVFS is ~1 MB: heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, (int)xml.size()) != 0) {
    *error = "cannot allocate the in-memory file";
    return nullptr;
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char err[1024] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!m) *error = err[0] ? err : "unknown error";
  return m;
}

int instability_count(const mjData* d) {
  return d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQPOS].number;
}
}  // namespace mocon

namespace {
int state_size(const mjModel* m) { return 1 + m->nq + 2 * m->nv + m->na; }
using mocon::instability_count;
}  // namespace

extern "C" {

const char* mc_version(void) {
  static const std::string v = std::string("mocon 0.1.0 / MuJoCo ") + mj_versionString();
  return v.c_str();
}

const char* mc_mujoco_version(void) { return mj_versionString(); }

mc_sim* mc_sim_from_xml(const char* xml) {
  return mocon::guarded<mc_sim*>(nullptr, [&]() -> mc_sim* {
    if (!xml) return mocon::fail<mc_sim*>(nullptr, "mc_sim_from_xml: xml is NULL");
    const int len = (int)std::strlen(xml);
    if (len == 0) return mocon::fail<mc_sim*>(nullptr, "mc_sim_from_xml: xml is empty");

    std::string error;
    mjModel* m = mocon::compile_mjcf(std::string(xml, len), &error);
    if (!m) return mocon::fail<mc_sim*>(nullptr, "MJCF: " + error);
    auto sim = std::make_unique<mc_sim>();
    sim->m = m;
    sim->d = mj_makeData(m);
    if (!sim->d) return mocon::fail<mc_sim*>(nullptr, "mc_sim_from_xml: mj_makeData failed");
    mj_forward(sim->m, sim->d);
    mocon::clear_error();
    return sim.release();
  });
}

void mc_sim_free(mc_sim* sim) { delete sim; }

void mc_sim_dims(const mc_sim* sim, int* out) {
  const mjModel* m = sim->m;
  out[MC_DIM_NQ] = m->nq;
  out[MC_DIM_NV] = m->nv;
  out[MC_DIM_NA] = m->na;
  out[MC_DIM_NU] = m->nu;
  out[MC_DIM_NBODY] = m->nbody;
  out[MC_DIM_STATE] = state_size(m);
}

int mc_sim_step(mc_sim* sim, int n) {
  return mocon::guarded<int>(-1, [&]() {
    const int before = instability_count(sim->d);
    for (int i = 0; i < n; i++) {
      mj_step(sim->m, sim->d);
      if (instability_count(sim->d) != before) {
        return mocon::fail<int>(-1, "simulation unstable at t=" + std::to_string(sim->d->time) +
                                        " (MuJoCo reset the state)");
      }
    }
    mocon::clear_error();
    return 0;
  });
}

void mc_sim_get_state(const mc_sim* sim, double* out) { mocon::data_to_state(sim->m, sim->d, out); }

int mc_sim_set_state(mc_sim* sim, const double* state) {
  const mjModel* m = sim->m;
  mjData* d = sim->d;
  const int n = state_size(m);
  for (int i = 0; i < n; i++) {
    if (!std::isfinite(state[i])) {
      return mocon::fail<int>(-1, "mc_sim_set_state: value " + std::to_string(i) + " of " +
                                      std::to_string(n) + " is not finite");
    }
  }
  mocon::state_to_data(m, state, d);
  mocon::clear_error();
  return 0;
}

void mc_sim_reset(mc_sim* sim) {
  mj_resetData(sim->m, sim->d);
  mj_forward(sim->m, sim->d);
}

void mc_sim_body_poses(mc_sim* sim, double* out) {
  // mj_step leaves xpos/xquat at the start-of-step configuration; recompute
  // so the poses belong to the qpos the caller sees.
  mj_kinematics(sim->m, sim->d);
  for (int b = 0; b < sim->m->nbody; b++) {
    mju_copy3(out + 7 * b, sim->d->xpos + 3 * b);
    mju_copy4(out + 7 * b + 3, sim->d->xquat + 4 * b);
  }
}

int mc_sim_ncon(const mc_sim* sim) { return sim->d->ncon; }

void mc_sim_com(mc_sim* sim, double* out) {
  mj_kinematics(sim->m, sim->d);
  mj_comPos(sim->m, sim->d);
  mju_copy3(out, sim->d->subtree_com);  // body 0's subtree is the whole model
}

double mc_sim_lowest_point(mc_sim* sim) {
  const mjModel* m = sim->m;
  mjData* d = sim->d;
  mj_kinematics(m, d);
  double lowest = mjMAXVAL;
  for (int g = 0; g < m->ngeom; g++) {
    if (m->geom_bodyid[g] == 0) continue;
    const double* x = d->geom_xpos + 3 * g;
    const double* R = d->geom_xmat + 9 * g;  // row-major: world z row is R[6..8]
    const double* s = m->geom_size + 3 * g;
    double z = x[2];
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE: z -= s[0]; break;
      case mjGEOM_CAPSULE: z -= std::fabs(R[8]) * s[1] + s[0]; break;
      case mjGEOM_BOX: z -= std::fabs(R[6]) * s[0] + std::fabs(R[7]) * s[1] + std::fabs(R[8]) * s[2]; break;
      default: z -= m->geom_rbound[g]; break;
    }
    lowest = std::fmin(lowest, z);
  }
  return lowest;
}

int mc_sim_balance(mc_sim* sim, const double* qacc, const double* window, int n_window, double height, double* out) {
  return mocon::guarded<int>(-1, [&]() {
    const mjModel* m = sim->m;
    if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE) {
      return mocon::fail<int>(-1, "mc_sim_balance: the model's first joint is not a free root");
    }
    for (int i = 0; i < m->nv; i++) {
      if (!std::isfinite(qacc[i])) {
        return mocon::fail<int>(-1, "mc_sim_balance: qacc " + std::to_string(i) + " of " + std::to_string(m->nv) +
                                        " is not finite");
      }
    }
    if (!std::isfinite(height)) return mocon::fail<int>(-1, "mc_sim_balance: height is not finite");
    if (n_window < 0 || (n_window > 0 && !window)) {
      return mocon::fail<int>(-1, "mc_sim_balance: n_window must be >= 0, and window given when it is > 0");
    }
    for (int i = 0; i < n_window * m->nq; i++) {
      if (!std::isfinite(window[i])) {
        return mocon::fail<int>(-1, "mc_sim_balance: window qpos " + std::to_string(i / m->nq) + " value " +
                                        std::to_string(i % m->nq) + " is not finite");
      }
    }
    const mocon::Balance b = mocon::frame_balance(sim->m, sim->d, qacc, window, n_window, mocon::contact_points(m), height);
    out[MC_BALANCE_WEIGHT_SHARE] = b.weight_share;
    out[MC_BALANCE_COP_X] = b.cop[0];
    out[MC_BALANCE_COP_Y] = b.cop[1];
    out[MC_BALANCE_OUTSIDE] = b.outside;
    mocon::clear_error();
    return 0;
  });
}

const char* mc_sim_body_name(const mc_sim* sim, int i) {
  if (i < 0 || i >= sim->m->nbody) return "";
  const char* name = mj_id2name(sim->m, mjOBJ_BODY, i);
  return name ? name : "";
}

}  // extern "C"
