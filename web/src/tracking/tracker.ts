// The tracker: sampling-based motion control over a whole clip (Neural MoCon,
// Huang et al., CVPR 2022, supplementary Sec. 1.4 and Sec. 2; SAMCON-style). Per 30 Hz frame: N samples split over the K
// saved start states, evaluated by the sampler workers, the K best end states
// kept; a failed frame rolls back a few frames and retries with more samples,
// a bounded number of times. Host-neutral: the caller brings the core (for
// the reference) and a worker pool.
import type { CostWeights } from '../engine/core';
import { RECORD, TARGET_DOF } from '../engine/core';
import { FALL_DROP, OFF_TRACK_JOINTS, OFF_TRACK_MPJPE, OFF_TRACK_WINDOW, rootRelativeDistance, type RunOutcome } from '../metrics/index';
import { fkQpos } from '../motion/fk';
import { SMPL_JOINTS } from '../motion/types';
import { judgeRun } from './evaluate';
import type { SamplerPool } from './pool';
import type { RunMessage } from './protocol';
import { STEP_QUATS, controlStepTargets, DEFAULT_FLOOR, FRAME_RATE, initialState, qposJoints, type FloorRule, type TrackingReference } from './reference';
import { contactLabels, type ContactLabels } from './contacts';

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

export const DEFAULT_WEIGHTS: CostWeights = { pose: 2, root: 30, effector: 20, balance: 50, com: 20, stance: 0 };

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
  /**
   * frames per sampling window (SAMCON's 0.1 s windows are 3 at 30 Hz).
   * Offsets are drawn at a window's first frame and held over it; the K
   * best are chosen only at its end, by the end state's cost, so a
   * take-off or a push-off is judged by where it leads, not by its first
   * 33 ms. Inside a window every sample goes on from its own end state.
   * 1: choose every frame (the paper's rule). Gaussian sampling only.
   */
  window: number;
  /** where the reference stands (reference.ts, FloorRule): where its feet rest, or its lowest point */
  floor: FloorRule;
}

export const DEFAULT_SETTINGS: TrackSettings = {
  samples: 1000, saved: 20, seed: 1, first: 0, last: Infinity,
  costBound: 25, fallDrop: FALL_DROP, rollback: 5, retries: 2, stopAtFall: false, lineage: 0, window: 1, floor: DEFAULT_FLOOR,
};

/**
 * ρ where a run with Gaussian sampling starts (the CLI, batch, the app):
 * smoother output and fewer small steps than offsets drawn afresh
 * (docs/tracking.md). The engine's own default stays 0, the paper's SAMCON,
 * which the evaluation's baseline names.
 */
export const DEFAULT_LINEAGE = 0.9;

/**
 * Sampling distribution per start state: mean and std of the 51-D offset
 * (K × 51 each). `lineage` holds the offset that made each start state
 * (K × 51; zeros for the state taken from the reference).
 */
export type Distribution = (ref: TrackingReference, frame: number, states: Float64Array, k: number, lineage: Float64Array) => Promise<{ mean: Float64Array; std: Float64Array }> | { mean: Float64Array; std: Float64Array };

/** The longest sampling window the tracker takes, frames (0.33 s at 30 Hz). */
export const MAX_WINDOW = 10;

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
  /** the one success rule (web/src/metrics/success.ts) applied to the output against its reference; null only while it is being made */
  outcome: RunOutcome | null;
  /** outcome.success, and not cancelled */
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
  /** reference frame of the state */
  frame: number;
  /** root-relative distance (m) of its body joints from the reference's, computed when first asked (offTrack) */
  distance?: number;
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

/** One part of a frame's samples: `share` of the N drawn from `distribution`. */
export interface SamplingPart {
  distribution: Distribution;
  share: number;
}

/**
 * Where each part's sample ids start, and N at the end: part p draws samples
 * [cuts[p], cuts[p + 1]), its share of N rounded down, the last part the
 * rest. Every sample id is drawn by exactly one part, so a mixture is as
 * deterministic by seed as one distribution.
 */
