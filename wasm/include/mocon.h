// mocon.h: the one C ABI between the C++ core and TypeScript.
//
// Every function here is exported from the wasm module (see wasm/exports.txt,
// which lists them with a leading underscore) and linked directly by the
// native tests and tools. Rules that hold for every function:
//   - Nothing aborts the module. A call that fails returns NULL or a negative
//     int and leaves a message for mc_last_error(); the module stays usable.
//   - Arrays are flat, caller-allocated double buffers; sizes come from
//     mc_sim_dims(). The core never keeps a pointer the caller passed in.
//   - Quaternions are MuJoCo order (w, x, y, z); world frame z-up, metres.
#ifndef MOCON_H_
#define MOCON_H_

#ifdef __cplusplus
extern "C" {
#endif

// ---- module ----------------------------------------------------------------

// "mocon <ours> / MuJoCo <version>", e.g. "mocon 0.1.0 / MuJoCo 2.2.2".
const char* mc_version(void);

// MuJoCo's own version string, e.g. "2.2.2".
const char* mc_mujoco_version(void);

// Message of the most recent failed call (or warning) in this module
// instance; "" when the last call succeeded.
const char* mc_last_error(void);

// ---- simulation: one mjModel + one mjData -------------------------------------

typedef struct mc_sim mc_sim;

// Compiles an MJCF document held in memory. Returns NULL on any error (XML
// syntax, unknown element, compiler error) with the compiler's message in
// mc_last_error().
mc_sim* mc_sim_from_xml(const char* xml);

void mc_sim_free(mc_sim* sim);

// Sizes, written to out[0..MC_DIMS_COUNT): see the enum for the order.
enum {
  MC_DIM_NQ = 0,      // generalised positions
  MC_DIM_NV,          // degrees of freedom
  MC_DIM_NA,          // actuator activations
  MC_DIM_NU,          // actuators
  MC_DIM_NBODY,       // bodies, world body included
  MC_DIM_STATE,       // length of the flat state, see mc_sim_get_state
  MC_DIMS_COUNT
};
void mc_sim_dims(const mc_sim* sim, int* out);

// Advances n steps of mj_step. Returns 0, or -1 if MuJoCo reported an
// instability (it then resets the data itself; the message says which
// warning and at what time).
int mc_sim_step(mc_sim* sim, int n);

// Full physics state as one flat array of MC_DIM_STATE doubles:
//   [time, qpos (nq), qvel (nv), act (na), qacc_warmstart (nv)]
// The solver's warm start is part of it so that continuing from a restored
// state gives the same bits as never having stopped.
void mc_sim_get_state(const mc_sim* sim, double* out);

// Restores a state from mc_sim_get_state. Returns -1, changing nothing, if
// any value is NaN or infinite.
int mc_sim_set_state(mc_sim* sim, const double* state);

// Resets to the model's reference configuration (qpos0, zero velocity).
void mc_sim_reset(mc_sim* sim);

// World pose of every body for the current qpos: nbody x 7 doubles,
// (x, y, z, qw, qx, qy, qz). Body 0 is the world.
void mc_sim_body_poses(mc_sim* sim, double* out);

// Number of active contacts after the last step.
int mc_sim_ncon(const mc_sim* sim);

// Name of body i ("" if unnamed or out of range); valid until mc_sim_free.
const char* mc_sim_body_name(const mc_sim* sim, int i);

#ifdef __cplusplus
}  // extern "C"
#endif

#endif  // MOCON_H_
