// Shared helpers for the motion suites: the cached real BVH files, random
// SMPL motions, and comparisons of rotations.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { quatAngle, quatFromAxisAngleAt } from '../../web/src/motion/rotation';
import type { ReferenceMotion } from '../../web/src/motion/types';

export const repo = resolve(import.meta.dirname, '../..');
export const motionCache = resolve(repo, '.cache/motion');

/** Text of a BVH from the cache (scripts/fetch-motion-data.sh puts them there; npm test runs it). */
export function cachedBvh(name: string): string {
  const p = resolve(motionCache, name);
  if (!existsSync(p)) throw new Error(`${p} is missing: run scripts/fetch-motion-data.sh`);
  return readFileSync(p, 'utf8');
}

/** Deterministic pseudo-random numbers (mulberry32). */
export function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A random SMPL motion: joint rotations up to `maxAngle` rad, a standing root, wandering translation. */
export function randomMotion(frames: number, seed: number, maxAngle = 1.2, fps = 30): ReferenceMotion {
  const r = rng(seed);
  const poses = new Float64Array(frames * 72);
  const trans = new Float64Array(frames * 3);
  for (let f = 0; f < frames; f++) {
    for (let i = 0; i < 72; i++) poses[f * 72 + i] = (r() * 2 - 1) * maxAngle / Math.sqrt(3);
    poses[f * 72] += Math.PI / 2;
    for (let i = 0; i < 3; i++) trans[f * 3 + i] = (r() * 2 - 1) * 2 + (i === 2 ? 1 : 0);
  }
  return {
    fps, frames, poses, trans,
    meta: { source: 'random', format: 'json', sourceFps: fps, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] },
  };
}

/** Largest rotation angle (rad) between corresponding joints of two pose arrays. */
export function maxRotationError(a: Float64Array, b: Float64Array): number {
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) worst = Math.max(worst, quatAngle(quatFromAxisAngleAt(a, i), quatFromAxisAngleAt(b, i)));
  return worst;
}

export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
}
