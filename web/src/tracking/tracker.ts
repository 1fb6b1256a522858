// The tracker: sampling-based motion control over a whole clip (Neural MoCon,
// Huang et al., CVPR 2022, supplementary Sec. 1.4 and Sec. 2; SAMCON-style). Per 30 Hz frame: N samples split over the K
// saved start states, evaluated by the sampler workers, the K best end states
// kept; a failed frame rolls back a few frames and retries with more samples,
// a bounded number of times. Host-neutral: the caller brings the core (for
// the reference) and a worker pool.
import type { CostWeights } from '../engine/core';
import { RECORD, TARGET_DOF } from '../engine/core';
import type { SamplerPool } from './pool';
import type { RunMessage } from './protocol';
import { controlStepTargets, initialState, type TrackingReference } from './reference';

/** Default sampling spread per joint (radians, std of the axis-angle offset, axes x y z); see docs/tracking.md. */
export const DEFAULT_STD: Record<string, [number, number, number]> = {
  left_hip: [0.3, 0.08, 0.2], right_hip: [0.3, 0.08, 0.2],
  left_knee: [0.1, 0.02, 0], right_knee: [0.1, 0.02, 0],
  left_ankle: [0.2, 0.15, 0.08], right_ankle: [0.2, 0.15, 0.08],
  spine1: [0.05, 0.05, 0.05], spine2: [0.05, 0.05, 0.05], spine3: [0.05, 0.05, 0.05],
  neck: [0.03, 0, 0], head: [0.03, 0.03, 0],
  left_collar: [0.03, 0.03, 0.03], right_collar: [0.03, 0.03, 0.03],
  left_shoulder: [0.1, 0.1, 0.1], right_shoulder: [0.1, 0.1, 0.1],
  left_elbow: [0.1, 0.1, 0.1], right_elbow: [0.1, 0.1, 0.1],
};

export const DEFAULT_WEIGHTS: CostWeights = { pose: 2, root: 30, effector: 20, balance: 50, com: 20 };

export interface TrackSettings {
  /** samples per frame, N (default 1000) */
  samples: number;
  /** saved start states, K (default 20) */
  saved: number;
  seed: number;
  /** reference frames [first, last] tracked, inclusive */
  first: number;
  last: number;
  /** a frame fails if the best cost is above this */
  costBound: number;
  /** a frame fails if the pelvis is this far (m) below the reference pelvis */
  fallDrop: number;
  /** frames to go back on a failure, and retries (each doubling the samples) */
  rollback: number;
  retries: number;
  /**
   * end the run at the first frame given up with the pelvis down (a fall):
   * its success is decided there (the evaluation's protocol); otherwise
   * tracking goes on so the output covers the whole range (the CLI, the app)
   */
  stopAtFall: boolean;
  /**
   * ρ in [0, MAX_LINEAGE] (0.99): how much of the offset that made each
   * start state its next samples keep (Gaussian sampling only). 0 draws
   * every frame afresh (the paper's SAMCON); 0.9 makes the output smoother
   * at the price of a few mm MPJPE (docs/tracking.md, "Offsets that
   * follow their lineage").
   */
  lineage: number;
}

export const DEFAULT_SETTINGS: TrackSettings = {
  samples: 1000, saved: 20, seed: 1, first: 0, last: Infinity,
  costBound: 25, fallDrop: 0.35, rollback: 5, retries: 2, stopAtFall: false, lineage: 0,
};

/**
 * Sampling distribution per start state: mean and std of the 51-D offset
 * (K × 51 each). `lineage` holds the offset that made each start state
 * (K × 51; zeros for the state taken from the reference).
 */
export type Distribution = (ref: TrackingReference, frame: number, states: Float64Array, k: number, lineage: Float64Array) => Promise<{ mean: Float64Array; std: Float64Array }> | { mean: Float64Array; std: Float64Array };

/** The largest lineage ρ the tracker takes: at 1 the offsets would never change. */
export const MAX_LINEAGE = 0.99;

/**
 * A Gaussian around the reference, `std` per joint. With ρ > 0 its mean is ρ
 * × the offset that made the start state and its spread std × √(1 − ρ²): the
 * same spread over a run, but consecutive PD targets along a lineage move by
 * about √(2 − 2ρ) std instead of √2 std (an AR(1) process per lineage).
 */
