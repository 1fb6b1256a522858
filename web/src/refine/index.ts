// Kinematic refinement of a reference motion before tracking (Neural MoCon,
// Huang et al., CVPR 2022, supplementary Sec. 1.5, Table 4; docs/scenes.md, "Refinement"): the motion is posed on the
// character, refined in the C++ core (mc_refine_*) through four stages that
// differ only in their weights, the interaction term (penetration and
// contact on the scene SDF) in the last one, and turned back into an SMPL
// motion. Joints the character does not move (feet, wrists, hands) keep the
// input's rotations.
import shipped from '../../../models/pose-prior.json';
import { Scene, type Character, type Core, type CoreModule, type SceneSdf, type Sim } from '../engine/core';
import { fkAll } from '../motion/fk';
import { trim } from '../motion/process';
import { axisAngleFromQuat } from '../motion/rotation';
import { POSE_WIDTH, type ReferenceMotion } from '../motion/types';
import { sceneSdf, xyExtent, type SceneInput } from '../scene/index';
import { at30Hz, clearances, FRAME_RATE, liftOntoGround, poseToQpos } from '../tracking/reference';
import { parsePosePrior, PRIOR_DIM, type PosePrior } from './prior';

export { parsePosePrior, PosePriorError, POSE_PRIOR_FORMAT, PRIOR_JOINTS, type PosePrior } from './prior';

/** One stage's loss weights (the paper's Table 4) and its sweep limit. */
export interface RefineStage {
  data: number;
  prior: number;
  shape: number;
  kinetic: number;
  interaction: number;
  /** at most this many Gauss-Seidel sweeps over the frames */
  sweeps: number;
}

/** The paper's Table 4: the loss weights of the four stages; the interaction term only in stage 4. */
export const TABLE4_STAGES: readonly RefineStage[] = [
  { data: 1.0, prior: 4040.0, shape: 100.0, kinetic: 1000.0, interaction: 0.0, sweeps: 10 },
  { data: 1.0, prior: 404.0, shape: 50.0, kinetic: 500.0, interaction: 0.0, sweeps: 10 },
  { data: 1.0, prior: 57.4, shape: 10.0, kinetic: 250.0, interaction: 0.0, sweeps: 10 },
  { data: 1.0, prior: 1.78, shape: 5.0, kinetic: 200.0, interaction: 4500.0, sweeps: 20 },
];

/** The terms after a stage, unweighted (docs/scenes.md gives their units), and the weighted total. */
export interface StageReport {
  data: number;
  prior: number;
  /** ‖β‖² of the shape the character was built from (not a variable here: constant over the stages) */
  shape: number;
  kinetic: number;
  interaction: number;
  total: number;
  sweeps: number;
}

/** Bad input to the refinement: which field, what was expected. */
export class RefineError extends Error {
  constructor(readonly field: string, readonly expected: string) {
    super(`refine: ${field}: expected ${expected}`);
    this.name = 'RefineError';
  }
}

// mc_refine_* (wasm/include/mocon.h); the module exports them beside core.ts's.
interface RefineModule extends CoreModule {
  _mc_refine_create(ch: number): number;
  _mc_refine_free(r: number): void;
  _mc_refine_set_pose_prior(r: number, mean: number, whitening: number): number;
  _mc_refine_run(r: number, qpos: number, frames: number, fps: number, stages: number, nStages: number, sdf: number, out: number, report: number): number;
}
const STAGE_COUNT = 5; // MC_REFINE_STAGE_COUNT
const REPORT_COUNT = 6; // MC_REFINE_REPORT_COUNT

/** The prior shipped in models/pose-prior.json (scripts/fit-pose-prior.ts). */
export function shippedPosePrior(): PosePrior {
  return parsePosePrior(shipped, 'models/pose-prior.json');
}

/** A refiner of one character in the core: qpos in, qpos out. */
export class Refiner {
  private ptr: number;
  private readonly mod: RefineModule;

