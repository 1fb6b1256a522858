// The tracker in Node: determinism over worker counts and against the native
// build, bad input, worker replacement, the CLI.
import { execFile, execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { EngineError, type Character, type Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { readMotion } from '../../web/src/motion/index';
import { SamplerPool, type WorkerPort } from '../../web/src/tracking/pool';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { makeReference, qposJoints, STEP_QUATS, type TrackingReference } from '../../web/src/tracking/reference';
import { referenceContacts } from '../../web/src/tracking/contacts';
import { trackMotion, type SessionHooks } from '../../web/src/tracking/session';
import { DEFAULT_WEIGHTS, resultHash, track } from '../../web/src/tracking/tracker';
import { ROBUST_STANCE } from '../../web/src/tracking/modes';
import { trackSettings } from '../../web/src/cli/track';

const boxing = resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh');
const init = { type: 'init', joints: null, options: {}, maxStarts: 8, maxKeep: 8, weights: DEFAULT_WEIGHTS } as const;
const small = { samples: 48, saved: 6, seed: 11, first: 0, last: 6 };

let core: Core;
let ch: Character;
let ref: TrackingReference;
beforeAll(async () => {
  core = await loadCoreNode();
  ch = core.buildCharacter();
  const sim = ch.simulate();
  // on its lowest point, the floor the scenarios below (rollbacks, falls) were set up on
  ref = makeReference(demoMotion(readFileSync(boxing, 'utf8')), ch, sim, null, 'lowest');
  sim.free();
});
afterAll(() => ch.free());

async function trackWith(workers: number): Promise<string> {
  const pool = await SamplerPool.create(workers, spawnNodeWorker, init);
  try {
    return await resultHash(await track(ref, pool, small));
  } finally {
    pool.close();
  }
}

describe('tracker determinism', () => {
  it('gives bit-identical results on 1, 2 and 4 workers', async () => {
    const one = await trackWith(1);
    expect(await trackWith(2)).toBe(one);
    expect(await trackWith(4)).toBe(one);
    expect(one).toMatch(/^[0-9a-f]{64}$/);
  });

  it('tracks with the character options and weights of the session (gain scale 2): the same bits on 1 and 2 workers, not the default run', async () => {
    const motion = demoMotion(readFileSync(boxing, 'utf8'));
    const hooks = { options: { gainScale: 2 }, weights: { ...DEFAULT_WEIGHTS, com: 200 } };
    const run = async (workers: number, h: SessionHooks): Promise<string> =>
      resultHash((await trackMotion(core, motion, spawnNodeWorker, workers, small, h)).result);
    const scaled = await run(1, hooks);
    expect(await run(2, hooks)).toBe(scaled);
    expect(await run(1, { weights: hooks.weights })).not.toBe(scaled);
    expect(await run(1, { options: { gainScale: 2 } })).not.toBe(scaled);
  });

  it('the stance term reaches the sampler with the reference\'s planted feet: another result, the same on 1 and 2 workers, less slip', async () => {
    const motion = demoMotion(readFileSync(boxing, 'utf8'));
    const stance = { weights: { ...DEFAULT_WEIGHTS, stance: 20_000 } };
    const run = async (workers: number, h: SessionHooks) => trackMotion(core, motion, spawnNodeWorker, workers, small, h);
    const off = await run(1, {});
    const on = await run(1, stance);
    expect(await resultHash(on.result)).not.toBe(await resultHash(off.result));
    expect(await resultHash((await run(2, stance)).result)).toBe(await resultHash(on.result));
    // horizontal travel of the ankles over the frames the reference has that foot planted (the demo starts on both feet)
    const labels = referenceContacts(on.reference);
    const slip = (r: typeof on): number => {
      const j = qposJoints(r.result.qpos, r.reference.description);
      let s = 0, n = 0;
      for (let f = 1; f < r.result.frames; f++) {
        for (const [foot, joint] of [['left', 7], ['right', 8]] as const) {
          if (!labels[foot][r.result.first + f]) continue;
          const a = 3 * ((f - 1) * 24 + joint), b = 3 * (f * 24 + joint);
          s += Math.hypot(j[b] - j[a], j[b + 1] - j[a + 1]);
          n++;
        }
      }
      expect(n).toBeGreaterThan(0);
      return s / n;
    };
    const [slipOff, slipOn] = [slip(off), slip(on)];
    console.log(`planted-foot slip per frame: stance off ${(1000 * slipOff).toFixed(2)} mm, on ${(1000 * slipOn).toFixed(2)} mm`);
    expect(slipOn).toBeLessThan(slipOff);
  });

  it('matches the native build of the sampler', () => {
    const native = JSON.parse(execFileSync(resolve(repoRoot, '.cache/build/native/mocon_native'), ['sampler-costs', '9', '30'], { encoding: 'utf8' })) as number[];
    const sim = ch.simulate();
    const state = sim.getState();
    sim.free();
    const s = ch.sampler(1, 0);
    const quats = new Float64Array(STEP_QUATS);
    for (let q = 0; q < quats.length; q += 4) quats[q] = 1;
    const qpos = state.subarray(1, 1 + ref.nq);
    s.setReference(qpos, qpos, new Float64Array(ref.nv), quats);
    s.setStarts(1, state, new Float64Array(51), new Float64Array(51).fill(0.1));
    const { costs } = s.run(9, 1, 0, 30, 0);
    s.free();
    // same sources, FMA contraction off, same qsort and RNG: only libm's last bits differ
    costs.forEach((c, i) => expect(Math.abs(c - native[i])).toBeLessThanOrEqual(1e-9 * Math.max(1, Math.abs(native[i]))));
  });
});

describe('tracker inputs and failures', () => {
  it('rejects a start state full of NaN with an error, and the pool keeps working', async () => {
    const s = ch.sampler(2, 2);
    const nan = new Float64Array(s.stateSize).fill(Number.NaN);
    expect(() => s.setStarts(1, nan, new Float64Array(51), new Float64Array(51))).toThrow(EngineError);
    expect(() => s.setStarts(1, nan, new Float64Array(51), new Float64Array(51))).toThrow(/start state 0 .*not finite/);
    s.free();

    const pool = await SamplerPool.create(1, spawnNodeWorker, init);
    try {
      const base = {
        seed: 1, frame: 1, qposPrev: ref.qpos.slice(0, ref.nq), qpos: ref.qpos.slice(ref.nq, 2 * ref.nq),
        qvel: ref.qvel.slice(ref.nv, 2 * ref.nv), stepQuats: new Float64Array(STEP_QUATS).fill(0.5), planted: [0, 0] as const,
        starts: 1, mean: new Float64Array(51), std: new Float64Array(51).fill(0.05), first: 0, count: 4, keep: 2,
      };
      await expect(pool.run({ ...base, states: new Float64Array(pool.stateSize).fill(Number.NaN) })).rejects.toThrow(/not finite/);
      const ok = await pool.run({ ...base, states: (() => { const x = new Float64Array(pool.stateSize); x.set(ref.qpos.subarray(0, ref.nq), 1); return x; })() });
      expect(ok.costs).toHaveLength(4);
    } finally {
      pool.close();
    }
  });

  it('replaces a worker that dies and reruns its batch with the same result', async () => {
    const expected = await trackWith(2);
    const pool = await SamplerPool.create(2, spawnNodeWorker, init);
    try {
      let killed = false;
      const result = await track(ref, pool, small, {
        onProgress: (p) => {
          if (!killed && p.done === 2) {
            killed = true;
            pool.crashWhenBusyForTest(0); // mid-batch of the next frame
          }
        },
      });
      expect(pool.restarts).toBe(1);
      expect(pool.reruns).toBe(1);
      expect(result.stats.workerRestarts).toBe(1);
      expect(await resultHash(result)).toBe(expected);
    } finally {
      pool.close();
    }
  });

  it('a worker that cannot start is an error, not a restart loop: at creation, and as a replacement', async () => {
    // a port whose script fails as it loads (a broken bundle, no wasm)
    let starts = 0;
    const broken = (): WorkerPort => {
      starts++;
      let fail: (e: Error) => void = () => {};
      return {
        post: () => setTimeout(() => fail(new Error('injected start failure')), 0),
        onMessage: () => {},
        onFailure: (cb) => (fail = cb),
        terminate: () => {},
      };
    };
    await expect(SamplerPool.create(2, broken, init)).rejects.toThrow('sampler worker failed to start: injected start failure');
    expect(starts).toBe(2); // not replaced

    // two good workers; the replacement of the one that dies mid-batch cannot start
    let spawned = 0;
    const pool = await SamplerPool.create(2, () => (spawned++ < 2 ? spawnNodeWorker() : broken()), init);
    try {
      let killed = false;
      const run = track(ref, pool, small, {
        onProgress: (p) => {
          if (!killed && p.done === 2) {
            killed = true;
            pool.crashWhenBusyForTest(0);
          }
        },
      });
      await expect(run).rejects.toThrow('sampler worker failed to start: injected start failure');
      expect(spawned).toBe(3);
    } finally {
      pool.close();
    }
  });

  it('rolls back in a run longer than the saved-state lists it keeps (rollback 2, 1 retry: the last 5 frames): the same bits on 1 and 2 workers, the output chain from the first frame', async () => {
    // with 24 samples the cost climbs past 2 in a few frames: rollbacks at frames 4 and later
    const failing = { samples: 24, saved: 3, seed: 5, first: 0, last: 40, costBound: 2, rollback: 2, retries: 1 };
    const run = async (workers: number) => {
      const pool = await SamplerPool.create(workers, spawnNodeWorker, init);
      try {
        return await track(ref, pool, failing);
      } finally {
        pool.close();
      }
    };
    const one = await run(1);
    expect(one.stats.retries).toBeGreaterThanOrEqual(3);
    expect(one.frames).toBe(41);
    expect(one.failedFrames.at(-1)).toBeGreaterThan(20);
    expect(Array.from(one.qpos.subarray(0, ref.nq))).toEqual(Array.from(ref.qpos.subarray(0, ref.nq)));
    expect(Array.from(one.cost.subarray(1)).every((c) => Number.isFinite(c) && c > 0)).toBe(true);
    expect(await resultHash(await run(2))).toBe(await resultHash(one));
  });

  it('with stopAtFall ends the run at the first frame given up with the pelvis down; without it tracks on to the end', async () => {
    // 20 samples from 2 saved states cannot hold the demo for 2 s
    const falling = { samples: 20, saved: 2, seed: 11, first: 0, last: 60 };
    const pool = await SamplerPool.create(2, spawnNodeWorker, init);
    try {
      const full = await track(ref, pool, falling);
      const stopped = await track(ref, pool, { ...falling, stopAtFall: true });
      expect(full.frames).toBe(61);
      expect(full.success).toBe(false);
      const last = stopped.frames - 1;
      expect(last).toBeLessThan(60);
      expect(stopped.success).toBe(false);
      expect(stopped.failedFrames.at(-1)).toBe(last);
      expect(full.failedFrames).toContain(last);
      // the frame it stopped at has the pelvis down, the frames before it did not stop it
      expect(stopped.qpos[last * ref.nq + 2]).toBeLessThan(ref.qpos[last * ref.nq + 2] - stopped.settings.fallDrop);
      expect(stopped.stats.samplesEvaluated).toBeLessThan(full.stats.samplesEvaluated);
    } finally {
      pool.close();
    }
  });

  it('refuses impossible settings with a clear message', async () => {
    const pool = await SamplerPool.create(1, spawnNodeWorker, init);
    try {
      await expect(track(ref, pool, { ...small, saved: 100, samples: 10 })).rejects.toThrow(/saved/);
      await expect(track(ref, pool, { ...small, first: 5, last: 5 })).rejects.toThrow(/at least two frames/);
    } finally {
      pool.close();
    }
  });
});

describe('mocon track (CLI)', () => {
  const run = promisify(execFile);
  const cli = resolve(repoRoot, 'bin/mocon.js');
  const dir = mkdtempSync(join(tmpdir(), 'mocon-track-'));

  it('tracks a frame range, writes the motion with its simulation arrays, prints the hash', async () => {
    const out = join(dir, 'out.npz');
    const { stderr } = await run('node', [cli, 'track', boxing, '--out', out, '--samples', '40', '--saved', '4', '--frames', '0:5', '--workers', '2', '--quiet']);
    expect(stderr).toMatch(/result hash [0-9a-f]{64}/);
    expect(stderr).toMatch(/6 frames/);
    const m = readMotion(readFileSync(out), 'out.npz');
    expect(m.frames).toBe(6);
    expect(m.fps).toBe(30);
  });

  it('says where a failed run fell, and in how many frames its input is unbalanced', async () => {
    // 20 samples from 2 saved states cannot hold the demo for 2 s
    // (a failed run exits with code 3)
    const failed = await run('node', [cli, 'track', boxing, '--out', join(dir, 'fell.npz'), '--samples', '20', '--saved', '2', '--frames', '0:60', '--workers', '2', '--quiet', '--no-prior', '--mode', 'paper', '--floor', 'lowest'])
      .then(() => null, (e: { code: number; stderr: string }) => e);
    expect(failed?.code).toBe(3);
    // off track before it fell: the success rule's first failing frame, then the frames the tracker gave up and where it fell
    expect(failed?.stderr).toMatch(/^failed at frame \d+: off track: .*: 61 frames \| frames given up: [\d, …]+ \(fell at \d+\) \|/m);
    // a paper-mode run that fell is pointed to the robust mode
    expect(failed?.stderr).toMatch(/^hint: the robust mode \(400 saved states, .*without a fall in 10 of 10 seeds: --mode robust$/m);
    // the raw file is grounded by its last frames, where the boxer lies on
    // the floor, so its standing start floats ~10 cm: nothing can carry it
    expect(failed?.stderr).toMatch(/^input balance: unbalanced in 61 of 61 frames \(0–60\): the centre of pressure they need is over 5 cm off the support, 61 of them with no body point within 3 cm of the floor, /m);
  });

  it('fails clearly on bad arguments', async () => {
    for (const [args, msg] of [
      [['--frames', '9:3'], /--frames: B must be greater than A/],
      [['--samples', '10', '--saved', '20'], /--saved \(20\) cannot exceed --samples \(10\)/],
      [['--workers', '0'], /--workers: must be an integer/],
      [['--mode', 'fast'], /--mode: one of paper, robust expected, got 'fast'/],
      [['--mode', 'robust', '--samples', '100'], /--saved \(400\) cannot exceed --samples \(100\)/],
    ] as const) {
      await expect(run('node', [cli, 'track', boxing, '--out', join(dir, 'x.npz'), ...args])).rejects.toMatchObject({ stderr: expect.stringMatching(msg), code: 1 });
    }
    await expect(run('node', [cli, 'track', join(dir, 'missing.bvh'), '--out', join(dir, 'x.npz')])).rejects.toMatchObject({ stderr: expect.stringMatching(/cannot read .*missing\.bvh/) });
  });

  it('--mode robust, the default: 400 saved states unless --saved is given, only falls fail a frame, Table 1 gains and force limits × 2 and weights B', () => {
    const robust = trackSettings({ samples: '1000', seed: '1', mode: 'robust' }, 1);
    expect(robust.mode).toBe('robust');
    expect(robust.settings).toMatchObject({ samples: 1000, saved: 400, costBound: Infinity });
    expect(robust.control).toEqual({ options: { gainScale: 2, forceScale: 2, dampingInMass: true, solverIterations: 5 }, weights: { ...DEFAULT_WEIGHTS, root: 5, com: 200, balance: 5000, stance: ROBUST_STANCE } });
    expect(trackSettings({ samples: '1000', seed: '1', saved: '50', mode: 'robust' }, 1).settings.saved).toBe(50);
    expect(trackSettings({ samples: '1000', seed: '1' }, 1).mode).toBe('robust');
    const paper = trackSettings({ samples: '1000', seed: '1', mode: 'paper' }, 1);
    expect(paper.mode).toBe('paper');
    expect(paper.settings).toMatchObject({ saved: 20, costBound: 25 });
    expect(paper.control).toEqual({ options: { substeps: 2 }, weights: DEFAULT_WEIGHTS });
  });

  it('--stance W sets the stance-foot weight over the mode\'s and nothing else; a bad one names the option', () => {
    const robust = trackSettings({ samples: '1000', seed: '1' }, 1).control.weights;
    expect(trackSettings({ samples: '1000', seed: '1', stance: '20000' }, 1).control.weights).toEqual({ ...robust, stance: 20000 });
    expect(trackSettings({ samples: '1000', seed: '1', mode: 'paper', stance: '5' }, 1).control.weights).toEqual({ ...DEFAULT_WEIGHTS, stance: 5 });
    for (const bad of ['-1', 'much', '']) expect(() => trackSettings({ samples: '1000', seed: '1', stance: bad }, 1)).toThrow(/--stance/);
  });

  it('tracks under the mode it is given and names it in the summary', async () => {
    const args = (mode: string): string[] => [cli, 'track', boxing, '--out', join(dir, `${mode}.npz`), '--samples', '40', '--saved', '4', '--frames', '0:3', '--workers', '1', '--quiet', '--no-prior', '--mode', mode];
    const hash = (stderr: string): string => /result hash ([0-9a-f]{64})/.exec(stderr)![1];
    const paper = (await run('node', args('paper'))).stderr;
    const robust = (await run('node', args('robust'))).stderr;
    expect(paper).toMatch(/^mode: paper \(Table 1 gains × 1, force limits × 1, 2 MuJoCo steps per control step, Kd as joint damping, PGS 10 iterations, 4 saved states, cost weights pose 2 root 30 effector 20 balance 50 CoM 20, a frame fails at a fall or above cost 25\)$/m);
    expect(robust).toMatch(/^mode: robust \(Table 1 gains × 2, force limits × 2, 1 MuJoCo step per control step, Kd in the joints' mass, PGS 5 iterations, 4 saved states, cost weights pose 2 root 5 effector 20 balance 5000 CoM 200 stance 20000, only a fall fails a frame\)$/m);
    expect(hash(robust)).not.toBe(hash(paper));
  });

  it('stops cleanly on Ctrl-C and writes what is done', async () => {
    const out = join(dir, 'partial.npz');
    const child = spawn('node', [cli, 'track', boxing, '--out', out, '--samples', '200', '--saved', '4', '--workers', '1']);
    let err = '';
    // interrupted once its first frame is done: on a pipe the progress bar
    // prints a plain line when it starts, after the first frame
    const exited = new Promise<number | null>((r) => child.on('exit', r));
    await new Promise<void>((started, died) => {
      child.stderr.on('data', (d) => {
        err += d;
        if (/tracking \[.*\] \d+\/\d+ frames/.test(err)) started();
      });
      void exited.then((c) => died(new Error(`mocon track exited (${c}) before its first frame: ${err}`)));
    });
    child.kill('SIGINT');
    const code = await exited;
    expect(err).toMatch(/cancelled: \d+ frames/);
    expect(code).toBe(0);
    expect(existsSync(out)).toBe(true);
    expect(readMotion(readFileSync(out), 'partial.npz').frames).toBeGreaterThan(1);
  });
});