export function partCuts(shares: readonly number[], samples: number): number[] {
  const total = shares.reduce((a, b) => a + b, 0);
  if (!(shares.length > 0 && shares.every((x) => x >= 0 && Number.isFinite(x)) && Math.abs(total - 1) < 1e-9)) {
    throw new Error(`sampling parts: shares >= 0 that sum to 1 expected, got ${shares.join(', ')}`);
  }
  const cuts = [0];
  let acc = 0;
  for (let p = 0; p < shares.length - 1; p++) {
    acc += shares[p];
    cuts.push(Math.min(samples, Math.floor(acc * samples + 1e-9)));
  }
  cuts.push(samples);
  return cuts;
}

/**
 * N samples split over the K start states, each part's share drawn from its
 * distribution (partCuts), in batches over the pool. One part of share 1 is
 * distributionSampler.
 */
export function mixtureSampler(parts: readonly SamplingPart[]): FrameSampler {
  return async ({ ref, pool, base, samples, lineage }) => {
    const cuts = partCuts(parts.map((p) => p.share), samples);
    // several batches per worker so uneven rollouts (contacts cost more) even
    // out; the start states go to each worker once per part (runFrame)
    const chunks = Math.min(samples, pool.size * 8);
    const jobs = parts.map(async (part, p) => {
      const [from, to] = [cuts[p], cuts[p + 1]];
      if (to <= from) return [];
      const { mean, std } = await part.distribution(ref, base.frame - 1, base.states, base.starts, lineage);
      const n = to - from;
      const mine = Math.max(1, Math.round((chunks * n) / samples));
      const ranges = Array.from({ length: mine }, (_, c) => {
        const a = from + Math.floor((c * n) / mine);
        return [a, from + Math.floor(((c + 1) * n) / mine) - a] as const;
      });
      const results = await pool.runFrame({ ...base, mean, std }, ranges);
      return results.map((r, c) => ({ first: ranges[c][0], r }));
    });
    const rs = pool.recordSize;
    const costs = new Float64Array(samples);
    const records: Float64Array[] = [];
    for (const batches of await Promise.all(jobs)) {
      for (const { first, r } of batches) {
        costs.set(r.costs, first);
        for (let i = 0; i < r.records.length / rs; i++) records.push(r.records.subarray(i * rs, (i + 1) * rs));
      }
    }
    return { records, costs, evaluated: samples };
  };
}

/** N samples split over the K start states, drawn from `distribution`, in batches over the pool. */
export const distributionSampler = (distribution: Distribution): FrameSampler => mixtureSampler([{ distribution, share: 1 }]);

/**
 * How a failed frame is retried: `rollback` frames back with twice the
 * samples, `retries` times per failing stretch; after giving up, no retries
 * for QUIET_FRAMES frames. Each attempt draws fresh numbers: its seed is the
 * run's plus attempt × ATTEMPT_SEED_STRIDE (a prime, so attempts of one run
 * do not land on the seeds of neighbouring runs' first attempts).
 */
export const QUIET_FRAMES = 15;
export const ATTEMPT_SEED_STRIDE = 7919;

/** state[0] is the time, then qpos: its third value is the root's (pelvis') height */
const PELVIS_Z = 1 + 2;

type Verdict = 'ok' | 'fall' | 'cost' | 'off-track';

/** What the retry policy remembers between frames. */
interface RetryState {
  /** retries made in the whole run */
  total: number;
  /** attempts made (every retry is one), mixed into the seed */
  attempt: number;
  /** the frame whose failure is being retried, -1 when none */
  failureFrame: number;
  /** retries spent on that failure */
  windowRetries: number;
  /** after giving up, no more retries until this frame */
  quietUntil: number;
}

/** One tracking run in progress: the reference, the saved states per frame, the retry state. */
interface Run {
  ref: TrackingReference;
  pool: SamplerPool;
  settings: TrackSettings;
  first: number;
  last: number;
  /** history[f - first]: the saved states at frame f (emptied once out of rollback reach) */
  history: Elite[][];
  /** frames (from first) given up */
  failed: Set<number>;
  retry: RetryState;
  evaluated: number;
  /** reference body joints per frame, for the off-track test (frames × 24 × 3) */
  refJoints: Float64Array;
  /** SMPL joint → qpos address of its quaternion (-1: not moved) */
  qposadr: number[];
  stepQuats: Float64Array<ArrayBuffer>;
  /** the reference's contact labels (contacts.ts): the feet the stance term holds still */
  contacts: ContactLabels;
  /** first frame of the sampling windows (settings.window): the run's first, or where the last rollback went */
  windowStart: number;
}

