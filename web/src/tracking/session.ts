// One tracking run from a motion to its physical result, the same steps in
// the Node CLI and the browser's tracker worker (so equal inputs give equal
// hashes): default character, reference on its ground, pool, tracker.
import type { Core } from '../engine/core';
import type { ReferenceMotion } from '../motion/types';
import { SamplerPool, type Spawn } from './pool';
import { makeReference, type TrackingReference } from './reference';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS, track, type PhysicalMotion, type TrackHooks, type TrackSettings } from './tracker';

export interface SessionResult {
  result: PhysicalMotion;
  reference: TrackingReference;
}

export interface SessionHooks extends TrackHooks {
  /** 72 SMPL T-pose joints of a shape-specific character (SMPL-format model + betas); default the neutral one */
  joints?: readonly number[] | null;
}

export async function trackMotion(
  core: Core, motion: ReferenceMotion, spawn: Spawn, workers: number,
  settings: Partial<TrackSettings>, hooks: SessionHooks = {},
): Promise<SessionResult> {
  const s = { ...DEFAULT_SETTINGS, ...settings };
  const joints = hooks.joints ? Array.from(hooks.joints) : null;
  const character = core.buildCharacter(joints ?? undefined);
  try {
    const sim = character.simulate();
    const reference = makeReference(motion, character, sim);
    sim.free();
    if (s.first >= reference.frames - 1) {
      throw new Error(`frames: the motion has ${reference.frames} frames at 30 Hz, cannot start at ${s.first}`);
    }
    const pool = await SamplerPool.create(workers, spawn, {
      type: 'init', joints, options: {}, maxStarts: s.saved, maxKeep: s.saved, weights: hooks.weights ?? DEFAULT_WEIGHTS,
    });
    try {
      return { result: await track(reference, pool, s, hooks), reference };
    } finally {
      pool.close();
    }
  } finally {
    character.free();
  }
}