  constructor(private readonly core: Core, character: Character, prior: PosePrior | null, private readonly nq: number) {
    this.mod = core.mod as RefineModule;
    this.ptr = this.mod._mc_refine_create(character.handle);
    if (this.ptr === 0) throw new RefineError('character', `a live character (${core.lastError()})`);
    if (prior) {
      const mean = this.mod._malloc(8 * PRIOR_DIM);
      const w = this.mod._malloc(8 * PRIOR_DIM * PRIOR_DIM);
      try {
        this.mod.HEAPF64.set(prior.mean, mean >> 3);
        this.mod.HEAPF64.set(prior.whitening, w >> 3);
        if (this.mod._mc_refine_set_pose_prior(this.ptr, mean, w) !== 0) throw new RefineError('pose prior', core.lastError());
      } finally {
        this.mod._free(mean);
        this.mod._free(w);
      }
    }
  }

  /** Refines frames × nq qpos at fps through the stages, in the scene of sdf (none: the flat ground z = 0). */
  run(qpos: Float64Array, fps: number, stages: readonly RefineStage[], sdf?: SceneSdf | null): { qpos: Float64Array; report: Float64Array } {
    if (this.ptr === 0) throw new RefineError('refiner', 'one not yet freed');
    if (qpos.length === 0 || qpos.length % this.nq !== 0) throw new RefineError('qpos', `a whole number of frames of ${this.nq} values, got ${qpos.length}`);
    const m = this.mod;
    const frames = qpos.length / this.nq;
    const q = m._malloc(8 * qpos.length);
    const out = m._malloc(8 * qpos.length);
    const st = m._malloc(8 * STAGE_COUNT * Math.max(1, stages.length));
    const rep = m._malloc(8 * REPORT_COUNT * Math.max(1, stages.length));
    try {
      m.HEAPF64.set(qpos, q >> 3);
      stages.forEach((s, i) => m.HEAPF64.set([s.data, s.prior, s.kinetic, s.interaction, s.sweeps], (st >> 3) + STAGE_COUNT * i));
      if (m._mc_refine_run(this.ptr, q, frames, fps, st, stages.length, sdf ? sdf.handle : 0, out, rep) !== 0) {
        throw new RefineError('run', `valid input (${this.core.lastError()})`);
      }
      return {
        qpos: m.HEAPF64.slice(out >> 3, (out >> 3) + qpos.length),
        report: m.HEAPF64.slice(rep >> 3, (rep >> 3) + REPORT_COUNT * stages.length),
      };
    } finally {
      for (const p of [q, out, st, rep]) m._free(p);
    }
  }

  free(): void {
    if (this.ptr !== 0) this.mod._mc_refine_free(this.ptr);
    this.ptr = 0;
  }
}

export interface RefineOptions {
  /** the scene (docs/scenes.md); default the flat ground z = 0 */
  scene?: SceneInput | null;
  /** 72 SMPL T-pose joints of a shape-specific character; default the neutral one */
  joints?: readonly number[] | null;
  /** default shippedPosePrior() */
  prior?: PosePrior;
  /** default TABLE4_STAGES */
  stages?: readonly RefineStage[];
}

export interface RefineResult {
  /** the refined motion at 30 Hz */
  motion: ReferenceMotion;
  stages: StageReport[];
  /** per frame, metres: how far the body's shapes are above the scene (negative: penetration depth), input and refined */
  clearanceBefore: Float64Array;
  clearanceAfter: Float64Array;
  /** mean over frames and the 24 SMPL joints of how far refinement moved them, metres */
  meanJointShift: number;
  seconds: number;
}

/** Checks a motion's arrays (sizes, finite values), naming the first bad one. */
export function checkMotion(m: ReferenceMotion): void {
  if (!(Number.isInteger(m.frames) && m.frames >= 1)) throw new RefineError('motion.frames', `a positive whole number, got ${m.frames}`);
  if (!(Number.isFinite(m.fps) && m.fps > 0)) throw new RefineError('motion.fps', `a positive number, got ${m.fps}`);
  const arrays: [string, ArrayLike<number>, number][] = [['poses', m.poses, POSE_WIDTH], ['trans', m.trans, 3]];
  for (const [name, a, width] of arrays) {
    if (a.length !== m.frames * width) throw new RefineError(`motion.${name}`, `${m.frames} × ${width} values, got ${a.length}`);
    for (let i = 0; i < a.length; i++) {
      if (!Number.isFinite(a[i])) throw new RefineError(`motion.${name}[${i}]`, `a finite number (frame ${Math.floor(i / width)}), got ${a[i]}`);
    }
  }
}

