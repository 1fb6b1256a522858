// Generated from wasm/include/mocon.h by scripts/gen-contract.mjs (scripts/build-core.sh runs it); do not edit.
// tests/unit/contract.test.ts fails when this file and the header or the built core disagree.

/** The enum constants of mocon.h, named without their MC_ prefix. */
export const MC = {
  DIM_NQ: 0,
  DIM_NV: 1,
  DIM_NA: 2,
  DIM_NU: 3,
  DIM_NBODY: 4,
  DIM_STATE: 5,
  DIMS_COUNT: 6,
  STATE_TIME: 0,
  STATE_QPOS: 1,
  BODY_POSE: 7,
  OPT_TOTAL_MASS: 0,
  OPT_FRICTION: 1,
  OPT_ROLLING_FRICTION: 2,
  OPT_SUBSTEPS: 3,
  OPT_IMPLICIT_DAMPING: 4,
  OPT_GAIN_SCALE: 5,
  OPT_TARGET_VELOCITY: 6,
  OPT_COUNT: 7,
  MOVABLE_JOINTS: 17,
  TARGET_DOF: 51,
  SMPL_JOINTS: 24,
  SMPL_VALUES: 72,
  BALANCE_WEIGHT_SHARE: 0,
  BALANCE_COP_X: 1,
  BALANCE_COP_Y: 2,
  BALANCE_OUTSIDE: 3,
  BALANCE_COUNT: 4,
  CONTROL_STEPS: 8,
  STEP_QUATS: 544,
  COST_POSE: 0,
  COST_ROOT: 1,
  COST_EFFECTOR: 2,
  COST_BALANCE: 3,
  COST_COM: 4,
  COST_COUNT: 5,
  RECORD_SAMPLE: 0,
  RECORD_START: 1,
  RECORD_COST: 2,
  RECORD_LEFT_FOOT: 3,
  RECORD_RIGHT_FOOT: 4,
  RECORD_OTHER_CONTACTS: 5,
  RECORD_OFFSET: 6,
  RECORD_TORQUES: 57,
  RECORD_TERMS: 108,
  RECORD_STATE: 113,
  SDF_NX: 0,
  SDF_NY: 1,
  SDF_NZ: 2,
  SDF_ORIGIN_X: 3,
  SDF_ORIGIN_Y: 4,
  SDF_ORIGIN_Z: 5,
  SDF_SPACING: 6,
  SDF_PEAK_BYTES: 7,
  SDF_SEEDS: 8,
  SDF_INFO_COUNT: 9,
  REFINE_W_DATA: 0,
  REFINE_W_PRIOR: 1,
  REFINE_W_KINETIC: 2,
  REFINE_W_INTERACTION: 3,
  REFINE_SWEEPS: 4,
  REFINE_STAGE_COUNT: 5,
  REFINE_R_DATA: 0,
  REFINE_R_PRIOR: 1,
  REFINE_R_KINETIC: 2,
  REFINE_R_INTERACTION: 3,
  REFINE_R_TOTAL: 4,
  REFINE_R_SWEEPS: 5,
  REFINE_REPORT_COUNT: 6,
} as const;

