// mocon.h: the one C ABI between the C++ core and TypeScript.
//
// This header is the only place the contract is written down. Every function
// declared here is exported from the wasm module and linked directly by the
// native tests and tools; every size, index and layout TypeScript needs is an
// enum constant here, never a bare number on either side.
// scripts/gen-contract.mjs reads this file: wasm/CMakeLists.txt takes the
// export list and mc_contract() from it, scripts/build-core.sh writes
// web/src/engine/mc.ts (MC.*) and contract.ts (the exports' types) from it.
// So keep to what that reader knows: enum constants named MC_* whose values are integer
// expressions of earlier ones, typedef'd structs, and function declarations
// whose types are int / double / char / void, mc_ structs, or pointers.
// tests/unit/contract.test.ts fails when the two sides disagree.
//
// Rules that hold for every function:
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

// Every enum constant of this header as the compiler evaluated it, a JSON
// object {"MC_NAME": value, ...} in header order (generated from this file at
// build time), and the 32-bit FNV-1a hash of that text: the TypeScript side
// compares the hash with its own at load, the tests compare the constants.
const char* mc_contract(void);
int mc_contract_hash(void);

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

// Full physics state as one flat array of MC_DIM_STATE = 1 + nq + 2 nv + na
// doubles: [time, qpos (nq), qvel (nv), act (na), qacc_warmstart (nv)].
// The solver's warm start is part of it so that continuing from a restored
// state gives the same bits as never having stopped.
enum {
  MC_STATE_TIME = 0,  // simulated time, seconds
  MC_STATE_QPOS,      // qpos starts here; qvel at MC_STATE_QPOS + nq
};
void mc_sim_get_state(const mc_sim* sim, double* out);

// Restores a state from mc_sim_get_state. Returns -1, changing nothing, if
// any value is NaN or infinite.
int mc_sim_set_state(mc_sim* sim, const double* state);

// Resets to the model's reference configuration (qpos0, zero velocity).
void mc_sim_reset(mc_sim* sim);

// World pose of every body for the current qpos: nbody x MC_BODY_POSE
// doubles, (x, y, z, qw, qx, qy, qz). Body 0 is the world.
enum { MC_BODY_POSE = 7 };
void mc_sim_body_poses(mc_sim* sim, double* out);

// Number of active contacts after the last step.
int mc_sim_ncon(const mc_sim* sim);

// Name of body i ("" if unnamed or out of range); valid until mc_sim_free.
const char* mc_sim_body_name(const mc_sim* sim, int i);

// ---- physical character (Neural MoCon, Huang et al., CVPR 2022, supplementary
// ---- Sec. 1.1, Tables 1-3) ------------------------------------------------------

typedef struct mc_character mc_character;

// Build options: a flat array of MC_OPT_COUNT doubles, indexed as below.
enum {
  MC_OPT_TOTAL_MASS = 0,     // kg, default 53.5 (Table 2)
  MC_OPT_FRICTION,           // sliding friction, default 0.9 (Table 2)
  MC_OPT_ROLLING_FRICTION,   // metres; > 0 uses condim 6 contacts; default 0 (see docs/character.md)
  MC_OPT_SUBSTEPS,           // MuJoCo steps per 1/240 s control step, default 1 (Table 2 has 2; see docs/character.md)
  MC_OPT_IMPLICIT_DAMPING,   // 1: Kd as implicit joint damping (default), 0: fully explicit PD
  MC_OPT_GAIN_SCALE,         // multiplies every Kp and Kd of Table 1, default 1 (see docs/character.md)
  MC_OPT_TARGET_VELOCITY,    // 1: when tracking, Kd damps the velocity error against the reference's (default), 0: the velocity
  MC_OPT_SOLVER_ITERATIONS,  // PGS iterations per MuJoCo step, 1..1000, default 10 (Table 2)
  MC_OPT_SELF_CONTACTS,      // 1: the body's links collide with each other too (default), 0: only with the world's geoms
  MC_OPT_DAMPING_IN_MASS,    // with implicit damping, 1: h*Kd is joint armature (the solve sees it, one factorisation a step), 0: MuJoCo joint damping (default)
  MC_OPT_FORCE_SCALE,        // multiplies every force limit of Table 1, default 1 (see docs/character.md)
  MC_OPT_COUNT
};
void mc_character_default_options(double* out);

// Number of movable (ball) joints and of target-pose values (3 per joint).
enum { MC_MOVABLE_JOINTS = 17, MC_TARGET_DOF = 3 * MC_MOVABLE_JOINTS };

// SMPL joints a skeleton gives, and its values (x y z each).
enum { MC_SMPL_JOINTS = 24, MC_SMPL_VALUES = 3 * MC_SMPL_JOINTS };

