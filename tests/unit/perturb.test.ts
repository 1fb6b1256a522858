// The synthetic estimator noise (motion/perturb.ts): its measured figures
// per level, determinism by seed, and refusal of bad arguments.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { perturbArgs, perturbFile } from '../../web/src/cli/perturb';
import { readMotion, writeMotion } from '../../web/src/motion/index';
import {
  APP_NOISE_SEED, LEVEL_SCALE, NOISE_MODEL, PERTURB_LEVELS, perturbationStats, perturbMotion, type PerturbLevel,
} from '../../web/src/motion/perturb';
import { randomMotion, repo } from './motion-fixtures';

const dir = mkdtempSync(join(tmpdir(), 'mocon-perturb-'));
const clip = randomMotion(1200, 11, 0.8); // 40 s at 30 Hz

describe('perturbMotion statistics', () => {
  const runs = PERTURB_LEVELS.map((level) => ({ level, p: perturbMotion(clip, { level, seed: 5 }) }));

  it.each(PERTURB_LEVELS)('level %i: rotation RMS, root jitter, height offset and spikes as documented', (level) => {
    const { p } = runs.find((r) => r.level === level)!;
    const s = perturbationStats(clip, p.motion, p.spikeFrames);
    const k = LEVEL_SCALE[level];
    expect(s.jointRmsDeg).toBeGreaterThan(0.9 * k * NOISE_MODEL.jointRmsDeg);
    expect(s.jointRmsDeg).toBeLessThan(1.1 * k * NOISE_MODEL.jointRmsDeg);
    for (const sd of s.rootJitter) {
      expect(sd).toBeGreaterThan(0.9 * k * NOISE_MODEL.rootJitter);
      expect(sd).toBeLessThan(1.1 * k * NOISE_MODEL.rootJitter);
    }
    expect(Math.abs(p.heightOffset)).toBeCloseTo(k * NOISE_MODEL.heightOffset, 12);
    expect(Math.abs(s.heightOffset - p.heightOffset)).toBeLessThan(0.1 * k * NOISE_MODEL.heightOffset);
    // correlated over time: near 1 a tenth of a second apart, gone half a second apart
    expect(s.correlation.lag01).toBeGreaterThan(0.6);
    expect(Math.abs(s.correlation.lag05)).toBeLessThan(0.15);
    // spikes are large where they are
    expect(p.spikes.length).toBeGreaterThan(0);
    expect(s.spikeJointRmsDeg!).toBeGreaterThan(0.85 * NOISE_MODEL.spikeFactor * k * NOISE_MODEL.jointRmsDeg);
  });

  it('levels differ by scale only: the same seed gives level 2 twice level 1, and its spikes among level 3\'s', () => {
    const [p1, p2, p3] = runs.map((r) => r.p);
    for (const t of [0, 17, 600]) {
      for (const k of [0, 1]) {
        expect(p2.motion.trans[3 * t + k] - clip.trans[3 * t + k]).toBeCloseTo(2 * (p1.motion.trans[3 * t + k] - clip.trans[3 * t + k]), 9);
      }
    }
    expect(p1.spikes.every((t) => p2.spikes.includes(t))).toBe(true);
    expect(p2.spikes.every((t) => p3.spikes.includes(t))).toBe(true);
    expect(p3.spikes.length).toBeGreaterThan(p1.spikes.length);
  });

  it('spikes are rare: about 0.25 per second at level 2 over many seeds, one 30 Hz frame each', () => {
    let spikes = 0, frames = 0;
    for (let seed = 100; seed < 104; seed++) {
      const p = perturbMotion(clip, { level: 2, seed });
      spikes += p.spikes.length;
      frames += p.spikeFrames.length;
    }
    const seconds = (4 * clip.frames) / clip.fps;
    expect(spikes / seconds).toBeGreaterThan(0.15);
    expect(spikes / seconds).toBeLessThan(0.4);
    expect(frames).toBe(spikes);
  });

  it('a 120 Hz clip gets the same figures: correlation in seconds, spikes of 1/30 s (4 frames)', () => {
    const fast = randomMotion(2400, 3, 0.8, 120);
    const p = perturbMotion(fast, { level: 2, seed: 9 });
    const s = perturbationStats(fast, p.motion, p.spikeFrames);
    expect(s.jointRmsDeg).toBeGreaterThan(4.5);
    expect(s.jointRmsDeg).toBeLessThan(5.5);
    expect(s.correlation.lag01).toBeGreaterThan(0.6);
    expect(Math.abs(s.correlation.lag05)).toBeLessThan(0.15);
    expect(p.spikes.length).toBeGreaterThan(0);
    for (const t of p.spikes) for (let k = 0; k < 4; k++) if (t + k < fast.frames) expect(p.spikeFrames).toContain(t + k);
  });
});