export function gaussianAroundReference(std: Record<string, [number, number, number]> = DEFAULT_STD, rho = 0): Distribution {
  if (!(rho >= 0 && rho <= MAX_LINEAGE)) throw new Error(`lineage: a number in [0, ${MAX_LINEAGE}] expected, got ${rho}`);
  const shrink = Math.sqrt(1 - rho * rho);
  return (ref, _frame, _states, k, lineage) => {
    const one = new Float64Array(TARGET_DOF);
    ref.description.joints.forEach((j, i) => one.set(std[j.name] ?? [0, 0, 0], 3 * i));
    const s = new Float64Array(k * TARGET_DOF);
    for (let i = 0; i < k; i++) s.set(one, i * TARGET_DOF);
    const mean = new Float64Array(k * TARGET_DOF);
    // ρ = 0 leaves mean and std untouched: the same bits as before lineages existed
    if (rho > 0) {
      for (let i = 0; i < mean.length; i++) mean[i] = rho * lineage[i];
      for (let i = 0; i < s.length; i++) s[i] *= shrink;
    }
    return { mean, std: s };
  };
}

export interface TrackProgress {
  frame: number;
  done: number;
  total: number;
  seconds: number;
  framesPerSecond: number;
  etaSeconds: number;
  bestCost: number;
  retries: number;
  samplesPerSecond: number;
  /** costs of every sample of the frame just done (sample order) */
  costs: Float64Array;
  /** end states of the kept samples, best first (K × state) */
  elites: Float64Array;
}

/** The simulated motion; frame i corresponds to reference frame `first + i`. */
export interface PhysicalMotion {
  fps: number;
  first: number;
  frames: number;
  nq: number;
  qpos: Float64Array;
  /** tracking cost of each frame's state (0 for the initial frame) */
  cost: Float64Array;
  /** per frame: contacts of the left foot, right foot, other bodies with the floor */
  contacts: Float64Array;
  /** per frame: PD torques of the last control step (51) */
  torques: Float64Array;
  /** frames (index into this motion) where tracking failed even after retries */
  failedFrames: number[];
  success: boolean;
  cancelled: boolean;
  stats: { seconds: number; samplesEvaluated: number; retries: number; workers: number; workerRestarts: number };
  settings: TrackSettings;
  groundShift: number;
}

// A saved start state. It holds its parent itself, so the output chain needs
// no frame's full list: only the last frames' lists are kept, for rollback,
// and the states no saved state descends from are freed (K in the hundreds
// stays small).
interface Elite {
  state: Float64Array;
  cost: number;
  parent: Elite | null;
  record: Float64Array | null;
}

/** One frame t → t + 1 to sample: what the tracker hands to a FrameSampler. */
export interface FrameJob {
  ref: TrackingReference;
  pool: SamplerPool;
  /** the reference of the frame (seed with the attempt number mixed in, frame t + 1, targets) */
  base: Omit<RunMessage, 'id' | 'type' | 'first' | 'count' | 'mean' | 'std'>;
  /** the sample budget of this attempt (N, doubled on retries) */
  samples: number;
  /** the offset that made each start state (K × 51; zeros for the state taken from the reference) */
  lineage: Float64Array;
}

/** What a frame's sampling gives the selection: end-state records (RECORD layout) and the rollouts it simulated. */
export interface FrameRollouts {
  records: Float64Array[];
  /** costs for the progress report (every rollout's, or what the method has) */
  costs: Float64Array;
  /** rollouts simulated, for samples/s and budget comparisons */
  evaluated: number;
}

/** The sampling of one frame; the default draws N samples from a Distribution (distributionSampler). */
export type FrameSampler = (job: FrameJob) => Promise<FrameRollouts>;

export interface TrackHooks {
  onProgress?: (p: TrackProgress) => void;
  signal?: AbortSignal;
  distribution?: Distribution;
  /** replaces the per-frame sampling (then `distribution` is not used), e.g. CMA-ES per start state (methods.ts) */
  sampler?: FrameSampler;
  weights?: CostWeights;
}