/** SMPL motion → the character's qpos per frame (no ground shift). */
function motionQpos(m: ReferenceMotion, character: Character, nq: number): Float64Array {
  const q = new Float64Array(m.frames * nq);
  const pelvis = Array.from(character.restJoints.subarray(0, 3));
  for (let f = 0; f < m.frames; f++) poseToQpos(character.description, pelvis, m.poses, 72 * f, m.trans, 3 * f, 0, q, f * nq);
  return q;
}

/** The character's qpos per frame → the SMPL motion, the rotations the character lacks taken from `like`. */
function qposMotion(q: Float64Array, like: ReferenceMotion, character: Character, nq: number): ReferenceMotion {
  const poses = like.poses.slice();
  const trans = new Float64Array(like.frames * 3);
  for (let f = 0; f < like.frames; f++) {
    const o = f * nq;
    for (let a = 0; a < 3; a++) trans[3 * f + a] = q[o + a] - character.restJoints[a];
    const put = (smpl: number, adr: number): void => {
      poses.set(axisAngleFromQuat([q[o + adr], q[o + adr + 1], q[o + adr + 2], q[o + adr + 3]]), 72 * f + 3 * smpl);
    };
    put(0, 3);
    for (const j of character.description.joints) put(j.smpl, j.qposadr);
  }
  return { ...like, trans, poses, meta: { ...like.meta, steps: [...like.meta.steps], warnings: [...(like.meta.warnings ?? [])] } };
}

type Posed = ReturnType<typeof posed>;

/** A character in the scene (or on the flat ground), its simulation and the scene's SDF over the clip; free() releases all. */
function posed(core: Core, motion: ReferenceMotion, opts: Pick<RefineOptions, 'scene' | 'joints'>) {
  const joints = opts.joints ? Array.from(opts.joints) : null;
  if (joints && joints.length !== 72) throw new RefineError('joints', `72 values (24 SMPL joints × xyz), got ${joints.length}`);
  const scene = opts.scene ? Scene.create(core, opts.scene.description) : undefined;
  let character: Character | undefined;
  let sim: Sim | undefined;
  try {
    character = core.buildCharacter(joints ?? undefined, {}, scene);
    sim = character.simulate();
    const nq = character.description.nq;
    const qpos = motionQpos(motion, character, nq);
    const sdf = scene ? sceneSdf(core, scene, xyExtent(qpos, nq)) : null;
    const [ch, s] = [character, sim];
    return {
      character: ch, sim: s, nq, qpos, sdf, joints,
      free(): void {
        sdf?.free();
        s.free();
        ch.free();
        scene?.free();
      },
    };
  } catch (e) {
    sim?.free();
    character?.free();
    scene?.free();
    throw e;
  }
}

/**
 * The motion moved up or down as a whole so that the lowest clearance of the
 * body above the scene over the clip is `clearance` (0: what the tracker's
 * reference does, docs/tracking.md). A few rounds: over uneven ground the
 * shift changes which point is lowest.
 */
export function groundOnScene(core: Core, motion: ReferenceMotion, opts: Pick<RefineOptions, 'scene' | 'joints'> = {}, clearance = 0): ReferenceMotion {
  checkMotion(motion);
  const p = posed(core, motion, opts);
  try {
    return lifted(motion, liftOntoGround(p.sim, p.qpos, p.nq, p.sdf, clearance));
  } finally {
    p.free();
  }
}

/** The motion moved up by `shift` metres, the step recorded. */
function lifted(motion: ReferenceMotion, shift: number): ReferenceMotion {
  const trans = motion.trans.slice();
  for (let f = 0; f < motion.frames; f++) trans[3 * f + 2] += shift;
  return { ...motion, trans, meta: { ...motion.meta, steps: [...motion.meta.steps, { op: 'ground', offset: [0, 0, shift] }] } };
}

