// Pseudo ground truth for the prior (Neural MoCon, Huang et al., CVPR
// 2022, supplementary Sec. 1.3; docs/pseudo-gt.md): for
// consecutive frames (t, t + 1) of training motions (and their mirrors) a
// noisy start state from the data at t, CMA-ES (Sec. 1.2) on the tracking
// cost of frame t + 1, and what it found. Pairs of one clip variant are cut
// into units of `pairsPerShard` consecutive pairs; each unit is one `.npz`
// file, written atomically, so a rerun skips finished units and `--shard i/n`
// splits the units by a hash of their name without any coordination.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

import { unzipSync, zipSync } from 'fflate';

import { shardOf, sha256Hex, outputStem, type Shard } from '../batch/manifest';
import { differText, keyDifferences, type EngineKey } from '../batch/job-key';
import { writeFileAtomic } from '../batch/sidecar';
import { RECORD, TARGET_DOF, type Character, type CostWeights } from '../engine/core';
import { readMotion } from '../motion/index';
import { mirrorMotion } from '../motion/mirror';
import { readNpy, writeNpy } from '../motion/npy';
import type { ReferenceMotion } from '../motion/types';
import type { SamplerPool } from '../tracking/pool';
import { at30Hz, controlStepTargets, makeReference, type TrackingReference } from '../tracking/reference';
import { STATE_DIM, START_NOISE, hashWords, noisyStartState, stateVector } from './state';

export const PSEUDO_GT_FORMAT = 'mocon-pseudo-gt/1';

export interface PseudoGtSettings {
  seed: number;
  /** CMA-ES generations and population (Sec. 1.2: 30 and 6) */
  generations: number;
  population: number;
  /** CMA-ES initial step size (rad) */
  sigma0: number;
  /** multiplies START_NOISE (0: the data's own state) */
  noise: number;
  /** pairs per output file */
  pairsPerShard: number;
  /** 30 Hz frame range [first, last], inclusive; pairs (t, t + 1) inside it */
  first: number;
  last: number;
  /** also the left–right mirror of every clip */
  mirror: boolean;
}

export const DEFAULT_PSEUDO_GT: PseudoGtSettings = {
  seed: 1, generations: 30, population: 6, sigma0: 0.1, noise: 1, pairsPerShard: 256, first: 0, last: Infinity, mirror: false,
};

/** One input motion file; `rel` is its identity (names, shards, random numbers). */
export interface ClipInput {
  rel: string;
  abs: string;
}

export interface Clip extends ClipInput {
  sha256: string;
  /** frames at 30 Hz */
  frames: number;
}

/** One output file: `count` pairs from frame `first` of one clip variant. */
export interface Unit {
  clip: Clip;
  mirror: boolean;
  chunk: number;
  first: number;
  count: number;
  /** file name in the output directory */
  file: string;
}

/** The name a unit is sharded by: clip path, variant, chunk index. */
export const unitName = (u: Pick<Unit, 'clip' | 'mirror' | 'chunk'>): string => `${u.clip.rel}${u.mirror ? '#mirror' : ''}#${u.chunk}`;

function readClipMotion(c: ClipInput): { bytes: Uint8Array; motion: ReferenceMotion } {
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(c.abs);
  } catch (e) {
    throw new Error(`cannot read ${c.abs}: ${(e as Error).message}`);
  }
  return { bytes, motion: readMotion(bytes, c.abs) };
}

/** Reads every input (typed errors name the file and field) and counts its 30 Hz frames. */
export function scanClips(inputs: readonly ClipInput[]): Clip[] {
  return inputs.map((c) => {
    const { bytes, motion } = readClipMotion(c);
    const frames = at30Hz(motion).frames;
    return { ...c, sha256: sha256Hex(bytes), frames };
  });
}

/** Every unit of the clips (both variants with `mirror`), in a stable order. */
export function planUnits(clips: readonly Clip[], s: PseudoGtSettings): Unit[] {
  const units: Unit[] = [];
  for (const clip of clips) {
    const first = s.first;
    const end = Math.min(s.last, clip.frames - 1); // the last pair is (end - 1, end)
    const pairs = Math.max(0, end - first);
    for (const mirror of s.mirror ? [false, true] : [false]) {
      for (let chunk = 0; chunk * s.pairsPerShard < pairs; chunk++) {
        const a = first + chunk * s.pairsPerShard;
        units.push({
          clip, mirror, chunk, first: a, count: Math.min(s.pairsPerShard, first + pairs - a),
          file: `${outputStem(clip.rel)}${mirror ? '.mirror' : ''}.${String(chunk).padStart(4, '0')}.npz`,
        });
      }
    }
  }
  return units;
}