// Builds a character from 24 SMPL joint locations (n_values must be
// MC_SMPL_VALUES: x y z per joint, SMPL order, SMPL T-pose frame, +y up, metres), or from the
// built-in neutral skeleton when joints is NULL. options may be NULL
// (defaults). Returns NULL, creating nothing, on a bad skeleton (non-finite,
// zero-length bone, wrong count) or bad options; mc_last_error() says which.
mc_character* mc_character_build(const double* joints, int n_values, const double* options);

void mc_character_free(mc_character* ch);

// The generated MJCF, and the JSON description for the viewer (bodies,
// geoms, joints in target-pose order with gains and bounds, sites).
// Valid until mc_character_free.
const char* mc_character_mjcf(const mc_character* ch);
const char* mc_character_json(const mc_character* ch);

// The symmetrised rest joints the body was built on: MC_SMPL_VALUES doubles, SMPL frame.
void mc_character_rest_joints(const mc_character* ch, double* out);

// A simulation of the character with its PD controller, standing in the
// rest pose with PD targets at the rest pose. Independent of ch afterwards.
mc_sim* mc_sim_from_character(const mc_character* ch);

// PD targets: MC_TARGET_DOF doubles, axis-angle per movable joint in its
// local (parent-relative, SMPL) frame, in the order of the JSON's "joints".
// Returns -1 (changing nothing) if the sim has no character or a value is
// not finite.
int mc_sim_set_pd_targets(mc_sim* sim, const double* axis_angle);

// n control steps of 1/240 s: PD torques recomputed from the current state at
// every one. Returns 0, or -1 on an instability (as mc_sim_step).
int mc_sim_control_step(mc_sim* sim, int n);

// The PD torques applied in the last control step: MC_TARGET_DOF doubles.
void mc_sim_pd_torques(const mc_sim* sim, double* out);

// Lowest world z of the character's (or any model's) geometry for the
// current qpos, world geoms excluded: the true lowest body point.
double mc_sim_lowest_point(mc_sim* sim);

// Centre of mass of the whole model for the current qpos (3 doubles, world).
void mc_sim_com(mc_sim* sim, double* out);

// Dynamic balance (the zero-moment-point test) of the current qpos and qvel
// with the acceleration qacc (nv doubles), on a flat floor at z = 0: the
// ground wrench the motion needs (inverse dynamics, contacts off) and where
// its centre of pressure lies against the support, the convex hull of the
// body's contact points within `height` of the floor in the current qpos
// and in the n_window qpos of `window` (n_window x nq; e.g. the frames the
// accelerations were differenced over, whose feet may differ). out,
// MC_BALANCE_COUNT doubles: see the enum. The current qpos is kept.
// Returns -1 (out unchanged) if a value is not finite, n_window < 0, or the
// model's first joint is not a free root.
enum {
  MC_BALANCE_WEIGHT_SHARE = 0,  // vertical ground force needed / body weight
  MC_BALANCE_COP_X,             // centre of pressure on z = 0, world
  MC_BALANCE_COP_Y,
  MC_BALANCE_OUTSIDE,           // its distance from the support (m): 0 on it; +inf: no support;
                                // NaN: less than a tenth of the weight is needed (a hop)
  MC_BALANCE_COUNT
};
int mc_sim_balance(mc_sim* sim, const double* qacc, const double* window, int n_window, double height, double* out);

// ---- sampler: sampling-based control, one 30 Hz frame at a time (Sec. 1.4) ----

typedef struct mc_sampler mc_sampler;

// A sampler for one character, with its own model copy and buffers for up
// to max_starts start states and max_keep kept samples per run.
mc_sampler* mc_sampler_create(const mc_character* ch, int max_starts, int max_keep);
void mc_sampler_free(mc_sampler* s);

// Control steps of 1/240 s per 30 Hz frame, and the PD reference of one
// frame: a quaternion (w x y z) per movable joint per control step.
enum {
  MC_CONTROL_STEPS = 8,
  MC_STEP_QUATS = MC_CONTROL_STEPS * MC_MOVABLE_JOINTS * 4,
};

// Terms of the tracking cost: the weights (mc_sampler_set_weights) and the
// unweighted terms of a record, in this order.
enum {
  MC_COST_POSE = 0,
  MC_COST_ROOT,
  MC_COST_EFFECTOR,
  MC_COST_BALANCE,
  MC_COST_COM,
  MC_COST_STANCE,  // horizontal slip of the feet the reference has planted (mc_sampler_set_planted)
  MC_COST_COUNT
};

