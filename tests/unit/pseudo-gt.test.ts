// `mocon pseudo-gt`: shapes and values of the units, the CMA-ES result
// re-simulated, determinism over worker counts and reruns, resume, shards,
// bad input.
import { existsSync, mkdtempSync, readdirSync, readFileSync, statSync, unlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { RECORD, TARGET_DOF, type Character, type Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { main } from '../../web/src/cli/main';
import { runPseudoGt, type PseudoGtOptions } from '../../web/src/cli/pseudo-gt';
import { readMotion } from '../../web/src/motion/index';
import { mirrorMotion } from '../../web/src/motion/mirror';
import { readNpzArrays } from '../../web/src/motion/npz';
import { quatFromAxisAngleAt } from '../../web/src/motion/rotation';
import { STATE_DIM } from '../../web/src/prior/state';
import { controlStepTargets, makeReference } from '../../web/src/tracking/reference';
import { DEFAULT_WEIGHTS } from '../../web/src/tracking/tracker';

const clip = resolve(repoRoot, '.cache/motion/01_01.bvh');
const tmp = (name: string): string => mkdtempSync(join(tmpdir(), `mocon-pgt-${name}-`));
const ARRAYS = ['state', 'reference', 'reference_prev', 'mean', 'std', 'best', 'cost', 'cost_zero', 'evaluations', 'frame', 'mirror', 'clip', 'joint_names', 'meta'];
const silent = (): void => {};

// 6 pairs (frames 100..106) and their mirrors, 2 pairs per file: 6 files
const base = (out: string, extra: Partial<PseudoGtOptions> = {}): PseudoGtOptions => ({
  out, pairsPerShard: '2', mirror: true, seed: '3', frames: '100:106', generations: '4', population: '6', sigma0: '0.1', noise: '1',
  workers: '1', quiet: true, ...extra,
});
const run = (out: string, extra: Partial<PseudoGtOptions> = {}, inputs = [clip]) => runPseudoGt(inputs, base(out, extra), silent);

const npzFiles = (dir: string): string[] => readdirSync(dir).filter((f) => f.endsWith('.npz')).sort();
const arraysOf = (path: string) => readNpzArrays(readFileSync(path), path, ARRAYS);
/** Every array's bits but the meta entry (which holds timings and the shard). */
function dataBits(path: string): string {
  const a = arraysOf(path);
  return [...a.entries()].filter(([k]) => k !== 'meta').sort(([x], [y]) => (x < y ? -1 : 1))
    .map(([k, v]) => `${k}:${v.shape.join('x')}:${v.data instanceof Float64Array ? Buffer.from(v.data.buffer).toString('hex') : JSON.stringify(v.data)}`).join('|');
}

let core: Core;
let ch: Character;
let dirA: string;
let summaryA: Awaited<ReturnType<typeof runPseudoGt>>;
beforeAll(async () => {
  core = await loadCoreNode();
  ch = core.buildCharacter();
  dirA = tmp('a');
  summaryA = await run(dirA);
}, 120_000);
afterAll(() => ch.free());

describe('pseudo-gt units', () => {
  it('writes the documented arrays with the documented shapes and finite values', () => {
    expect(summaryA).toMatchObject({ units: 6, unitsWritten: 6, unitsSkipped: 0, pairs: 12, workers: 1 });
    const files = npzFiles(dirA);
    expect(files).toEqual([
      '%2Ecache%2Fmotion%2F01_01.bvh.0000.npz', '%2Ecache%2Fmotion%2F01_01.bvh.0001.npz', '%2Ecache%2Fmotion%2F01_01.bvh.0002.npz',
      '%2Ecache%2Fmotion%2F01_01.bvh.mirror.0000.npz', '%2Ecache%2Fmotion%2F01_01.bvh.mirror.0001.npz', '%2Ecache%2Fmotion%2F01_01.bvh.mirror.0002.npz',
    ]);
    const frames: number[] = [];
    for (const f of files) {
      const a = arraysOf(join(dirA, f));
      expect([...a.keys()].sort()).toEqual([...ARRAYS].sort());
      const shape = (k: string): number[] => a.get(k)!.shape;
      expect(shape('state')).toEqual([2, STATE_DIM]);
      expect(shape('reference')).toEqual([2, STATE_DIM]);
      expect(shape('reference_prev')).toEqual([2, STATE_DIM]);
      for (const k of ['mean', 'std', 'best']) expect(shape(k)).toEqual([2, TARGET_DOF]);
      for (const k of ['cost', 'cost_zero', 'evaluations', 'frame', 'mirror', 'clip']) expect(shape(k)).toEqual([2]);
      for (const k of ARRAYS) {
        const d = a.get(k)!.data;
        if (d instanceof Float64Array) expect(d.every(Number.isFinite), k).toBe(true);
      }
      expect(Array.from(a.get('evaluations')!.data as Float64Array)).toEqual([4 * 6 + 1, 4 * 6 + 1]);
      expect(Array.from(a.get('mirror')!.data as Float64Array)).toEqual(f.includes('.mirror.') ? [1, 1] : [0, 0]);
      expect(a.get('clip')!.data).toEqual(['.cache/motion/01_01.bvh', '.cache/motion/01_01.bvh']);
      expect(a.get('joint_names')!.data).toEqual(ch.description.joints.map((j) => j.name));
      const meta = JSON.parse((a.get('meta')!.data as string[])[0]);
      expect(meta.key.settings).toMatchObject({ seed: 3, generations: 4, population: 6, sigma0: 0.1, noise: 1 });
      expect(meta.key.clipSha256).toMatch(/^[0-9a-f]{64}$/);
      expect(meta.key.engine.version).toBe(core.version());
      if (!f.includes('.mirror.')) frames.push(...(a.get('frame')!.data as Float64Array));
      const std = a.get('std')!.data as Float64Array;
      expect(std.some((v) => v > 0)).toBe(true);
    }
    expect(frames).toEqual([100, 101, 102, 103, 104, 105]);
  });

  it('keeps the best offsets inside Table 3 and mostly beats the zero offset', () => {
    const joints = ch.description.joints;
    let better = 0, pairs = 0;
    for (const f of npzFiles(dirA)) {
      const a = arraysOf(join(dirA, f));
      const best = a.get('best')!.data as Float64Array;
      for (let p = 0; p < 2; p++) {
        joints.forEach((j, i) => {
          for (let k = 0; k < 3; k++) {
            const v = best[p * TARGET_DOF + 3 * i + k];
            expect(v, `${j.name} axis ${k}`).toBeGreaterThanOrEqual(j.lower[k]);
            expect(v, `${j.name} axis ${k}`).toBeLessThanOrEqual(j.upper[k]);
          }
        });
      }
      const cost = a.get('cost')!.data as Float64Array;
      const zero = a.get('cost_zero')!.data as Float64Array;
      for (let p = 0; p < 2; p++, pairs++) if (cost[p] <= zero[p]) better++;
    }
    expect(better / pairs).toBeGreaterThanOrEqual(0.75);
    expect(summaryA.improved).toBe(better / pairs);
  });

  it('stores a start state, reference and best offset that re-simulate to the stored costs', () => {
    const desc = ch.description;
    const sampler = ch.sampler(1, 1);
    sampler.setWeights(DEFAULT_WEIGHTS);
    const motion = readMotion(readFileSync(clip), clip);
    try {
      for (const [file, m] of [['%2Ecache%2Fmotion%2F01_01.bvh.0001.npz', motion], ['%2Ecache%2Fmotion%2F01_01.bvh.mirror.0002.npz', mirrorMotion(motion)]] as const) {
        const sim = ch.simulate();
        const ref = makeReference(m, ch, sim);
        sim.free();
        const a = arraysOf(join(dirA, file));
        const S = a.get('state')!.data as Float64Array;
        const R = a.get('reference')!.data as Float64Array;
        const RP = a.get('reference_prev')!.data as Float64Array;
        for (let p = 0; p < 2; p++) {
          const t = (a.get('frame')!.data as Float64Array)[p];
          // the reference columns are the data's state at t + 1 and t
          expect(Math.abs(R[p * STATE_DIM] - ref.qpos[(t + 1) * ref.nq])).toBeLessThan(1e-12);
          expect(Math.abs(RP[p * STATE_DIM + 57] - ref.qvel[t * ref.nv])).toBeLessThan(1e-12);
          // the start state back to qpos/qvel (axis-angle → quaternion)
          const x = S.subarray(p * STATE_DIM, (p + 1) * STATE_DIM);
          const state = new Float64Array(sampler.stateSize);
          state.set(x.subarray(0, 3), 1);
          state.set(quatFromAxisAngleAt(x, 3), 4);
          desc.joints.forEach((j, i) => {
            state.set(quatFromAxisAngleAt(x, 6 + 3 * i), 1 + j.qposadr);
            state.set(x.subarray(63 + 3 * i, 66 + 3 * i), 1 + desc.nq + j.dofadr);
          });
          state.set(x.subarray(57, 63), 1 + desc.nq);
          // noise: the start differs from the data by a few cm / hundredths of a radian
          const dev = Math.max(...Array.from(x.subarray(0, 57), (v, k) => Math.abs(v - RP[p * STATE_DIM + k])));
          expect(dev).toBeGreaterThan(1e-3);
          expect(dev).toBeLessThan(0.5);
          sampler.setReference(ref.qpos.subarray(t * ref.nq, (t + 1) * ref.nq), ref.qpos.subarray((t + 1) * ref.nq, (t + 2) * ref.nq),
            ref.qvel.subarray((t + 1) * ref.nv, (t + 2) * ref.nv), controlStepTargets(ref, t));
          const best = (a.get('best')!.data as Float64Array).subarray(p * TARGET_DOF, (p + 1) * TARGET_DOF);
          sampler.setStarts(1, state, best, new Float64Array(TARGET_DOF));
          const resim = sampler.run(1, t + 1, 0, 1, 1);
          const cost = (a.get('cost')!.data as Float64Array)[p];
          expect(Math.abs(resim.records[RECORD.cost] - cost)).toBeLessThan(1e-6 * (1 + cost));
          sampler.setStarts(1, state, new Float64Array(TARGET_DOF), new Float64Array(TARGET_DOF));
          const zero = (a.get('cost_zero')!.data as Float64Array)[p];
          expect(Math.abs(sampler.run(1, t + 1, 0, 1, 1).costs[0] - zero)).toBeLessThan(1e-6 * (1 + zero));
        }
      }
    } finally {
      sampler.free();
    }
  });

  it('without noise the start state is the data state', async () => {
    const dir = tmp('noise0');
    await run(dir, { noise: '0', mirror: false, frames: '100:102', generations: '1' });
    for (const f of npzFiles(dir)) {
      const a = arraysOf(join(dir, f));
      const s = a.get('state')!.data as Float64Array, r = a.get('reference_prev')!.data as Float64Array;
      expect(Math.max(...Array.from(s, (v, i) => Math.abs(v - r[i])))).toBeLessThan(1e-12);
    }
  }, 60_000);
});

describe('pseudo-gt determinism, resume and shards', () => {
  it('gives identical bits on 2 workers', async () => {
    const dir = tmp('w2');
    await run(dir, { workers: '2' });
    expect(npzFiles(dir)).toEqual(npzFiles(dirA));
    for (const f of npzFiles(dirA)) expect(dataBits(join(dir, f)), f).toBe(dataBits(join(dirA, f)));
  }, 120_000);

  it('skips complete files on a rerun and redoes only a deleted one, with the same bits', async () => {
    const files = npzFiles(dirA);
    const before = new Map(files.map((f) => [f, { bits: dataBits(join(dirA, f)), mtime: statSync(join(dirA, f)).mtimeMs }]));
    const again = await run(dirA);
    expect(again).toMatchObject({ unitsWritten: 0, unitsSkipped: 6, pairs: 0 });
    const victim = files[4];
    unlinkSync(join(dirA, victim));
    const resumed = await run(dirA);
    expect(resumed).toMatchObject({ unitsWritten: 1, unitsSkipped: 5, files: [victim], pairs: 2 });
    for (const f of files) {
      expect(dataBits(join(dirA, f)), f).toBe(before.get(f)!.bits);
      if (f !== victim) expect(statSync(join(dirA, f)).mtimeMs).toBe(before.get(f)!.mtime);
    }
    expect(readdirSync(dirA).filter((f) => f.includes('.tmp-'))).toEqual([]);
  }, 120_000);

  it('refuses to mix runs with other settings in one directory', async () => {
    await expect(run(dirA, { seed: '4' })).rejects.toThrow(/was made by another run \(settings differs\)/);
  });

  it('--shard 0/2 and 1/2 together cover every file exactly once, with the same bits', async () => {
    const d0 = tmp('s0'), d1 = tmp('s1');
    const s0 = await run(d0, { shard: '0/2' });
    const s1 = await run(d1, { shard: '1/2' });
    const f0 = npzFiles(d0), f1 = npzFiles(d1);
    expect(f0.length).toBeGreaterThan(0);
    expect(f1.length).toBeGreaterThan(0);
    expect(f0.filter((f) => f1.includes(f))).toEqual([]);
    expect([...f0, ...f1].sort()).toEqual(npzFiles(dirA));
    expect(s0.pairs + s1.pairs).toBe(12);
    for (const f of f0) expect(dataBits(join(d0, f))).toBe(dataBits(join(dirA, f)));
    for (const f of f1) expect(dataBits(join(d1, f))).toBe(dataBits(join(dirA, f)));
  }, 120_000);
});

describe('pseudo-gt bad input', () => {
  const out = tmp('bad');
  it.each([
    [{ shard: '2/2' }, /--shard 2\/2: i must be in \[0, 1\]/],
    [{ generations: '0' }, /--generations: must be an integer in \[1, 10000\], got '0'/],
    [{ population: '1' }, /--population: must be an integer in \[2, 4096\]/],
    [{ pairsPerShard: 'many' }, /--pairs-per-shard: must be an integer/],
    [{ sigma0: '0' }, /--sigma0: must be a number in \(0, 10\]/],
    [{ noise: '-1' }, /--noise: must be a number in \[0, 100\]/],
    [{ frames: '5:3' }, /--frames: B must be greater than A/],
    [{ workers: '0' }, /--workers: must be an integer in \[1, 64\]/],
  ])('rejects %o', async (extra, message) => {
    await expect(run(out, extra)).rejects.toThrow(message);
    expect(existsSync(out) ? npzFiles(out) : []).toEqual([]);
  });

  it('names a missing file, a corrupt motion and its field, and an empty frame range', async () => {
    const dir = tmp('corrupt');
    const missing = join(dir, 'missing.bvh');
    await expect(run(out, {}, [missing])).rejects.toThrow(`cannot read ${missing}`);
    const corrupt = join(dir, 'corrupt.bvh');
    writeFileSync(corrupt, readFileSync(clip, 'utf8').replace(/Frames:\s*\d+/, 'Frames: lots'));
    await expect(run(out, {}, [clip, corrupt])).rejects.toThrow(new RegExp(`${corrupt.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}: .*Frames`));
    const npz = join(dir, 'broken.npz');
    writeFileSync(npz, Buffer.from('PK\x03\x04 not a zip'));
    await expect(run(out, {}, [npz])).rejects.toThrow(/broken\.npz: zip: expected a complete \.npz/);
    await expect(run(out, { frames: '100000:100005' })).rejects.toThrow(/no pair of consecutive frames/);
    expect(npzFiles(out)).toEqual([]);
  });

  it('exits with 1 and a message from the command line', async () => {
    const chunks: string[] = [];
    const write = process.stderr.write.bind(process.stderr);
    process.stderr.write = ((s: string) => (chunks.push(String(s)), true)) as typeof process.stderr.write;
    try {
      expect(await main(['node', 'mocon', 'pseudo-gt', clip, '--out', out, '--shard', '1/x'])).toBe(1);
    } finally {
      process.stderr.write = write;
    }
    expect(chunks.join('')).toMatch(/mocon: error: --shard must look like i\/n/);
  });
});