describe('perturbMotion determinism', () => {
  const short = randomMotion(90, 4);

  it('same seed, same bytes (json and bvh); another seed, other bytes; the input unchanged', () => {
    const before = new Float64Array(short.poses);
    const a = perturbMotion(short, { level: 2, seed: 42 }).motion;
    const b = perturbMotion(short, { level: 2, seed: 42 }).motion;
    const c = perturbMotion(short, { level: 2, seed: 43 }).motion;
    // (.npz is left out: its zip entries carry the time of writing)
    for (const format of ['json', 'bvh'] as const) {
      expect(Buffer.from(writeMotion(a, format)).equals(Buffer.from(writeMotion(b, format)))).toBe(true);
      expect(Buffer.from(writeMotion(a, format)).equals(Buffer.from(writeMotion(c, format)))).toBe(false);
    }
    expect(short.poses).toEqual(before);
  });

  it('the height offset floats for some seeds and sinks for others', () => {
    const signs = new Set([1, 2, 3, 4, 5, 6, 7, 8].map((seed) => Math.sign(perturbMotion(short, { level: 1, seed }).heightOffset)));
    expect(signs).toEqual(new Set([1, -1]));
  });

  it('the CLI writes the same file for the same seed, in any format it reads', () => {
    const src = join(dir, 'clean.json');
    writeFileSync(src, writeMotion(short, 'json'));
    const outs = ['a.json', 'b.json', 'c.bvh'].map((n) => join(dir, n));
    perturbFile(src, outs[0], { level: '3', seed: '7' });
    perturbFile(src, outs[1], { level: '3', seed: '7' });
    const bvh = perturbFile(src, outs[2], { level: '3', seed: '7' });
    expect(readFileSync(outs[0]).equals(readFileSync(outs[1]))).toBe(true);
    expect(bvh.frames).toBe(90);
    expect(readMotion(readFileSync(outs[2]), 'c.bvh').frames).toBe(90);
    // a .bvh in, an .npz out, and that .npz in again
    const npz = join(dir, 'd.npz');
    expect(perturbFile(outs[2], npz, { level: '1', seed: '2' }).frames).toBe(90);
    expect(perturbFile(npz, join(dir, 'e.json'), { level: '1', seed: '2' }).frames).toBe(90);
  });

  it("'demo' is the app's demo motion, which the app's noise control perturbs with seed 1", () => {
    const r = perturbFile('demo', join(dir, 'demo.json'), { level: '2', seed: String(APP_NOISE_SEED) });
    expect(r.frames).toBe(450);
    expect(r.stats.jointRmsDeg).toBeGreaterThan(4.5);
    expect(r.stats.jointRmsDeg).toBeLessThan(5.5);
  });
});

describe('perturb: bad arguments', () => {
  const short = randomMotion(30, 8);

  it.each([0, 4, 2.5, '2', null])('level %s is refused', (level) => {
    expect(() => perturbMotion(short, { level: level as PerturbLevel, seed: 1 })).toThrow(/perturb: level: expected one of 1, 2, 3/);
  });

  it.each([-1, 1.5, 2 ** 32, Number.NaN])('seed %s is refused', (seed) => {
    expect(() => perturbMotion(short, { level: 1, seed })).toThrow(/perturb: seed: expected an integer/);
  });

  it('a motion with a non-finite rotation or a short translation is refused naming the field', () => {
    const nan = { ...short, poses: new Float64Array(short.poses) };
    nan.poses[100] = Number.NaN;
    expect(() => perturbMotion(nan, { level: 1, seed: 1 })).toThrow(/poses: expected finite numbers \(element 100 is NaN\)/);
    expect(() => perturbMotion({ ...short, trans: new Float64Array(5) }, { level: 1, seed: 1 })).toThrow(/trans: expected 30 × 3 numbers/);
  });

  it('CLI strings: level and seed checked, naming the option', () => {
    expect(perturbArgs({ level: '2', seed: '0' })).toEqual({ level: 2, seed: 0 });
    for (const level of ['0', '4', '2.0', 'two', '']) expect(() => perturbArgs({ level, seed: '1' })).toThrow(/--level must be one of 1, 2, 3/);
    for (const seed of ['-1', '1.5', 'x', '4294967296']) expect(() => perturbArgs({ level: '1', seed })).toThrow(/--seed: must be an integer in \[0, 4294967295\]/);
  });

  it('mocon perturb: exit 1 and nothing written on a bad level, a bad file or a bad output name', () => {
    const run = (...args: string[]) => spawnSync(process.execPath, [resolve(repo, 'bin/mocon.js'), 'perturb', ...args], { encoding: 'utf8', timeout: 60_000 });
    const src = join(dir, 'cli.json');
    writeFileSync(src, writeMotion(short, 'json'));
    const out = join(dir, 'cli-out.json');
    const level = run(src, out, '--level', '5');
    expect(level.status).toBe(1);
    expect(level.stderr).toBe("mocon: error: --level must be one of 1, 2, 3, got '5'\n");
    const broken = join(dir, 'broken.json');
    writeFileSync(broken, '{"fps": 30, "trans": [');
    const bad = run(broken, out, '--level', '1');
    expect(bad.status).toBe(1);
    expect(bad.stderr).toMatch(/broken\.json/);
    expect(run(src, join(dir, 'out.txt'), '--level', '1').stderr).toMatch(/out\.txt: \(file name\)/);
    expect(existsSync(out)).toBe(false);
    const good = run(src, out, '--level', '2', '--seed', '3', '--json');
    expect(good.status).toBe(0);
    expect(JSON.parse(good.stdout).stats.jointRmsDeg).toBeGreaterThan(0);
    expect(readMotion(readFileSync(out), 'cli-out.json').frames).toBe(30);
  });
});