/** Refines a motion (resampled to 30 Hz first) in a scene; see RefineResult. */
export function refineMotion(core: Core, motion: ReferenceMotion, opts: RefineOptions = {}): RefineResult {
  checkMotion(motion);
  const stages = opts.stages ?? TABLE4_STAGES;
  if (stages.length < 1) throw new RefineError('stages', 'at least one stage');
  const t0 = performance.now();
  const m30 = at30Hz(motion);
  const p = posed(core, m30, opts);
  try {
    return refinePosed(core, p, m30, p.qpos, stages, opts, t0);
  } finally {
    p.free();
  }
}

/** The refinement of `m30` (30 Hz), posed as `input` on p's character, in p's scene. */
function refinePosed(core: Core, p: Posed, m30: ReferenceMotion, input: Float64Array, stages: readonly RefineStage[], opts: RefineOptions, t0: number): RefineResult {
  const { character, sim, nq, sdf, joints } = p;
  let refiner: Refiner | undefined;
  try {
    refiner = new Refiner(core, character, opts.prior ?? shippedPosePrior(), nq);
    const { qpos, report } = refiner.run(input, FRAME_RATE, stages, sdf);
    const refined = qposMotion(qpos, m30, character, nq);
    const shape = joints && m30.betas ? m30.betas.reduce((s, b) => s + b * b, 0) : 0;
    const reports: StageReport[] = stages.map((s, i) => {
      const r = report.subarray(REPORT_COUNT * i, REPORT_COUNT * (i + 1));
      return { data: r[0], prior: r[1], shape, kinetic: r[2], interaction: r[3], total: r[4] + s.shape * shape, sweeps: r[5] };
    });
    const before = fkAll(m30);
    const after = fkAll(refined);
    let shift = 0;
    for (let i = 0; i < before.length; i += 3) shift += Math.hypot(after[i] - before[i], after[i + 1] - before[i + 1], after[i + 2] - before[i + 2]);
    return {
      motion: refined,
      stages: reports,
      clearanceBefore: clearances(sim, input, nq, sdf),
      clearanceAfter: clearances(sim, qpos, nq, sdf),
      meanJointShift: shift / (before.length / 3),
      seconds: (performance.now() - t0) / 1000,
    };
  } finally {
    refiner?.free();
  }
}

/** A clip whose frames [first, last] (30 Hz) were refined, and that refinement's report. */
export interface RangeRefinement {
  /** the whole clip at 30 Hz, on the scene, with frames first..last replaced by their refinement */
  motion: ReferenceMotion;
  result: RefineResult;
  first: number;
  last: number;
}

/**
 * What tracking with refinement tracks: the clip at 30 Hz set on the scene
 * as the tracker sets it (lowest point over the clip touching it), then the
 * tracked frames refined and put back in place, so frame numbers, the
 * frames outside the range and the ground the tracker finds stay as they
 * were. Refining only the tracked frames keeps a 30-frame run on a long
 * clip to a second or two.
 */
export function refineRange(core: Core, motion: ReferenceMotion, first: number, last: number, opts: RefineOptions = {}): RangeRefinement {
  checkMotion(motion);
  const stages = opts.stages ?? TABLE4_STAGES;
  if (stages.length < 1) throw new RefineError('stages', 'at least one stage');
  const t0 = performance.now();
  const m30 = at30Hz(motion);
  const a = Math.max(0, Math.floor(first));
  const b = Math.min(m30.frames - 1, Number.isFinite(last) ? Math.floor(last) : m30.frames - 1);
  if (!(b > a)) throw new RefineError('frames', `at least two frames in [${first}, ${last}] of a ${m30.frames}-frame clip at 30 Hz`);
  // one character, simulation and scene SDF for both the ground and the refinement
  const p = posed(core, m30, opts);
  try {
    const grounded = lifted(m30, liftOntoGround(p.sim, p.qpos, p.nq, p.sdf));
    const result = refinePosed(core, p, trim(grounded, a, b + 1), p.qpos.subarray(a * p.nq, (b + 1) * p.nq), stages, opts, t0);
    const trans = grounded.trans.slice();
    const poses = grounded.poses.slice();
    trans.set(result.motion.trans, 3 * a);
    poses.set(result.motion.poses, POSE_WIDTH * a);
    return { motion: { ...grounded, trans, poses }, result, first: a, last: b };
  } finally {
    p.free();
  }
}