export const unitsOfShard = (units: readonly Unit[], shard: Shard): Unit[] => units.filter((u) => shardOf(unitName(u), shard.count) === shard.index);

/** What a unit's output depends on besides its clip's bytes; a rerun skips a file only if its key is equal. */
export interface UnitKey {
  format: typeof PSEUDO_GT_FORMAT;
  clip: string;
  clipSha256: string;
  mirror: boolean;
  chunk: number;
  first: number;
  count: number;
  settings: { seed: number; generations: number; population: number; sigma0: number; noise: number; startNoise: typeof START_NOISE; weights: CostWeights };
  engine: EngineKey;
}

export function unitKey(u: Unit, s: PseudoGtSettings, weights: CostWeights, engine: EngineKey): UnitKey {
  return {
    format: PSEUDO_GT_FORMAT, clip: u.clip.rel, clipSha256: u.clip.sha256, mirror: u.mirror, chunk: u.chunk, first: u.first, count: u.count,
    settings: { seed: s.seed, generations: s.generations, population: s.population, sigma0: s.sigma0, noise: s.noise, startNoise: START_NOISE, weights },
    engine,
  };
}

/** The `meta` entry of a pseudo-gt file (JSON): its key plus how it was made. */
export interface UnitMeta {
  key: UnitKey;
  layout: Record<string, string>;
  jointNames: string[];
  seconds: number;
  evaluations: number;
  shard: string;
}

/** The arrays of one unit, P pairs. */
export interface UnitArrays {
  state: Float64Array;          // P × 114, noisy start state at t
  reference: Float64Array;      // P × 114, reference at t + 1 (the CMA-ES target)
  referencePrev: Float64Array;  // P × 114, reference at t (the start state without noise)
  mean: Float64Array;           // P × 51, final CMA-ES mean of the offset
  std: Float64Array;            // P × 51, final per-coordinate std
  best: Float64Array;           // P × 51, best offset found
  cost: Float64Array;           // P, its cost
  costZero: Float64Array;       // P, the cost of offset 0 (PD targets = reference) from the same start
  evaluations: Float64Array;    // P, rollouts CMA-ES took
  frame: Float64Array;          // P, t
}

export const LAYOUT: Record<string, string> = {
  state: 'P x 114: noisy start state at frame t (root translation 3, root axis-angle 3, 17 joints axis-angle 51, root linear velocity 3 world, root angular velocity 3 body, 17 joint angular velocities 51), joints in joint_names order',
  reference: 'P x 114: reference (data) state at frame t + 1, the CMA-ES target, same layout',
  reference_prev: 'P x 114: reference state at frame t (state without noise)',
  mean: 'P x 51: final CMA-ES mean of the target-pose offset (axis-angle per joint, PD target = slerped reference o exp(offset))',
  std: 'P x 51: final CMA-ES per-coordinate standard deviation (sigma * sqrt(diag C)); 0 on the axes Table 3 fixes (not searched)',
  best: 'P x 51: best offset found (inside Table 3)',
  cost: 'P: tracking cost of best',
  cost_zero: 'P: tracking cost of offset 0 from the same start state',
  evaluations: 'P: rollouts CMA-ES took',
  frame: 'P: t, 30 Hz frame index of the pair (t, t + 1)',
  mirror: 'P: 1 if the pair is from the left-right mirror of the clip',
  clip: 'P: path of the clip, relative to its manifest root',
};

export function encodeUnit(u: Unit, a: UnitArrays, meta: UnitMeta): Uint8Array {
  const P = u.count;
  const npy = (name: string, shape: number[], data: ArrayLike<number> | string[]): [string, Uint8Array] => [`${name}.npy`, writeNpy(shape, data)];
  return zipSync(Object.fromEntries([
    npy('state', [P, STATE_DIM], a.state),
    npy('reference', [P, STATE_DIM], a.reference),
    npy('reference_prev', [P, STATE_DIM], a.referencePrev),
    npy('mean', [P, TARGET_DOF], a.mean),
    npy('std', [P, TARGET_DOF], a.std),
    npy('best', [P, TARGET_DOF], a.best),
    npy('cost', [P], a.cost),
    npy('cost_zero', [P], a.costZero),
    npy('evaluations', [P], a.evaluations),
    npy('frame', [P], a.frame),
    npy('mirror', [P], new Float64Array(P).fill(u.mirror ? 1 : 0)),
    npy('clip', [P], new Array<string>(P).fill(u.clip.rel)),
    npy('joint_names', [meta.jointNames.length], meta.jointNames),
    npy('meta', [], [JSON.stringify(meta)]),
  ]), { level: 6 });
}