function checkedSettings(ref: TrackingReference, settingsIn: Partial<TrackSettings>, hooks: TrackHooks): TrackSettings {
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
  if (!(Number.isInteger(settings.window) && settings.window >= 1 && settings.window <= MAX_WINDOW)) {
    throw new Error(`window: a whole number of frames from 1 to ${MAX_WINDOW} expected, got ${settings.window}`);
  }
  if (settings.window > 1 && (hooks.sampler || hooks.distribution)) {
    throw new Error(`window ${settings.window}: applies to the tracker's own Gaussian sampling, not to a prior or another method (docs/tracking.md)`);
  }
  return settings;
}

function startRun(ref: TrackingReference, pool: SamplerPool, settings: TrackSettings): Run {
  const first = Math.max(0, Math.floor(settings.first));
  const last = Math.min(ref.frames - 1, settings.last);
  const qposadr = new Array<number>(SMPL_JOINTS).fill(-1);
  for (const j of ref.description.joints) qposadr[j.smpl] = j.qposadr;
  const refJoints = qposJoints(ref.qpos, ref.description);
  return {
    ref, pool, settings, first, last, qposadr, refJoints,
    windowStart: first,
    history: [[{ state: initialState(ref, first, pool.stateSize), cost: 0, parent: null, record: null, frame: first }]],
    failed: new Set(),
    retry: { total: 0, attempt: 0, failureFrame: -1, windowRetries: 0, quietUntil: -1 },
    evaluated: 0,
    stepQuats: new Float64Array(STEP_QUATS),
    // the reference's joints serve both the off-track test and the contact labels (referenceContacts' rule)
    contacts: contactLabels({ fps: FRAME_RATE, frames: ref.frames, joints: refJoints }),
  };
}

/**
 * Inside a sampling window (not its first frame) every start state goes on
 * once with the offset that made it: the offsets are held over the window.
 */
const heldSampler = distributionSampler((_ref, _frame, _states, k, lineage) => ({ mean: lineage.slice(0, k * TARGET_DOF), std: new Float64Array(k * TARGET_DOF) }));

/** Is frame t inside a sampling window, past its first frame? A rollback starts a new window where it lands. */
const insideWindow = (run: Run, t: number): boolean => (t - run.windowStart) % run.settings.window !== 0;

/** Phase 1, sample: N rollouts from the saved states of frame t towards t + 1 (inside a window: one per start state). */
async function sampleFrame(run: Run, t: number, frameSampler: FrameSampler): Promise<{ elites: Elite[]; rollouts: FrameRollouts }> {
  const { ref, settings, retry } = run;
  const elites = run.history[t - run.first];
  const k = elites.length;
  const S = run.pool.stateSize;
  const inside = insideWindow(run, t);
  const samples = inside ? k : settings.samples * 2 ** (retry.failureFrame >= 0 ? retry.windowRetries : 0);
  const states = new Float64Array(k * S);
  elites.forEach((e, i) => states.set(e.state, i * S));
  controlStepTargets(ref, t, run.stepQuats);
  const base = {
    seed: (settings.seed + retry.attempt * ATTEMPT_SEED_STRIDE) >>> 0, frame: t + 1,
    qposPrev: ref.qpos.subarray(t * ref.nq, (t + 1) * ref.nq).slice(),
    qpos: ref.qpos.subarray((t + 1) * ref.nq, (t + 2) * ref.nq).slice(),
    qvel: ref.qvel.subarray((t + 1) * ref.nv, (t + 2) * ref.nv).slice(),
    stepQuats: run.stepQuats, planted: [run.contacts.left[t + 1], run.contacts.right[t + 1]] as const, starts: k, states, keep: inside ? k : settings.saved,
  };
  const lineage = new Float64Array(k * TARGET_DOF);
  elites.forEach((e, i) => {
    if (e.record) lineage.set(e.record.subarray(RECORD.offset, RECORD.offset + TARGET_DOF), i * TARGET_DOF);
  });
  const rollouts = await (inside ? heldSampler : frameSampler)({ ref, pool: run.pool, base, samples, lineage });
  run.evaluated += rollouts.evaluated;
  return { elites, rollouts };
}

