// Generated from wasm/include/mocon.h by scripts/gen-contract.mjs (scripts/build-core.sh runs it); do not edit.
// tests/unit/contract.test.ts fails when it and the header or the built core disagree.

/** The functions of mocon.h as the wasm module exports them: pointers and numbers are numbers. */
export interface CoreExports {
  _mc_version(): number;
  _mc_mujoco_version(): number;
  _mc_last_error(): number;
  _mc_contract(): number;
  _mc_contract_hash(): number;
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
  _mc_sampler_set_planted(s: number, left: number, right: number): void;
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

/** FNV-1a of mc_contract()'s text for these constants: what mc_contract_hash() of a core built from the same header returns. */
export const CONTRACT_HASH = 0x0e5cc4e1;