/** N samples split over the K start states, drawn from `distribution`, in batches over the pool. */
export function distributionSampler(distribution: Distribution): FrameSampler {
  return async ({ ref, pool, base, samples, lineage }) => {
    const { mean, std } = await distribution(ref, base.frame - 1, base.states, base.starts, lineage);
    // several batches per worker so uneven rollouts (contacts cost more) even out
    const chunks = Math.min(samples, pool.size * 8);
    const ranges = Array.from({ length: chunks }, (_, c) => {
      const a = Math.floor((c * samples) / chunks);
      return [a, Math.floor(((c + 1) * samples) / chunks) - a] as const;
    });
    const results = await Promise.all(ranges.map(([first, count]) => pool.run({ ...base, mean, std, first, count })));
    const rs = pool.recordSize;
    const costs = new Float64Array(samples);
    const records: Float64Array[] = [];
    results.forEach((r, c) => {
      costs.set(r.costs, ranges[c][0]);
      for (let i = 0; i < r.records.length / rs; i++) records.push(r.records.subarray(i * rs, (i + 1) * rs));
    });
    return { records, costs, evaluated: samples };
  };
}

export async function track(ref: TrackingReference, pool: SamplerPool, settingsIn: Partial<TrackSettings>, hooks: TrackHooks = {}): Promise<PhysicalMotion> {
  const settings: TrackSettings = { ...DEFAULT_SETTINGS, ...settingsIn };
  const first = Math.max(0, Math.floor(settings.first));
  const last = Math.min(ref.frames - 1, settings.last);
  if (!(last > first)) throw new Error(`frames: need at least two frames in [${settings.first}, ${settings.last}] of a ${ref.frames}-frame reference`);
  if (!(settings.samples >= 1 && settings.saved >= 1 && settings.saved <= settings.samples)) {
    throw new Error(`samples (${settings.samples}) and saved states (${settings.saved}) must satisfy 1 <= saved <= samples`);
  }
  if (settings.lineage !== 0 && (hooks.sampler || hooks.distribution)) {
    throw new Error(`lineage ${settings.lineage}: applies to the tracker's own Gaussian sampling, not to a prior or another method (docs/tracking.md)`);
  }
  const frameSampler = hooks.sampler ?? distributionSampler(hooks.distribution ?? gaussianAroundReference(DEFAULT_STD, settings.lineage));
  const S = pool.stateSize;
  const t0 = performance.now();

  const history: Elite[][] = [[{ state: initialState(ref, first, S), cost: 0, parent: null, record: null }]];
  // a rollback goes back at most `rollback` frames from a frame at most that
  // far behind the last rollback's, `retries` times per failure
  const rollbackReach = settings.rollback * (settings.retries + 1) + 1;
  const failed = new Set<number>();
  let evaluated = 0;
  let retries = 0;
  let attempt = 0;
  let failureFrame = -1;  // the frame whose failure is being retried
  let windowRetries = 0;
  let quietUntil = -1;     // after giving up, no more retries until this frame
  let cancelled = false;
  const stepQuats = new Float64Array(8 * 17 * 4);

  for (let t = first; t < last; ) {
    if (hooks.signal?.aborted) {
      cancelled = true;
      break;
    }
    const elites = history[t - first];
    const k = elites.length;
    const samples = settings.samples * 2 ** (failureFrame >= 0 ? windowRetries : 0);
    const states = new Float64Array(k * S);
    elites.forEach((e, i) => states.set(e.state, i * S));
    controlStepTargets(ref, t, stepQuats);
    const base = {
      seed: (settings.seed + attempt * 7919) >>> 0, frame: t + 1,
      qposPrev: ref.qpos.subarray(t * ref.nq, (t + 1) * ref.nq).slice(),
      qpos: ref.qpos.subarray((t + 1) * ref.nq, (t + 2) * ref.nq).slice(),
      qvel: ref.qvel.subarray((t + 1) * ref.nv, (t + 2) * ref.nv).slice(),
      stepQuats, starts: k, states, keep: settings.saved,
    };
    const lineage = new Float64Array(k * TARGET_DOF);
    elites.forEach((e, i) => {
      if (e.record) lineage.set(e.record.subarray(RECORD.offset, RECORD.offset + TARGET_DOF), i * TARGET_DOF);
    });
    const { records: pooled, costs, evaluated: simulated } = await frameSampler({ ref, pool, base, samples, lineage });
    evaluated += simulated;

    // K best over all batches; equal costs ordered by sample id, so the split
    // over workers cannot change the result
    pooled.sort((a, b) => a[RECORD.cost] - b[RECORD.cost] || a[RECORD.sample] - b[RECORD.sample]);
    const next: Elite[] = pooled.slice(0, settings.saved).map((r) => {
      const record = r.slice();
      return { state: record.subarray(RECORD.state, RECORD.state + S), cost: r[RECORD.cost], parent: elites[r[RECORD.start]], record };
    });

    const best = next[0];
    const refPelvisZ = ref.qpos[(t + 1) * ref.nq + 2];
    const fell = !best || best.state[1 + 2] < refPelvisZ - settings.fallDrop;
    const bad = fell || best.cost > settings.costBound;

    if (bad && t + 1 > quietUntil && (failureFrame < 0 || windowRetries < settings.retries)) {
      // SAMCON-style: back up a few frames and try again with more samples
      if (failureFrame < 0) windowRetries = 0;
      failureFrame = Math.max(failureFrame, t + 1);
      windowRetries++;
      retries++;
      attempt++;
      const back = Math.max(first, t + 1 - settings.rollback);
      if (history[back - first].length === 0) throw new Error(`tracker: rollback to frame ${back}, whose saved states were already freed`);
      history.length = back - first + 1;
      t = back;
      continue;
    }
    if (bad) {
      failed.add(t + 1 - first);
      quietUntil = t + 1 + 15;
    }
    if (t + 1 >= failureFrame) {
      // past the frame that failed: the next failure opens a new window
      failureFrame = -1;
      windowRetries = 0;
    }
    const stop = bad && fell && settings.stopAtFall;
    if (next.length === 0) {
      // every sample went unstable: keep the previous states so the run can go on
      history.push(elites.map((e) => ({ ...e, parent: e })));
    } else {
      history.push(next);
    }
    const old = history.length - 1 - rollbackReach;
    if (old > 0) history[old] = [];
    t++;

    const seconds = (performance.now() - t0) / 1000;
    const done = t - first;
    const total = last - first;
    hooks.onProgress?.({
      frame: t, done, total, seconds,
      framesPerSecond: done / seconds, etaSeconds: ((total - done) * seconds) / done,
      bestCost: best?.cost ?? Infinity, retries,
      samplesPerSecond: evaluated / seconds, costs,
      elites: (() => {
        const out = new Float64Array(next.length * S);
        next.forEach((e, i) => out.set(e.state, i * S));
        return out;
      })(),
    });
    if (stop) break;
  }

  // Backtrack from the best final state through the parents.
  const frames = history.length;
  const nq = ref.nq;
  const out: PhysicalMotion = {
    fps: 30, first, frames, nq,
    qpos: new Float64Array(frames * nq), cost: new Float64Array(frames),
    contacts: new Float64Array(frames * 3), torques: new Float64Array(frames * TARGET_DOF),
    failedFrames: [...failed].sort((a, b) => a - b), success: false, cancelled,
    stats: { seconds: (performance.now() - t0) / 1000, samplesEvaluated: evaluated, retries, workers: pool.size, workerRestarts: pool.restarts },
    settings, groundShift: ref.groundShift,
  };
  let e: Elite | null = history[frames - 1][0];
  for (let f = frames - 1; f >= 0 && e; f--, e = e.parent) {
    out.qpos.set(e.state.subarray(1, 1 + nq), f * nq);
    out.cost[f] = e.cost;
    if (e.record) {
      out.contacts.set(e.record.subarray(RECORD.leftFoot, RECORD.leftFoot + 3), f * 3);
      out.torques.set(e.record.subarray(RECORD.torques, RECORD.torques + TARGET_DOF), f * TARGET_DOF);
    }
  }
  out.success = !cancelled && out.failedFrames.length === 0 && frames === last - first + 1;
  return out;
}

/** sha256 of a float array's bits, hex. */
export async function floatsHash(a: Float64Array): Promise<string> {
  const bytes = new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  const digest = await globalThis.crypto.subtle.digest('SHA-256', bytes.slice());
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

/** sha256 of the simulated qpos bits: equal hashes mean bit-identical results. */
export function resultHash(m: PhysicalMotion): Promise<string> {
  return floatsHash(m.qpos);
}