/**
 * Phase 2, select: the K best end states over all batches; equal costs
 * ordered by sample id, so the split over workers cannot change the result.
 */
function selectElites(run: Run, t: number, elites: Elite[], pooled: Float64Array[]): Elite[] {
  const S = run.pool.stateSize;
  pooled.sort((a, b) => a[RECORD.cost] - b[RECORD.cost] || a[RECORD.sample] - b[RECORD.sample]);
  // inside a window all go on; the K best are chosen at its end
  const keep = insideWindow(run, t + 1) ? pooled.length : run.settings.saved;
  return pooled.slice(0, keep).map((r) => {
    const record = r.slice();
    return { state: record.subarray(RECORD.state, RECORD.state + S), cost: r[RECORD.cost], parent: elites[r[RECORD.start]], record, frame: t + 1 };
  });
}

/** Root-relative distance (m) of an elite's body joints from its reference frame's, cached on it. */
function eliteDistance(run: Run, e: Elite, scratch: Float64Array): number {
  if (e.distance === undefined) {
    const J = SMPL_JOINTS;
    fkQpos(e.state, 1, run.qposadr, scratch.subarray(0, 3 * J));
    scratch.set(run.refJoints.subarray(e.frame * 3 * J, (e.frame + 1) * 3 * J), 3 * J);
    e.distance = rootRelativeDistance(scratch.subarray(0, 3 * J), scratch.subarray(3 * J), J, 0, 0, OFF_TRACK_JOINTS);
  }
  return e.distance;
}

/**
 * The success rule's off-track window applied to the chain that ends in
 * `best`: its last OFF_TRACK_WINDOW frames average over OFF_TRACK_MPJPE.
 * Shorter chains wait (the run's own judgement covers short clips).
 */
function offTrack(run: Run, best: Elite): boolean {
  const scratch = new Float64Array(6 * SMPL_JOINTS);
  let sum = 0;
  let n = 0;
  for (let e: Elite | null = best; e && n < OFF_TRACK_WINDOW; e = e.parent, n++) sum += eliteDistance(run, e, scratch);
  return n === OFF_TRACK_WINDOW && sum / n > OFF_TRACK_MPJPE;
}

/** Phase 3, judge: does frame t + 1 hold (no fall, cost within the bound, on track)? */
function judgeFrame(run: Run, t: number, best: Elite | undefined): Verdict {
  const refPelvisZ = run.ref.qpos[(t + 1) * run.ref.nq + 2];
  if (!best || best.state[PELVIS_Z] < refPelvisZ - run.settings.fallDrop) return 'fall';
  if (best.cost > run.settings.costBound) return 'cost';
  return offTrack(run, best) ? 'off-track' : 'ok';
}

/**
 * Phase 4a, roll back: SAMCON-style, back `rollback` frames to retry with
 * more samples, while this failure has retries left and the run is not in
 * its quiet stretch after giving up. Returns the frame to go on from, or
 * null when the failure is to be accepted.
 */
function rollBack(run: Run, t: number): number | null {
  const { retry, settings } = run;
  if (t + 1 <= retry.quietUntil || (retry.failureFrame >= 0 && retry.windowRetries >= settings.retries)) return null;
  if (retry.failureFrame < 0) retry.windowRetries = 0;
  retry.failureFrame = Math.max(retry.failureFrame, t + 1);
  retry.windowRetries++;
  retry.total++;
  retry.attempt++;
  const back = Math.max(run.first, t + 1 - settings.rollback);
  if (run.history[back - run.first].length === 0) throw new Error(`tracker: rollback to frame ${back}, whose saved states were already freed`);
  run.history.length = back - run.first + 1;
  // fresh offsets from there: a window held from before would replay the failure
  run.windowStart = back;
  return back;
}