/** The functions of mocon.h as the wasm module exports them: pointers and numbers are numbers. */
export interface CoreExports {
  _mc_version(): number;
  _mc_mujoco_version(): number;
  _mc_last_error(): number;
  _mc_contract(): number;
  _mc_sim_from_xml(xml: number): number;
  _mc_sim_free(sim: number): void;
  _mc_sim_dims(sim: number, out: number): void;
  _mc_sim_step(sim: number, n: number): number;
  _mc_sim_get_state(sim: number, out: number): void;
  _mc_sim_set_state(sim: number, state: number): number;
  _mc_sim_reset(sim: number): void;
  _mc_sim_body_poses(sim: number, out: number): void;
  _mc_sim_ncon(sim: number): number;
  _mc_sim_body_name(sim: number, i: number): number;
  _mc_character_default_options(out: number): void;
  _mc_character_build(joints: number, nValues: number, options: number): number;
  _mc_character_free(ch: number): void;
  _mc_character_mjcf(ch: number): number;
  _mc_character_json(ch: number): number;
  _mc_character_rest_joints(ch: number, out: number): void;
  _mc_sim_from_character(ch: number): number;
  _mc_sim_set_pd_targets(sim: number, axisAngle: number): number;
  _mc_sim_control_step(sim: number, n: number): number;
  _mc_sim_pd_torques(sim: number, out: number): void;
  _mc_sim_lowest_point(sim: number): number;
  _mc_sim_com(sim: number, out: number): void;
  _mc_sim_balance(sim: number, qacc: number, window: number, nWindow: number, height: number, out: number): number;
  _mc_sampler_create(ch: number, maxStarts: number, maxKeep: number): number;
  _mc_sampler_free(s: number): void;
  _mc_sampler_record_size(s: number): number;
  _mc_sampler_set_weights(s: number, weights: number): void;
  _mc_sampler_set_reference(s: number, qposPrev: number, qpos: number, qvel: number, stepQuats: number): number;
  _mc_sampler_set_starts(s: number, k: number, states: number, mean: number, std: number): number;
  _mc_sampler_run(s: number, seed: number, frame: number, first: number, count: number, keep: number, costs: number, records: number): number;
  _mc_sampler_optimize(s: number, start: number, seed: number, frame: number, generations: number, population: number, sigma0: number, mean: number, std: number, record: number): number;
  _mc_sdf_build(vertices: number, nVertices: number, triangles: number, nTriangles: number, resolution: number, margin: number): number;
  _mc_sdf_free(sdf: number): void;
  _mc_sdf_info(sdf: number, out: number): void;
  _mc_sdf_query(sdf: number, points: number, n: number, distances: number, gradients: number): number;
  _mc_scene_create(desc: number, n: number): number;
  _mc_scene_from_terrain(vertices: number, nVertices: number, triangles: number, nTriangles: number, spacing: number): number;
  _mc_scene_free(scene: number): void;
  _mc_scene_description_size(scene: number): number;
  _mc_scene_description(scene: number, out: number): void;
  _mc_scene_mesh_size(scene: number, floorCenter: number, floorHalf: number, out: number): void;
  _mc_scene_mesh(scene: number, floorCenter: number, floorHalf: number, vertices: number, triangles: number): void;
  _mc_character_build_in_scene(joints: number, nValues: number, options: number, scene: number): number;
  _mc_sim_scene_clearance(sim: number, sdf: number): number;
  _mc_refine_create(ch: number): number;
  _mc_refine_free(r: number): void;
  _mc_refine_set_pose_prior(r: number, mean: number, whitening: number): number;
  _mc_refine_run(r: number, qpos: number, frames: number, fps: number, stages: number, nStages: number, sdf: number, out: number, report: number): number;
}

/** The export names of those functions, in header order. */
export const CORE_FUNCTIONS = [
  '_mc_version',
  '_mc_mujoco_version',
  '_mc_last_error',
  '_mc_contract',
  '_mc_sim_from_xml',
  '_mc_sim_free',
  '_mc_sim_dims',
  '_mc_sim_step',
  '_mc_sim_get_state',
  '_mc_sim_set_state',
  '_mc_sim_reset',
  '_mc_sim_body_poses',
  '_mc_sim_ncon',
  '_mc_sim_body_name',
  '_mc_character_default_options',
  '_mc_character_build',
  '_mc_character_free',
  '_mc_character_mjcf',
  '_mc_character_json',
  '_mc_character_rest_joints',
  '_mc_sim_from_character',
  '_mc_sim_set_pd_targets',
  '_mc_sim_control_step',
  '_mc_sim_pd_torques',
  '_mc_sim_lowest_point',
  '_mc_sim_com',
  '_mc_sim_balance',
  '_mc_sampler_create',
  '_mc_sampler_free',
  '_mc_sampler_record_size',
  '_mc_sampler_set_weights',
  '_mc_sampler_set_reference',
  '_mc_sampler_set_starts',
  '_mc_sampler_run',
  '_mc_sampler_optimize',
  '_mc_sdf_build',
  '_mc_sdf_free',
  '_mc_sdf_info',
  '_mc_sdf_query',
  '_mc_scene_create',
  '_mc_scene_from_terrain',
  '_mc_scene_free',
  '_mc_scene_description_size',
  '_mc_scene_description',
  '_mc_scene_mesh_size',
  '_mc_scene_mesh',
  '_mc_character_build_in_scene',
  '_mc_sim_scene_clearance',
  '_mc_refine_create',
  '_mc_refine_free',
  '_mc_refine_set_pose_prior',
  '_mc_refine_run',
] as const;