/** The `meta` of an existing unit file, or null if it is not a readable pseudo-gt file. */
export function readUnitMeta(bytes: Uint8Array): UnitMeta | null {
  try {
    const entries = unzipSync(bytes, { filter: (f) => f.name === 'meta.npy' });
    const m = entries['meta.npy'];
    if (!m) return null;
    const a = readNpy(m, 'meta', 'meta');
    if (!Array.isArray(a.data) || a.data.length !== 1) return null;
    const meta = JSON.parse(a.data[0]) as UnitMeta;
    return meta && typeof meta === 'object' && meta.key?.format === PSEUDO_GT_FORMAT ? meta : null;
  } catch {
    return null;
  }
}

/** Whether `path` holds this unit already ('done') or not ('missing'); another run's file there is an error. */
export function unitStatus(path: string, key: UnitKey): 'done' | 'missing' {
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    if ((e as NodeJS.ErrnoException).code === 'ENOENT') return 'missing';
    throw e;
  }
  const meta = readUnitMeta(bytes);
  if (!meta) return 'missing'; // unreadable (not ours, or damaged outside our atomic writes): redo it
  const differs = keyDifferences(meta.key, key);
  if (differs.length > 0) throw new Error(`${path}: was made by another run (${differText(differs)}); use a new --out directory or remove the file`);
  return 'done';
}

/** Bounds the pairs in flight so the queue stays short and units finish in order. */
class Limiter {
  private active = 0;
  private waiting: (() => void)[] = [];
  constructor(private readonly max: number) {}
  async acquire(): Promise<void> {
    if (this.active < this.max) {
      this.active++;
      return;
    }
    await new Promise<void>((res) => this.waiting.push(res));
  }
  release(): void {
    const next = this.waiting.shift();
    if (next) next();
    else this.active--;
  }
}

export interface PseudoGtProgress {
  done: number;
  total: number;
  seconds: number;
  pairsPerSecond: number;
  unitsWritten: number;
}

export interface PseudoGtSummary {
  units: number;
  unitsWritten: number;
  unitsSkipped: number;
  files: string[];
  pairs: number;
  seconds: number;
  pairsPerSecond: number;
  workers: number;
  evaluations: number;
  meanCost: number;
  meanCostZero: number;
  /** fraction of pairs whose CMA-ES cost is at most the zero-offset cost */
  improved: number;
}

export interface PseudoGtRun {
  out: string;
  settings: PseudoGtSettings;
  shard: Shard;
  character: Character;
  pool: SamplerPool;
  weights: CostWeights;
  engine: EngineKey;
  onProgress?: (p: PseudoGtProgress) => void;
  signal?: AbortSignal;
}

