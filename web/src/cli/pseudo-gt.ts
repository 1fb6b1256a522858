// `mocon pseudo-gt MOTION... --out DIR`: pseudo ground truth for the prior
// (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.3; docs/pseudo-gt.md):
// CMA-ES on pairs of consecutive frames
// from noisy start states, on all cores, as `.npz` units of P pairs each,
// atomic (a rerun skips what is done), split over machines by `--shard i/n`.
import { mkdirSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { extname, resolve } from 'node:path';

import { SingleBar } from 'cli-progress';
import type { Command } from 'commander';

import { withGracefulStop } from './interrupt';

import { parseShard, readManifest, relativeKey, sha256Hex } from '../batch/manifest';
import { removeStaleTemporaries, wasmSha256 } from '../batch/sidecar';
import { loadCoreNode } from '../engine/load-node';
import {
  DEFAULT_PSEUDO_GT, planUnits, runUnits, scanClips, unitsOfShard, type ClipInput, type PseudoGtSettings, type PseudoGtSummary,
} from '../prior/pseudo-gt';
import { SamplerPool } from '../tracking/pool';
import { spawnNodeWorker } from '../tracking/pool-node';
import { DEFAULT_WEIGHTS } from '../tracking/tracker';
import { READ_EXTENSIONS } from '../motion/types';
import { parseFrames } from './track';
import { intIn, numberIn } from '../fields';

export interface PseudoGtOptions {
  out: string; pairsPerShard: string; mirror?: boolean; seed: string; shard?: string; workers?: string; frames?: string;
  generations: string; population: string; sigma0: string; noise: string; quiet?: boolean;
}

const int = (name: string, v: string, min: number, max: number): number => intIn(`--${name}`, v, min, max);
const real = (name: string, v: string, min: number, max: number, open = false): number => numberIn(`--${name}`, v, min, max, open);

/** The settings of the options, checked. */
export function pseudoGtSettings(o: PseudoGtOptions): { settings: PseudoGtSettings; workers: number } {
  const [first, last] = parseFrames(o.frames);
  return {
    settings: {
      seed: int('seed', o.seed, 0, 2 ** 31 - 1),
      generations: int('generations', o.generations, 1, 10000),
      population: int('population', o.population, 2, 4096),
      sigma0: real('sigma0', o.sigma0, 0, 10, true),
      noise: real('noise', o.noise, 0, 100),
      pairsPerShard: int('pairs-per-shard', o.pairsPerShard, 1, 1_000_000),
      first, last, mirror: !!o.mirror,
    },
    workers: int('workers', o.workers ?? String(availableParallelism()), 1, 64),
  };
}

const MOTION_EXTENSIONS: readonly string[] = READ_EXTENSIONS.map((e) => `.${e}`);

/**
 * The clips of the arguments: motion files (named relative to the current
 * directory), manifests or globs (relative to their root, as `mocon batch`).
 */
export function resolveInputs(args: readonly string[], cwd = process.cwd()): ClipInput[] {
  if (args.length === 0) throw new Error('pseudo-gt: give at least one motion file, manifest or glob');
  const byRel = new Map<string, ClipInput>();
  const add = (rel: string, abs: string): void => {
    const had = byRel.get(rel);
    if (had && had.abs !== abs) throw new Error(`pseudo-gt: two inputs have the same name ${rel} (${had.abs}, ${abs}); names pick shards and random numbers, so they must be unique`);
    byRel.set(rel, { rel, abs });
  };
  for (const arg of args) {
    if (MOTION_EXTENSIONS.includes(extname(arg).toLowerCase()) && !/[*?[\]{}]/.test(arg)) {
      const abs = resolve(cwd, arg);
      add(relativeKey(cwd, abs), abs);
    } else {
      for (const e of readManifest(arg, cwd).entries) add(e.rel, e.abs);
    }
  }
  return [...byRel.values()].sort((a, b) => (a.rel < b.rel ? -1 : a.rel > b.rel ? 1 : 0));
}

export async function runPseudoGt(
  args: readonly string[], o: PseudoGtOptions, log: (s: string) => void = (s) => process.stderr.write(s + '\n'),
): Promise<PseudoGtSummary> {
  const { settings, workers } = pseudoGtSettings(o);
  const shard = parseShard(o.shard);
  const clips = scanClips(resolveInputs(args));
  const all = planUnits(clips, settings);
  if (all.length === 0) throw new Error(`pseudo-gt: no pair of consecutive frames in ${o.frames ?? 'the whole clips'} of ${clips.length} clip(s)`);
  const units = unitsOfShard(all, shard);
  mkdirSync(o.out, { recursive: true });
  removeStaleTemporaries(o.out);

  const core = await loadCoreNode();
  const character = core.buildCharacter();
  const pool = await SamplerPool.create(workers, spawnNodeWorker, {
    type: 'init', joints: null, options: {}, maxStarts: 1, maxKeep: 1, weights: DEFAULT_WEIGHTS,
  });
  const bar = o.quiet ? null : new SingleBar({
    format: 'pseudo-gt [{bar}] {value}/{total} pairs | {pps} pairs/s | ETA {eta_formatted} | {files} files written',
    stream: process.stderr, hideCursor: true,
  });
  let started = false;
  let summary: PseudoGtSummary;
  let stopped = false;
  try {
    summary = await withGracefulStop('stopping: finishing the files in progress; a rerun redoes what is missing', log, (signal) => { signal.addEventListener('abort', () => (stopped = true)); return runUnits(units, {
      out: o.out, settings, shard, character, pool, weights: DEFAULT_WEIGHTS, signal,
      engine: { version: core.version(), wasmSha256: wasmSha256(), characterSha256: sha256Hex(character.mjcf) },
      onProgress: (p) => {
        if (!started) bar?.start(p.total, 0, { pps: '0.00', files: 0 });
        started = true;
        bar?.update(p.done, { pps: p.pairsPerSecond.toFixed(2), files: p.unitsWritten });
      },
    }); });
  } finally {
    bar?.stop();
    pool.close();
    character.free();
  }
  const s = summary;
  log(
    `${stopped ? 'stopped' : 'done'}: shard ${shard.index}/${shard.count}: ${s.units} files (${s.unitsSkipped} already complete, ${s.unitsWritten} written)` +
      ` | ${s.pairs} pairs in ${s.seconds.toFixed(1)} s = ${s.pairsPerSecond.toFixed(2)} pairs/s on ${s.workers} workers (${(s.pairsPerSecond / s.workers).toFixed(2)} per worker)` +
      (s.pairs ? ` | mean cost ${s.meanCost.toFixed(3)} vs ${s.meanCostZero.toFixed(3)} at offset 0, ${(100 * s.improved).toFixed(0)}% of pairs at or below it` : '') +
      ` | ${o.out}`,
  );
  return s;
}

export function registerPseudoGt(program: Command): void {
  const d = DEFAULT_PSEUDO_GT;
  program
    .command('pseudo-gt')
    .description('pseudo ground truth for the prior: CMA-ES on consecutive frame pairs from noisy start states (docs/pseudo-gt.md)')
    .argument('<motion...>', "motion files (.npz, .json, .bvh), manifests (one path or glob per line) or globs such as 'data/**/*.bvh'")
    .requiredOption('--out <dir>', 'output directory: NAME[.mirror].CHUNK.npz per unit of pairs')
    .option('--pairs-per-shard <n>', 'pairs per output file', String(d.pairsPerShard))
    .option('--mirror', 'also the left-right mirror of every clip')
    .option('--seed <n>', 'random seed (start-state noise and CMA-ES)', String(d.seed))
    .option('--shard <i/n>', 'take shard i of n of the output files (by sha256 of clip path and file index); auto/n reads i from JOB_COMPLETION_INDEX')
    .option('--workers <n>', 'worker threads (default: one per core)')
    .option('--frames <A:B>', 'frame range at 30 Hz of every clip, inclusive (default: all)')
    .option('--generations <n>', 'CMA-ES generations', String(d.generations))
    .option('--population <n>', 'CMA-ES population', String(d.population))
    .option('--sigma0 <rad>', 'CMA-ES initial step size', String(d.sigma0))
    .option('--noise <scale>', 'scale of the start-state noise (0: the data state)', String(d.noise))
    .option('--quiet', 'no progress bar')
    .action(async (motions: string[], o: PseudoGtOptions) => {
      await runPseudoGt(motions, o);
    });
}