// One kept sample: MC_RECORD_STATE header doubles, then the end state
// (MC_DIM_STATE doubles, mc_sim_get_state's layout).
enum {
  MC_RECORD_SAMPLE = 0,     // sample id (-1: the best of mc_sampler_optimize)
  MC_RECORD_START,          // index of its start state
  MC_RECORD_COST,           // weighted cost
  MC_RECORD_LEFT_FOOT,      // contacts of the left foot with the floor
  MC_RECORD_RIGHT_FOOT,     // of the right foot
  MC_RECORD_OTHER_CONTACTS, // of other bodies with the floor
  MC_RECORD_OFFSET,         // MC_TARGET_DOF: the offset, after clamping to Table 3
  MC_RECORD_TORQUES = MC_RECORD_OFFSET + MC_TARGET_DOF,  // MC_TARGET_DOF: PD torques of the last control step
  MC_RECORD_TERMS = MC_RECORD_TORQUES + MC_TARGET_DOF,   // MC_COST_COUNT: unweighted cost terms
  MC_RECORD_STATE = MC_RECORD_TERMS + MC_COST_COUNT      // the end state
};

// Length of one kept-sample record: MC_RECORD_STATE + MC_DIM_STATE.
int mc_sampler_record_size(const mc_sampler* s);

// Cost weights: MC_COST_COUNT doubles.
void mc_sampler_set_weights(mc_sampler* s, const double* weights);

// The frame to reach: reference qpos (nq) at the previous and the target
// frame, reference qvel (nv) at the target, and the PD reference of each
// control step, MC_STEP_QUATS doubles. -1 if not finite.
int mc_sampler_set_reference(mc_sampler* s, const double* qpos_prev, const double* qpos, const double* qvel,
                             const double* step_quats);

// Which feet the reference has planted at the frame to reach (1 or 0 each):
// the stance term weighs their horizontal slip from where the sample started
// (m^2). None until set; kept until the next call.
void mc_sampler_set_planted(mc_sampler* s, int left, int right);

// k start states (k x MC_DIM_STATE) and per start state the mean and
// standard deviation of the offset (k x MC_TARGET_DOF each). -1 on NaN, k out of
// range or a negative deviation, changing nothing.
int mc_sampler_set_starts(mc_sampler* s, int k, const double* states, const double* mean, const double* std);

// Evaluates sample ids [first, first+count) for (seed, frame): costs[count]
// (+inf for a sample that went unstable) and the best `keep` as records,
// best first. Returns how many records were written.
int mc_sampler_run(mc_sampler* s, int seed, int frame, int first, int count, int keep, double* costs,
                   double* records);

// CMA-ES (the paper's Sec. 1.2) on this frame's tracking cost from start state
// `start` of the last mc_sampler_set_starts: offset mean 0, step size sigma0,
// Table 3 bounds (out-of-bounds samples are redrawn up to 100 times, then
// clamped), `generations` x `population` rollouts. Writes the final mean and
// per-coordinate standard deviation (MC_TARGET_DOF each) and the best sample as one
// record (its sample id is -1). Returns the number of rollouts, or -1.
int mc_sampler_optimize(mc_sampler* s, int start, int seed, int frame, int generations, int population, double sigma0,
                        double* mean, double* std, double* record);

// ---- scene signed distance field (the paper's Sec. 1.6) ------------------------

typedef struct mc_sdf mc_sdf;

// Builds the SDF of a triangle mesh: n_vertices x (x y z) doubles and
// n_triangles x 3 vertex indices, world frame, metres. A uniform grid of cubic
// voxels over the mesh's bounds grown by margin metres on every side, with
// `resolution` samples (at most 512) along the longest axis; negative inside
// (ray winding number along +z is non-zero: an open terrain sheet makes what
// lies below it inside). NULL, creating nothing, on an empty mesh, a
// non-finite vertex, an index out of range or a bad resolution or margin.
mc_sdf* mc_sdf_build(const double* vertices, int n_vertices, const int* triangles, int n_triangles, int resolution,
                     double margin);

void mc_sdf_free(mc_sdf* sdf);

// The grid, written to out[0..MC_SDF_INFO_COUNT).
enum {
  MC_SDF_NX = 0,      // samples along x, y, z
  MC_SDF_NY,
  MC_SDF_NZ,
  MC_SDF_ORIGIN_X,    // world position of sample (0, 0, 0)
  MC_SDF_ORIGIN_Y,
  MC_SDF_ORIGIN_Z,
  MC_SDF_SPACING,     // metres between samples (the voxel size)
  MC_SDF_PEAK_BYTES,  // the most memory the build held at once
  MC_SDF_SEEDS,       // samples of the exact narrow band
  MC_SDF_INFO_COUNT
};
void mc_sdf_info(const mc_sdf* sdf, double* out);

// Trilinearly interpolated signed distance at n points (3n doubles) into
// distances[n], and its gradient into gradients[3n] unless that is NULL.
// Outside the grid: the value at the nearest grid point plus the distance to
// it. -1 if a point is not finite.
int mc_sdf_query(const mc_sdf* sdf, const double* points, int n, double* distances, double* gradients);