/** Runs the units (of this shard) that are not done yet; each finished unit is written at once. */
export async function runUnits(units: readonly Unit[], run: PseudoGtRun): Promise<PseudoGtSummary> {
  const { settings: s, pool, character } = run;
  const desc = character.description;
  const t0 = performance.now();
  const todo: { unit: Unit; key: UnitKey }[] = [];
  let skipped = 0;
  for (const unit of units) {
    const key = unitKey(unit, s, run.weights, run.engine);
    if (unitStatus(join(run.out, unit.file), key) === 'done') skipped++;
    else todo.push({ unit, key });
  }
  const total = todo.reduce((n, t) => n + t.unit.count, 0);
  const limiter = new Limiter(4 * pool.size);
  const files: string[] = [];
  let done = 0, evaluations = 0, sumCost = 0, sumZero = 0, improved = 0;
  const zeros = new Float64Array(TARGET_DOF);
  let cached: { clip: Clip; mirror: boolean; ref: TrackingReference } | null = null;
  const referenceOf = (u: Unit): TrackingReference => {
    if (cached && cached.clip === u.clip && cached.mirror === u.mirror) return cached.ref;
    const { bytes, motion } = readClipMotion(u.clip);
    if (sha256Hex(bytes) !== u.clip.sha256) throw new Error(`${u.clip.abs}: changed while pseudo-gt was running (sha256 differs); rerun`);
    const sim = character.simulate();
    try {
      const ref = makeReference(u.mirror ? mirrorMotion(motion) : motion, character, sim);
      cached = { clip: u.clip, mirror: u.mirror, ref };
      return ref;
    } finally {
      sim.free();
    }
  };

  const unitJobs: Promise<void>[] = [];
  let failure: unknown = null;
  for (const { unit, key } of todo) {
    if (failure || run.signal?.aborted) break;
    const ref = referenceOf(unit);
    const P = unit.count;
    const a: UnitArrays = {
      state: new Float64Array(P * STATE_DIM), reference: new Float64Array(P * STATE_DIM), referencePrev: new Float64Array(P * STATE_DIM),
      mean: new Float64Array(P * TARGET_DOF), std: new Float64Array(P * TARGET_DOF), best: new Float64Array(P * TARGET_DOF),
      cost: new Float64Array(P), costZero: new Float64Array(P), evaluations: new Float64Array(P), frame: new Float64Array(P),
    };
    const clipWord = Number.parseInt(sha256Hex(unit.clip.rel).slice(0, 8), 16);
    const tUnit = performance.now();
    const pairJobs: Promise<void>[] = [];
    for (let p = 0; p < P; p++) {
      await limiter.acquire();
      if (failure || run.signal?.aborted) {
        limiter.release();
        break;
      }
      const t = unit.first + p;
      const pairKey = [s.seed, clipWord, unit.mirror ? 1 : 0, t];
      const state = noisyStartState(ref, t, pool.stateSize, [...pairKey, 0x6e6f6973], s.noise);
      const seed = hashWords([...pairKey, 0x636d61]) | 0;
      const base = {
        seed, frame: t + 1,
        qposPrev: ref.qpos.slice(t * ref.nq, (t + 1) * ref.nq),
        qpos: ref.qpos.slice((t + 1) * ref.nq, (t + 2) * ref.nq),
        qvel: ref.qvel.slice((t + 1) * ref.nv, (t + 2) * ref.nv),
        stepQuats: controlStepTargets(ref, t),
        // CMA-ES's pseudo ground truth is scored by the default weights, which have no stance term
        planted: [0, 0] as const,
      };
      stateVector(desc, state, 1, state, 1 + ref.nq, a.state, p * STATE_DIM);
      stateVector(desc, ref.qpos, (t + 1) * ref.nq, ref.qvel, (t + 1) * ref.nv, a.reference, p * STATE_DIM);
      stateVector(desc, ref.qpos, t * ref.nq, ref.qvel, t * ref.nv, a.referencePrev, p * STATE_DIM);
      a.frame[p] = t;
      pairJobs.push((async () => {
        try {
          const [opt, zero] = await Promise.all([
            pool.optimize({ ...base, state, generations: s.generations, population: s.population, sigma0: s.sigma0 }),
            pool.run({ ...base, starts: 1, states: state, mean: zeros, std: zeros, first: 0, count: 1, keep: 1 }),
          ]);
          a.mean.set(opt.mean, p * TARGET_DOF);
          a.std.set(opt.std, p * TARGET_DOF);
          a.best.set(opt.record.subarray(RECORD.offset, RECORD.offset + TARGET_DOF), p * TARGET_DOF);
          a.cost[p] = opt.record[RECORD.cost];
          a.costZero[p] = zero.costs[0];
          a.evaluations[p] = opt.evaluations;
          done++;
          run.onProgress?.({ done, total, seconds: (performance.now() - t0) / 1000, pairsPerSecond: done / ((performance.now() - t0) / 1000), unitsWritten: files.length });
        } catch (e) {
          failure ??= e;
        } finally {
          limiter.release();
        }
      })());
    }
    unitJobs.push(Promise.all(pairJobs).then(() => {
      if (failure || pairJobs.length < P) return;
      evaluations += a.evaluations.reduce((x, y) => x + y, 0);
      for (let p = 0; p < P; p++) {
        sumCost += a.cost[p];
        sumZero += a.costZero[p];
        if (a.cost[p] <= a.costZero[p]) improved++;
      }
      const meta: UnitMeta = {
        key, layout: LAYOUT, jointNames: desc.joints.map((j) => j.name), seconds: (performance.now() - tUnit) / 1000,
        evaluations: a.evaluations.reduce((x, y) => x + y, 0), shard: `${run.shard.index}/${run.shard.count}`,
      };
      writeFileAtomic(join(run.out, unit.file), encodeUnit(unit, a, meta));
      files.push(unit.file);
    }));
  }
  await Promise.all(unitJobs);
  if (failure) throw failure;
  const seconds = (performance.now() - t0) / 1000;
  const pairs = files.reduce((n, f) => n + todo.find((t) => t.unit.file === f)!.unit.count, 0);
  return {
    units: units.length, unitsWritten: files.length, unitsSkipped: skipped, files, pairs, seconds,
    pairsPerSecond: seconds > 0 ? pairs / seconds : 0, workers: pool.size, evaluations,
    meanCost: pairs ? sumCost / pairs : NaN, meanCostZero: pairs ? sumZero / pairs : NaN, improved: pairs ? improved / pairs : NaN,
  };
}
