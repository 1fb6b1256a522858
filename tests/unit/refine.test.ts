// Kinematic refinement through the wasm build (web/src/refine): the demo clip
// sunk 3 cm into the floor comes out of it with its joints moved little; a
// real jump onto the box preset, sunk 3 cm, comes out of the floor and the
// box; bad motions and prior files are errors naming the field; the shipped
// pose prior is what its script makes from the data it names.
import { execFileSync, spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';

import type { Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { readMotion } from '../../web/src/motion/index';
import { trim } from '../../web/src/motion/process';
import type { ReferenceMotion } from '../../web/src/motion/types';
import {
  groundOnScene, parsePosePrior, PosePriorError, refineMotion, refineRange, RefineError, shippedPosePrior, TABLE4_STAGES,
} from '../../web/src/refine/index';
import { trackMotion } from '../../web/src/tracking/session';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { gaussianAroundReference } from '../../web/src/tracking/tracker';
import { presetDescription, type SceneInput } from '../../web/src/scene/index';
import { jumpOntoBox, jumpsUpStairs } from '../../web/src/scene/terrain-motions';
import { footContacts } from '../../web/src/metrics/index';
import { fkAll } from '../../web/src/motion/fk';

const motionDir = resolve(repoRoot, '.cache/motion');

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

/** The motion moved as a whole so that its lowest clearance over the clip is -depth. */
function sunk(motion: ReferenceMotion, depth: number, scene?: SceneInput): ReferenceMotion {
  return groundOnScene(core, motion, { scene }, -depth);
}

describe('kinematic refinement (wasm)', () => {
  it('lifts the demo clip sunk 3 cm into the floor out of it, moving joints < 3 cm on average', () => {
    const demo = trim(demoMotion(readFileSync(join(motionDir, 'Boxing_Toes.bvh'), 'utf8')), 0, 150);
    const input = sunk(demo, 0.03);
    const r = refineMotion(core, input);
    expect(Math.min(...r.clearanceBefore)).toBeCloseTo(-0.03, 3);
    expect(Math.min(...r.clearanceAfter)).toBeGreaterThanOrEqual(-0.005);
    expect(r.meanJointShift).toBeLessThan(0.03);
    // it did something: the feet came up (a no-op would leave -3 cm and shift 0)
    expect(r.meanJointShift).toBeGreaterThan(0.003);
    expect(r.stages.map((s) => s.sweeps).every((n) => n >= 1)).toBe(true);
    expect(r.stages[3].interaction).toBeLessThan(0.01 * r.stages[2].interaction);
    expect(r.stages.every((s) => s.shape === 0)).toBe(true);  // neutral skeleton: no shape term
    expect(r.motion.frames).toBe(150);
    console.log(`demo 0-149 sunk 3 cm: lowest clearance ${(1000 * Math.min(...r.clearanceAfter)).toFixed(2)} mm after, mean joint shift ${(1000 * r.meanJointShift).toFixed(1)} mm, ${r.seconds.toFixed(1)} s, sweeps ${r.stages.map((s) => s.sweeps).join('/')}`);
  }, 120_000);

  it('refines the tracked frames only (tracking with refine): the rest of the clip and its frame numbers stay', async () => {
    const demo = trim(demoMotion(readFileSync(join(motionDir, 'Boxing_Toes.bvh'), 'utf8')), 0, 120);
    const input = sunk(demo, 0.03);
    const r = refineRange(core, input, 40, 69);
    const grounded = groundOnScene(core, input);  // what tracking does to the clip before it refines
    expect(r.motion.frames).toBe(120);
    expect([r.first, r.last]).toEqual([40, 69]);
    expect(r.result.motion.frames).toBe(30);
    expect(Math.min(...r.result.clearanceAfter)).toBeGreaterThanOrEqual(-0.005);
    const same = (a: Float64Array, b: Float64Array, from: number, to: number, w: number): boolean =>
      a.subarray(w * from, w * to).every((x, i) => x === b[w * from + i]);
    expect(same(r.motion.poses, grounded.poses, 0, 40, 72) && same(r.motion.poses, grounded.poses, 70, 120, 72)).toBe(true);
    expect(same(r.motion.trans, grounded.trans, 0, 40, 3) && same(r.motion.trans, grounded.trans, 70, 120, 3)).toBe(true);
    expect(same(r.motion.poses, grounded.poses, 40, 70, 72)).toBe(false);
    expect(() => refineRange(core, input, 119, 119)).toThrow(/^refine: frames: expected at least two frames/);

    // the session refines when asked, and tracks the refined reference
    const settings = { samples: 16, saved: 4, seed: 5, first: 40, last: 44 };
    const hooks = { distribution: gaussianAroundReference() };
    const plain = await trackMotion(core, input, spawnNodeWorker, 1, settings, hooks);
    const refined = await trackMotion(core, input, spawnNodeWorker, 1, settings, { ...hooks, refine: true });
    expect(plain.refinement).toBeNull();
    expect(refined.refinement!.motion.frames).toBe(5);
    expect(refined.reference.frames).toBe(plain.reference.frames);
    expect(refined.result.first).toBe(40);
    expect(Array.from(refined.reference.qpos)).not.toEqual(Array.from(plain.reference.qpos));
  }, 180_000);

  it('lifts a real jump onto the box preset, sunk 3 cm, out of the floor and the box', () => {
    const scene: SceneInput = { name: 'box', description: presetDescription('box') };
    const input = sunk(jumpOntoBox(readFileSync(join(motionDir, '01_01.bvh'), 'utf8')), 0.03, scene);
    const r = refineMotion(core, input, { scene });
    expect(Math.min(...r.clearanceBefore)).toBeCloseTo(-0.03, 3);
    expect(Math.min(...r.clearanceAfter)).toBeGreaterThanOrEqual(-0.005);
    expect(r.meanJointShift).toBeLessThan(0.03);
    // on the box at the end (root above its top), not pushed off it
    const last = r.motion.frames - 1;
    expect(r.motion.trans[3 * last + 2] - input.trans[3 * last + 2]).toBeLessThan(0.05);
  }, 120_000);

  it('brings the floating planted feet of the stairs jumps (lifted as the tracker does) onto the steps', () => {
    const scene: SceneInput = { name: 'stairs', description: presetDescription('stairs') };
    const input = groundOnScene(core, jumpsUpStairs(readFileSync(join(motionDir, '01_01.bvh'), 'utf8')), { scene });
    const r = refineMotion(core, input, { scene });
    const contact = footContacts({ fps: 30, frames: input.frames, joints: fkAll(input) });
    const floating = (c: Float64Array): number => {
      const gaps = Array.from(c).filter((_, f) => contact[f]).map((h) => Math.max(0, h));
      return gaps.reduce((a, b) => a + b, 0) / gaps.length;
    };
    // the whole-clip lift puts the push-off (toes down) on the steps and leaves the standing frames ~7 cm up
    expect(floating(r.clearanceBefore)).toBeGreaterThan(0.05);
    expect(floating(r.clearanceAfter)).toBeLessThan(0.01);
    expect(Math.min(...r.clearanceAfter)).toBeGreaterThanOrEqual(-0.005);
    // the flights stay in the air
    expect(Math.max(...r.clearanceAfter)).toBeGreaterThan(0.2);
  }, 120_000);

  it('rejects bad motions and stages naming the field', () => {
    const demo = trim(demoMotion(readFileSync(join(motionDir, 'Boxing_Toes.bvh'), 'utf8')), 0, 10);
    const nan = { ...demo, poses: demo.poses.slice() };
    nan.poses[75] = NaN;
    expect(() => refineMotion(core, nan)).toThrow(new RefineError('motion.poses[75]', 'a finite number (frame 1), got NaN'));
    expect(() => refineMotion(core, { ...demo, trans: demo.trans.subarray(0, 29) })).toThrow('refine: motion.trans: expected 10 × 3 values, got 29');
    expect(() => refineMotion(core, { ...demo, frames: 0 })).toThrow('refine: motion.frames: expected a positive whole number, got 0');
    expect(() => refineMotion(core, demo, { stages: [] })).toThrow('refine: stages: expected at least one stage');
    expect(() => refineMotion(core, demo, { stages: [{ ...TABLE4_STAGES[0], kinetic: -1 }] }))
      .toThrow('refine: run: expected valid input (refine: stage 1 has a weight that is negative or not finite)');
    expect(() => refineMotion(core, demo, { joints: [1, 2, 3] })).toThrow('refine: joints: expected 72 values (24 SMPL joints × xyz), got 3');
    // the module is still usable
    expect(refineMotion(core, demo, { stages: [TABLE4_STAGES[3]] }).motion.frames).toBe(10);
  });

  it('rejects bad pose prior files naming the field', () => {
    const good = JSON.parse(readFileSync(resolve(repoRoot, 'models/pose-prior.json'), 'utf8'));
    expect(() => parsePosePrior({ ...good, format: 'x' }, 'p.json')).toThrow(new PosePriorError('p.json', 'format', "'mocon-pose-prior/1', got \"x\""));
    expect(() => parsePosePrior({ ...good, mean: good.mean.slice(1) }, 'p.json')).toThrow('p.json: mean: expected 51 numbers, got 50');
    const w = good.whitening.slice();
    w[3] = null;
    expect(() => parsePosePrior({ ...good, whitening: w }, 'p.json')).toThrow('p.json: whitening[3]: expected a finite number, got null');
    expect(() => parsePosePrior({ ...good, joints: [...good.joints].reverse() }, 'p.json')).toThrow('p.json: joints: expected the character');
    expect(() => parsePosePrior(null, 'p.json')).toThrow('p.json: document: expected a JSON object');
  });
});

describe('mocon refine', () => {
  const mocon = (...args: string[]) => spawnSync(process.execPath, [resolve(repoRoot, 'bin/mocon.js'), ...args], { encoding: 'utf8', timeout: 120_000 });

  it('refines the demo clip on the box preset into a motion file, with a summary', () => {
    const out = join(mkdtempSync(join(tmpdir(), 'mocon-refine-')), 'demo.json');
    const r = mocon('refine', 'demo', '--frames', '0:59', '--scene', 'box', '--ground', '--out', out);
    expect(r.status).toBe(0);
    // after the lines that say how the file was read (read: ...)
    expect(r.stderr).toMatch(/^read: up y: /);
    expect(r.stderr).toMatch(/^refined 60 frames at 30 Hz in [\d.]+ s on box -> /m);
    expect(r.stderr).toMatch(/stage 4: data .* interaction .* \(\d+ sweeps\)/);
    expect(r.stderr).toMatch(/lowest clearance above the scene: input -?0\.0 mm, refined -?\d\.\d mm/);
    const m = readMotion(readFileSync(out), 'demo.json');
    expect(m.frames).toBe(60);
    expect(m.fps).toBe(30);
  }, 120_000);

  it('fails with a clear message and exit code 1', () => {
    const r = mocon('refine', 'demo', '--scene', 'moon', '--out', join(tmpdir(), 'x.npz'));
    expect(r.status).toBe(1);
    // the last line, after how the file was read
    expect(r.stderr.split('\n').slice(-2)).toEqual(["mocon: error: --scene must be one of stairs, box, slope or a .obj/.glb/.gltf file, got 'moon'", '']);
    expect(mocon('refine', 'nope.bvh', '--out', join(tmpdir(), 'x.npz')).stderr).toMatch(/^mocon: error: cannot read nope\.bvh: ENOENT/);
  }, 60_000);
});

describe('shipped pose prior', () => {
  it('names its data by sha256, and is what scripts/fit-pose-prior.ts makes from it', () => {
    const prior = shippedPosePrior();
    const prov = prior.provenance as { data: { file: string; sha256: string }[]; frames: number };
    for (const d of prov.data) {
      expect(createHash('sha256').update(readFileSync(join(motionDir, d.file))).digest('hex')).toBe(d.sha256);
    }
    expect(prov.frames).toBeGreaterThan(5000);
    const out = join(mkdtempSync(join(tmpdir(), 'pose-prior-')), 'p.json');
    execFileSync('npx', ['tsx', 'scripts/fit-pose-prior.ts', '--out', out], { cwd: repoRoot, stdio: 'pipe' });
    expect(readFileSync(out, 'utf8')).toBe(readFileSync(resolve(repoRoot, 'models/pose-prior.json'), 'utf8'));
  }, 120_000);
});