/** Phase 4b, advance: frame t + 1's saved states join the history (a failure is recorded). */
function advance(run: Run, t: number, elites: Elite[], next: Elite[], verdict: Verdict): void {
  const { retry, settings } = run;
  if (verdict !== 'ok') {
    run.failed.add(t + 1 - run.first);
    retry.quietUntil = t + 1 + QUIET_FRAMES;
  }
  if (t + 1 >= retry.failureFrame) {
    // past the frame that failed: the next failure opens a new window
    retry.failureFrame = -1;
    retry.windowRetries = 0;
  }
  // every sample went unstable: keep the previous states so the run can go on
  run.history.push(next.length === 0 ? elites.map((e) => ({ ...e, parent: e, frame: t + 1, distance: undefined })) : next);
  // a rollback goes back at most `rollback` frames from a frame at most that
  // far behind the last rollback's, `retries` times per failure
  const old = run.history.length - 1 - (settings.rollback * (settings.retries + 1) + 1);
  if (old > 0) run.history[old] = [];
}

/** Phase 5, emit: progress of the frame just done. */
function emitProgress(run: Run, t: number, t0: number, next: Elite[], costs: Float64Array, onProgress: TrackHooks['onProgress']): void {
  if (!onProgress) return;
  const S = run.pool.stateSize;
  const seconds = (performance.now() - t0) / 1000;
  const done = t - run.first;
  const total = run.last - run.first;
  const elites = new Float64Array(next.length * S);
  next.forEach((e, i) => elites.set(e.state, i * S));
  onProgress({
    frame: t, done, total, seconds,
    framesPerSecond: done / seconds, etaSeconds: ((total - done) * seconds) / done,
    bestCost: next[0]?.cost ?? Infinity, retries: run.retry.total,
    samplesPerSecond: run.evaluated / seconds, costs, elites,
  });
}

/** The output: backtracked from the best final state through the parents, judged by the one success rule. */
function finish(run: Run, t0: number, cancelled: boolean): PhysicalMotion {
  const { ref, history } = run;
  const frames = history.length;
  const nq = ref.nq;
  const out: PhysicalMotion = {
    fps: 30, first: run.first, frames, nq,
    qpos: new Float64Array(frames * nq), cost: new Float64Array(frames),
    contacts: new Float64Array(frames * 3), torques: new Float64Array(frames * TARGET_DOF),
    failedFrames: [...run.failed].sort((a, b) => a - b), success: false, outcome: null, cancelled,
    stats: { seconds: (performance.now() - t0) / 1000, samplesEvaluated: run.evaluated, retries: run.retry.total, workers: run.pool.size, workerRestarts: run.pool.restarts },
    settings: run.settings, groundShift: ref.groundShift,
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
  out.outcome = judgeRun(out, ref);
  out.success = !cancelled && out.outcome.success;
  return out;
}

/**
 * Tracks frames [first, last] of `ref`: per frame sample → select → judge →
 * roll back or advance → emit, then the chain of the best final state.
 */
export async function track(ref: TrackingReference, pool: SamplerPool, settingsIn: Partial<TrackSettings>, hooks: TrackHooks = {}): Promise<PhysicalMotion> {
  const settings = checkedSettings(ref, settingsIn, hooks);
  const frameSampler = hooks.sampler ?? distributionSampler(hooks.distribution ?? gaussianAroundReference(DEFAULT_STD, settings.lineage));
  const run = startRun(ref, pool, settings);
  const t0 = performance.now();
  let cancelled = false;
  for (let t = run.first; t < run.last; ) {
    if (hooks.signal?.aborted) {
      cancelled = true;
      break;
    }
    const { elites, rollouts } = await sampleFrame(run, t, frameSampler);
    const next = selectElites(run, t, elites, rollouts.records);
    const verdict = judgeFrame(run, t, next[0]);
    if (verdict !== 'ok') {
      const back = rollBack(run, t);
      if (back !== null) {
        t = back;
        continue;
      }
    }
    advance(run, t, elites, next, verdict);
    t++;
    emitProgress(run, t, t0, next, rollouts.costs, hooks.onProgress);
    if (verdict === 'fall' && settings.stopAtFall) break;
  }
  return finish(run, t0, cancelled);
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