// ---- scenes: ground plane, boxes, height field (docs/scenes.md) -----------------

typedef struct mc_scene mc_scene;

// A scene from its flat description:
//   [floor_z, B, B x (cx cy cz hx hy hz yaw), T, T ? (cx cy hx hy nrow ncol, nrow*ncol heights) : ()]
// floor_z: height of the ground plane; boxes by centre, half sizes and yaw
// (radians about +z); T = 1 adds a height field over the x-y rectangle
// centre +- half sizes, nrow rows along y by ncol columns along x of absolute
// heights (row-major). NULL, creating nothing, naming the bad field.
mc_scene* mc_scene_create(const double* desc, int n);

// A terrain mesh (world frame, z up, metres) sampled into a height field with
// `spacing` metres between samples: the highest surface on each vertical
// line, the ground plane under the mesh's lowest point. MuJoCo collides a
// mesh geom as its convex hull, so terrain goes in as a height field.
mc_scene* mc_scene_from_terrain(const double* vertices, int n_vertices, const int* triangles, int n_triangles,
                                double spacing);

void mc_scene_free(mc_scene* scene);

// The scene's flat description (for a terrain scene: the sampled height
// field), mc_scene_description_size doubles.
int mc_scene_description_size(const mc_scene* scene);
void mc_scene_description(const mc_scene* scene, double* out);

// The scene as triangles facing out of the solid (for the SDF and the
// viewer): the ground plane as a square of half-size floor_half around
// floor_center (x, y), the boxes, the height field with walls down to the
// ground, with a hole under the height field. mc_scene_mesh_size writes the
// counts for the same floor (out[0] vertices, out[1] triangles), then
// mc_scene_mesh fills 3 x as many doubles and ints.
void mc_scene_mesh_size(const mc_scene* scene, const double* floor_center, double floor_half, int* out);
void mc_scene_mesh(const mc_scene* scene, const double* floor_center, double floor_half, double* vertices,
                   int* triangles);

// mc_character_build with the scene's geoms in place of the flat ground.
mc_character* mc_character_build_in_scene(const double* joints, int n_values, const double* options,
                                          const mc_scene* scene);

// How far the character's collision shapes are above the scene for the
// current qpos: min over points on the shapes of sdf - radius (negative: the
// depth of the deepest penetration).
double mc_sim_scene_clearance(mc_sim* sim, const mc_sdf* sdf);

// ---- kinematic refinement (the paper's Sec. 1.5, Table 4; docs/scenes.md) -------

typedef struct mc_refine mc_refine;

// A refiner for one character (its own model copy). Poses are the
// character's qpos (root position, root quaternion, one quaternion per ball
// joint); the data term reads the 24 SMPL joints and the bodies' orientations.
mc_refine* mc_refine_create(const mc_character* ch);
void mc_refine_free(mc_refine* r);

// Gaussian pose prior over the MC_TARGET_DOF axis-angle values of the movable
// joints (target-pose order): mean[51] and whitening W[51 x 51] row-major,
// E = ||W (a - mean)||^2. -1, changing nothing, if a value is not finite.
int mc_refine_set_pose_prior(mc_refine* r, const double* mean, const double* whitening);

// One stage: MC_REFINE_STAGE_COUNT doubles (weights of Table 4 but the shape
// prior, which has no variable here: the character's bones are fixed).
enum {
  MC_REFINE_W_DATA = 0,
  MC_REFINE_W_PRIOR,
  MC_REFINE_W_KINETIC,
  MC_REFINE_W_INTERACTION,
  MC_REFINE_SWEEPS,  // at most this many Gauss-Seidel sweeps over the frames
  MC_REFINE_STAGE_COUNT
};
// Per stage after it ran: the unweighted terms, the weighted total, sweeps done.
enum {
  MC_REFINE_R_DATA = 0,
  MC_REFINE_R_PRIOR,
  MC_REFINE_R_KINETIC,
  MC_REFINE_R_INTERACTION,
  MC_REFINE_R_TOTAL,
  MC_REFINE_R_SWEEPS,
  MC_REFINE_REPORT_COUNT
};

// Refines frames x nq qpos sampled at fps through n_stages stages (rows of
// `stages`), in the scene of sdf (NULL: the flat ground z = 0), into
// out[frames x nq]; report gets n_stages x MC_REFINE_REPORT_COUNT. -1,
// writing nothing, on a non-finite or zero-quaternion pose, a bad weight, a
// prior weight without a prior, or frames / fps / stages out of range.
int mc_refine_run(mc_refine* r, const double* qpos, int frames, double fps, const double* stages, int n_stages,
                  const mc_sdf* sdf, double* out, double* report);

#ifdef __cplusplus
}  // extern "C"
#endif

#endif  // MOCON_H_
