// `mocon track IN --out OUT`: physics-based tracking of a motion file in
// Node, on worker_threads (the same engine and tracker as the browser).
import { readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { basename } from 'node:path';

import { SingleBar } from 'cli-progress';
import type { Command } from 'commander';

import { loadCoreNode } from '../engine/load-node';
import { formatOf, readMotion, writeMotion } from '../motion/index';
import { physicalToReference } from '../tracking/export';
import { SamplerPool } from '../tracking/pool';
import { spawnNodeWorker } from '../tracking/pool-node';
import { makeReference } from '../tracking/reference';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS, resultHash, track, type PhysicalMotion } from '../tracking/tracker';

interface TrackOptions {
  out: string; samples: string; saved: string; seed: string; workers?: string; frames?: string; quiet?: boolean;
}

function int(name: string, v: string, min: number, max: number): number {
  const n = Number(v);
  if (!Number.isInteger(n) || n < min || n > max) throw new Error(`--${name} must be an integer in [${min}, ${max}], got '${v}'`);
  return n;
}

/** "A:B" → [A, B] (inclusive; either side may be empty). */
export function parseFrames(v: string | undefined): [number, number] {
  if (v === undefined) return [0, Infinity];
  const m = /^(\d*):(\d*)$/.exec(v);
  if (!m) throw new Error(`--frames must look like A:B (e.g. 0:299), got '${v}'`);
  const a = m[1] ? Number(m[1]) : 0;
  const b = m[2] ? Number(m[2]) : Infinity;
  if (!(b > a)) throw new Error(`--frames: B must be greater than A, got '${v}'`);
  return [a, b];
}

export function physicalExtras(m: PhysicalMotion): Record<string, { shape: number[]; data: ArrayLike<number> }> {
  return {
    sim_qpos: { shape: [m.frames, m.nq], data: m.qpos },
    sim_cost: { shape: [m.frames], data: m.cost },
    sim_contacts: { shape: [m.frames, 3], data: m.contacts },
    sim_torques: { shape: [m.frames, 51], data: m.torques },
    sim_failed_frames: { shape: [m.failedFrames.length], data: m.failedFrames },
  };
}

export async function runTrack(input: string, o: TrackOptions, log: (s: string) => void = (s) => process.stderr.write(s + '\n')): Promise<{ result: PhysicalMotion; hash: string }> {
  const outFormat = formatOf(o.out);
  const samples = int('samples', o.samples, 1, 1_000_000);
  const saved = int('saved', o.saved, 1, 4096);
  if (saved > samples) throw new Error(`--saved (${saved}) cannot exceed --samples (${samples})`);
  const seed = int('seed', o.seed, 0, 2 ** 31 - 1);
  const workers = int('workers', o.workers ?? String(availableParallelism()), 1, 64);
  const [first, last] = parseFrames(o.frames);
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  const motion = readMotion(bytes, basename(input));

  const core = await loadCoreNode();
  const character = core.buildCharacter();
  const sim = character.simulate();
  const ref = makeReference(motion, character, sim);
  sim.free();
  if (first >= ref.frames - 1) throw new Error(`--frames: the motion has ${ref.frames} frames at 30 Hz, cannot start at ${first}`);

  const pool = await SamplerPool.create(workers, spawnNodeWorker, {
    type: 'init', joints: null, options: {}, maxStarts: saved, maxKeep: saved, weights: DEFAULT_WEIGHTS,
  });
  const abort = new AbortController();
  const onSigint = (): void => {
    log('\nstopping after this frame (Ctrl-C again to quit at once)…');
    abort.abort();
    process.once('SIGINT', () => process.exit(130));
  };
  process.once('SIGINT', onSigint);
  const bar = o.quiet ? null : new SingleBar({
    format: 'tracking [{bar}] {value}/{total} frames | {fps} frames/s | ETA {eta_formatted} | best cost {cost} | retries {retries}',
    stream: process.stderr, hideCursor: true,
  });
  const total = Math.min(ref.frames - 1, last) - first;
  bar?.start(total, 0, { fps: '0.00', cost: '-', retries: 0 });
  let result: PhysicalMotion;
  try {
    result = await track(ref, pool, { ...DEFAULT_SETTINGS, samples, saved, seed, first, last }, {
      signal: abort.signal,
      onProgress: (p) => bar?.update(p.done, { fps: p.framesPerSecond.toFixed(2), cost: p.bestCost.toFixed(2), retries: p.retries }),
    });
  } finally {
    bar?.stop();
    pool.close();
    process.removeListener('SIGINT', onSigint);
  }
  const physical = physicalToReference(result, ref);
  writeFileSync(o.out, writeMotion(physical, outFormat, { npz: { extra: physicalExtras(result) } }));
  character.free();
  const hash = await resultHash(result);
  const s = result.stats;
  log(
    `${result.cancelled ? 'cancelled' : result.success ? 'success' : 'FAILED'}: ${result.frames} frames` +
      (result.failedFrames.length ? `, failed at ${result.failedFrames.slice(0, 10).join(', ')}${result.failedFrames.length > 10 ? ', …' : ''}` : '') +
      ` | ${s.seconds.toFixed(1)} s | ${(s.samplesEvaluated / s.seconds).toFixed(0)} samples/s on ${s.workers} workers | ${s.retries} retries` +
      ` | ${o.out}\nresult hash ${hash}`,
  );
  return { result, hash };
}

export function registerTrack(program: Command): void {
  program
    .command('track')
    .description('track a motion (.npz, .json, .bvh) with the physical character; writes the simulated motion')
    .argument('<input>', 'motion file')
    .requiredOption('--out <file>', 'output (.npz, .json or .bvh; .npz also holds qpos, costs, contacts, torques)')
    .option('--samples <n>', 'samples per frame', String(DEFAULT_SETTINGS.samples))
    .option('--saved <k>', 'saved start states per frame', String(DEFAULT_SETTINGS.saved))
    .option('--seed <n>', 'random seed', String(DEFAULT_SETTINGS.seed))
    .option('--workers <n>', 'worker threads (default: one per core)')
    .option('--frames <A:B>', 'frame range at 30 Hz, inclusive (default: all)')
    .option('--quiet', 'no progress bar')
    .action(async (input: string, o: TrackOptions) => {
      const { result } = await runTrack(input, o);
      if (!result.success && !result.cancelled) process.exitCode = 3;
    });
}
