// Left–right mirror of SMPL motions: an involution, and the mirror image of
// the body (FK of the mirror = mirrored FK) on the exactly symmetric character.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import type { Character, Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { fk } from '../../web/src/motion/fk';
import { readMotion } from '../../web/src/motion/index';
import { SMPL_MIRROR, mirrorMotion } from '../../web/src/motion/mirror';
import { SMPL_NAMES } from '../../web/src/motion/skeleton';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { poseToQpos } from '../../web/src/tracking/reference';

const bvh = resolve(repoRoot, '.cache/motion/01_01.bvh');
let motion: ReferenceMotion;
let core: Core;
let ch: Character;

beforeAll(async () => {
  motion = readMotion(readFileSync(bvh), '01_01.bvh');
  core = await loadCoreNode();
  ch = core.buildCharacter();
});
afterAll(() => ch.free());

const maxAbsDiff = (a: ArrayLike<number>, b: ArrayLike<number>): number => {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
};

describe('SMPL_MIRROR', () => {
  it('swaps every left joint with its right joint and keeps the central ones', () => {
    SMPL_NAMES.forEach((name, i) => {
      const other = SMPL_NAMES[SMPL_MIRROR[i]];
      if (name.startsWith('left_')) expect(other).toBe('right_' + name.slice(5));
      else if (name.startsWith('right_')) expect(other).toBe('left_' + name.slice(6));
      else expect(other).toBe(name);
      expect(SMPL_MIRROR[SMPL_MIRROR[i]]).toBe(i);
    });
    expect(SMPL_MIRROR.filter((j, i) => j !== i)).toHaveLength(18); // 9 left–right pairs: hip, knee, ankle, foot, collar, shoulder, elbow, wrist, hand
  });
});

describe('mirrorMotion', () => {
  it('is the identity when applied twice', () => {
    const twice = mirrorMotion(mirrorMotion(motion));
    expect(maxAbsDiff(twice.poses, motion.poses)).toBe(0);
    expect(maxAbsDiff(twice.trans, motion.trans)).toBeLessThan(1e-15);
    expect(twice.frames).toBe(motion.frames);
    expect(twice.fps).toBe(motion.fps);
  });

  it('changes the motion (it is not the identity) and does not modify its input', () => {
    const poses = motion.poses.slice();
    const m = mirrorMotion(motion);
    expect(maxAbsDiff(m.poses, motion.poses)).toBeGreaterThan(0.1);
    expect(motion.poses).toEqual(poses);
  });

  it("mirrors the character's bodies: FK of the mirror = mirror of the FK (exactly symmetric character)", () => {
    const desc = ch.description;
    const sim = ch.simulate();
    const pelvis = [ch.restJoints[0], ch.restJoints[1], ch.restJoints[2]];
    const mirrored = mirrorMotion(motion, pelvis[0]);
    const bodyIndex = new Map(desc.bodies.map((b, i) => [b.name, i]));
    const partner = desc.bodies.map((b) => bodyIndex.get(b.name.startsWith('left_') ? 'right_' + b.name.slice(5) : b.name.startsWith('right_') ? 'left_' + b.name.slice(6) : b.name)!);
    const posesOf = (m: ReferenceMotion, f: number): Float64Array => {
      const state = new Float64Array(sim.dims.state);
      const q = new Float64Array(desc.nq);
      poseToQpos(desc, pelvis, m.poses, 72 * f, m.trans, 3 * f, 0, q);
      state.set(q, 1);
      sim.setState(state);
      return sim.bodyPoses();
    };
    let worstPos = 0, worstRot = 0;
    for (const f of [0, 37, 150, motion.frames - 1]) {
      const a = posesOf(motion, f);
      const b = posesOf(mirrored, f);
      for (let i = 1; i < desc.bodies.length; i++) {
        const j = partner[i];
        // position: M p; orientation: M R M, i.e. quaternion (w, x, -y, -z) up to sign
        worstPos = Math.max(worstPos, Math.abs(b[7 * i] + a[7 * j]), Math.abs(b[7 * i + 1] - a[7 * j + 1]), Math.abs(b[7 * i + 2] - a[7 * j + 2]));
        const qa = [a[7 * j + 3], a[7 * j + 4], -a[7 * j + 5], -a[7 * j + 6]];
        const qb = [b[7 * i + 3], b[7 * i + 4], b[7 * i + 5], b[7 * i + 6]];
        const d = Math.abs(qa.reduce((s, v, k) => s + v * qb[k], 0));
        worstRot = Math.max(worstRot, 1 - d);
      }
    }
    sim.free();
    expect(worstPos).toBeLessThan(1e-12);
    expect(worstRot).toBeLessThan(1e-12);
  });

  it('mirrors SMPL FK up to the neutral skeleton’s own asymmetry (a few mm)', () => {
    const m = mirrorMotion(motion);
    let worst = 0;
    for (const f of [0, 90, 200]) {
      const a = fk(motion, f);
      const b = fk(m, f);
      for (let j = 0; j < 24; j++) {
        const k = SMPL_MIRROR[j];
        worst = Math.max(worst, Math.abs(b[3 * j] + a[3 * k]), Math.abs(b[3 * j + 1] - a[3 * k + 1]), Math.abs(b[3 * j + 2] - a[3 * k + 2]));
      }
    }
    expect(worst).toBeLessThan(0.02);
    expect(worst).toBeGreaterThan(0); // SMPL's neutral skeleton is not exactly symmetric
  });
});
