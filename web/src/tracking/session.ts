// One tracking run from a motion to its physical result, the same steps in
// the Node CLI and the browser's tracker worker (so equal inputs give equal
// hashes): default character, reference on its ground, pool, tracker.
import { Scene, type Character, type CharacterOptions, type Core, type Sim } from '../engine/core';
import { sceneSdf, xyExtent, type SceneInput } from '../scene/index';
import type { ReferenceMotion } from '../motion/types';
import { refineRange, type RefineResult } from '../refine/index';
import { SamplerPool, type Spawn } from './pool';
import { DEFAULT_FLOOR, makeReference, type FloorRule, type TrackingReference } from './reference';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS, track, type PhysicalMotion, type TrackHooks, type TrackSettings } from './tracker';

export interface SessionResult {
  result: PhysicalMotion;
  reference: TrackingReference;
  /** what the refinement did, when asked for */
  refinement: RefineResult | null;
}

export interface SessionHooks extends TrackHooks {
  /** 72 SMPL T-pose joints of a shape-specific character (SMPL-format model + betas); default the neutral one */
  joints?: readonly number[] | null;
  /** the scene to track in (docs/scenes.md); default the flat ground at z = 0 */
  scene?: SceneInput | null;
  /** refine the tracked frames kinematically first (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.5; web/src/refine): the reference is then the refined motion */
  refine?: boolean;
  /** options of the tracking character (docs/character.md); default Table 1 and 2 */
  options?: CharacterOptions;
}

/**
 * The reference of `motion` for `character`: on its flat ground, or lifted
 * onto `scene` (SDF clearance). What trackMotion tracks and the app's ghost
 * shows, so both stand on the same ground.
 */
export function sceneReference(core: Core, motion: ReferenceMotion, character: Character, sim: Sim, scene?: Scene, floor: FloorRule = DEFAULT_FLOOR): TrackingReference {
  if (!scene) return makeReference(motion, character, sim, null, floor);
  const sdf = sceneSdf(core, scene, xyExtent(motion.trans, 3, character.restJoints));
  try {
    return makeReference(motion, character, sim, sdf, floor);
  } finally {
    sdf.free();
  }
}

export async function trackMotion(
  core: Core, motion: ReferenceMotion, spawn: Spawn, workers: number,
  settings: Partial<TrackSettings>, hooks: SessionHooks = {},
): Promise<SessionResult> {
  const s = { ...DEFAULT_SETTINGS, ...settings };
  const joints = hooks.joints ? Array.from(hooks.joints) : null;
  const scene = hooks.scene ? Scene.create(core, hooks.scene.description) : undefined;
  const character = core.buildCharacter(joints ?? undefined, hooks.options ?? {}, scene);
  try {
    const refined = hooks.refine ? refineRange(core, motion, s.first, s.last, { scene: hooks.scene, joints }) : null;
    const sim = character.simulate();
    const reference = sceneReference(core, refined ? refined.motion : motion, character, sim, scene, s.floor);
    sim.free();
    if (s.first >= reference.frames - 1) {
      throw new Error(`frames: the motion has ${reference.frames} frames at 30 Hz, cannot start at ${s.first}`);
    }
    // inside a sampling window every sample of the frame (doubled per retry) goes on: all are start states
    const starts = s.window > 1 ? s.samples * 2 ** s.retries : s.saved;
    const pool = await SamplerPool.create(workers, spawn, {
      type: 'init', joints, options: hooks.options ?? {}, maxStarts: starts, maxKeep: starts, weights: hooks.weights ?? DEFAULT_WEIGHTS,
      scene: hooks.scene ? Array.from(hooks.scene.description) : null,
    });
    try {
      return { result: await track(reference, pool, s, hooks), reference, refinement: refined?.result ?? null };
    } finally {
      pool.close();
    }
  } finally {
    character.free();
    scene?.free();
  }
}
