// Typed wrapper over the wasm module's C ABI (wasm/include/mocon.h).
// Host-neutral: the browser Worker and Node both hand in the factory and the
// wasm bytes (see load-node.ts and the worker), everything else is shared.

// The contract's constants and function types are generated from mocon.h
// (mc.ts, contract.ts) rather than read from the core at load: TypeScript
// needs them where no core is loaded (the prior's spec, the viewer, layouts
// at module level) and as literal types. The core still reports its own
// (mc_contract), and createCore refuses a module whose hash of them differs.
import { CONTRACT_HASH, type CoreExports } from './contract';
import * as MC from './mc';

export { MC };

/** The wasm module: mocon.h's functions, the allocator and the heap views. */
export interface CoreModule extends CoreExports {
  HEAPU8: Uint8Array;
  HEAP32: Int32Array;
  HEAPF64: Float64Array;
  UTF8ToString(ptr: number): string;
  stringToUTF8(s: string, ptr: number, maxBytes: number): void;
  lengthBytesUTF8(s: string): number;
  _malloc(n: number): number;
  _free(ptr: number): void;
}

export type CoreFactory = (opts: { wasmBinary: ArrayBuffer | Uint8Array }) => Promise<CoreModule>;

/** A call into the core failed; the message is the core's own. */
export class EngineError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'EngineError';
  }
}

export interface SimDims {
  nq: number;
  nv: number;
  na: number;
  nu: number;
  nbody: number;
  /** length of the flat state: [time, qpos, qvel, act, qacc_warmstart] */
  state: number;
}

/** Number of target-pose values: 17 ball joints × axis-angle. */
export const TARGET_DOF = MC.TARGET_DOF;

/** Character build options (mocon.h MC_OPT_*); omitted fields keep the defaults. */
export interface CharacterOptions {
  /** kg, default 53.5 (Neural MoCon, Huang et al., CVPR 2022, supplementary Table 2) */
  totalMass?: number;
  /** sliding friction, default 0.9 (Table 2) */
  friction?: number;
  /** metres; > 0 switches contacts to condim 6; default 0 */
  rollingFriction?: number;
  /** MuJoCo steps per 1/240 s control step, default 1 (Table 2's NumSubSteps is 2; docs/character.md) */
  substeps?: number;
  /** Kd as implicit joint damping (default true) or fully explicit PD */
  implicitDamping?: boolean;
  /** multiplies Table 1's Kp and Kd, default 1 */
  gainScale?: number;
  /** when tracking, Kd damps the joint velocity error against the reference's (default true) instead of the velocity */
  targetVelocity?: boolean;
  /** PGS iterations per MuJoCo step, 1..1000, default 10 (Table 2) */
  solverIterations?: number;
  /** the body's links collide with each other too (default true), or only with the floor and the scene */
  selfContacts?: boolean;
  /** with implicit damping, h·Kd as joint armature (inside the contact solve, one factorisation a step) instead of MuJoCo's joint damping (default false) */
  dampingInMass?: boolean;
  /** multiplies Table 1's force limits (the PD torque's clamp), default 1 */
  forceScale?: number;
}
const OPTION_INDEX: Record<keyof CharacterOptions, number> = {
  totalMass: MC.OPT_TOTAL_MASS,
  friction: MC.OPT_FRICTION,
  rollingFriction: MC.OPT_ROLLING_FRICTION,
  substeps: MC.OPT_SUBSTEPS,
  implicitDamping: MC.OPT_IMPLICIT_DAMPING,
  gainScale: MC.OPT_GAIN_SCALE,
  targetVelocity: MC.OPT_TARGET_VELOCITY,
  solverIterations: MC.OPT_SOLVER_ITERATIONS,
  selfContacts: MC.OPT_SELF_CONTACTS,
  dampingInMass: MC.OPT_DAMPING_IN_MASS,
  forceScale: MC.OPT_FORCE_SCALE,
};

/**
 * Writes the fields of `values` that are set into heap[base + index[field]]
 * (booleans as 0 / 1): a named struct into one of mocon.h's indexed arrays.
 */
function putIndexed<K extends string>(heap: Float64Array, base: number, index: Record<K, number>, values: Partial<Record<K, number | boolean>>): void {
  for (const [key, i] of Object.entries(index) as [K, number][]) {
    const v = values[key];
    if (v !== undefined) heap[base + i] = typeof v === 'boolean' ? Number(v) : v;
  }
}

/** The viewer's description of a character (mc_character_json). */
export interface CharacterDescription {
  version: number;
  total_mass: number;
  nq: number;
  nv: number;
  timestep: number;
  substeps: number;
  bodies: { name: string; parent: number; smpl: number; mass: number; pos: number[]; quat: number[] }[];
  geoms: { body: number; type: string; size: number[]; pos: number[]; quat: number[] }[];
  joints: { name: string; smpl: number; qposadr: number; dofadr: number; kp: number; kd: number; force_limit: number; lower: number[]; upper: number[] }[];
  sites: { name: string; body: number; pos: number[] }[];
}

export class Core {
  constructor(readonly mod: CoreModule) {}

  /** "mocon 0.1.0 / MuJoCo 2.2.2" */
  version(): string {
    return this.mod.UTF8ToString(this.mod._mc_version());
  }

  mujocoVersion(): string {
    return this.mod.UTF8ToString(this.mod._mc_mujoco_version());
  }

  lastError(): string {
    return this.mod.UTF8ToString(this.mod._mc_last_error());
  }

  /** Compiles an MJCF document; throws EngineError with MuJoCo's message. */
  loadXml(xml: string): Sim {
    const ptr = this.withString(xml, (p) => this.mod._mc_sim_from_xml(p));
    if (ptr === 0) throw new EngineError(this.lastError());
    return new Sim(this, ptr);
  }

  /**
   * Builds the physical character from 24 SMPL joints (72 numbers, SMPL
   * T-pose frame, +y up, metres) or, without joints, from the built-in
   * neutral skeleton, standing in `scene` (default: the flat ground at z = 0).
   * Throws EngineError naming the bad joint, bone or option.
   */
  buildCharacter(joints?: ArrayLike<number>, options: CharacterOptions = {}, scene?: Scene): Character {
    const m = this.mod;
    const opts = m._malloc(8 * MC.OPT_COUNT);
    const pts = joints ? m._malloc(8 * Math.max(1, joints.length)) : 0;
    try {
      m._mc_character_default_options(opts);
      putIndexed(m.HEAPF64, opts >> 3, OPTION_INDEX, options);
      if (joints) m.HEAPF64.set(joints, pts >> 3);
      const ptr = scene
        ? m._mc_character_build_in_scene(pts, joints ? joints.length : 0, opts, scene.handle)
        : m._mc_character_build(pts, joints ? joints.length : 0, opts);
      if (ptr === 0) throw new EngineError(this.lastError());
      return new Character(this, ptr);
    } finally {
      m._free(opts);
      if (pts) m._free(pts);
    }
  }

  /** Copies s into the wasm heap for the duration of fn. */
  withString<T>(s: string, fn: (ptr: number) => T): T {
    const n = this.mod.lengthBytesUTF8(s) + 1;
    const p = this.mod._malloc(n);
    try {
      this.mod.stringToUTF8(s, p, n);
      return fn(p);
    } finally {
      this.mod._free(p);
    }
  }

  /** The n values a core function writes into the buffer it is given (a scratch buffer for the call): doubles, or int32s. */
  readOut<H extends 'HEAPF64' | 'HEAP32'>(heap: H, n: number, fill: (ptr: number) => void): CoreModule[H] {
    const size = heap === 'HEAPF64' ? 8 : 4;
    const p = this.mod._malloc(size * Math.max(1, n));
    try {
      fill(p);
      // read the heap after the call: a call that grows memory replaces the views
      return this.mod[heap].slice(p / size, p / size + n) as CoreModule[H];
    } finally {
      this.mod._free(p);
    }
  }
}

/** A built character: its MJCF, its description, and simulations of it. */
export class Character {
  readonly mjcf: string;
  readonly description: CharacterDescription;
  /** the symmetrised rest joints it was built on (72, SMPL frame) */
  readonly restJoints: Float64Array;
  private ptr: number;

  constructor(
    private readonly core: Core,
    ptr: number,
  ) {
    this.ptr = ptr;
    const m = core.mod;
    this.mjcf = m.UTF8ToString(m._mc_character_mjcf(ptr));
    this.description = JSON.parse(m.UTF8ToString(m._mc_character_json(ptr))) as CharacterDescription;
    this.restJoints = core.readOut('HEAPF64', MC.SMPL_VALUES, (buf) => m._mc_character_rest_joints(ptr, buf));
  }

  /** A sampler for this character (its own model copy; see Sampler). */
  sampler(maxStarts: number, maxKeep: number): Sampler {
    if (this.ptr === 0) throw new EngineError('Character used after free()');
    const ptr = this.core.mod._mc_sampler_create(this.ptr, maxStarts, maxKeep);
    if (ptr === 0) throw new EngineError(this.core.lastError());
    return new Sampler(this.core, ptr, maxStarts, maxKeep, this.description);
  }

  /** The raw pointer, for other core calls that take an mc_character (the refinement). */
  get handle(): number {
    if (this.ptr === 0) throw new EngineError('Character used after free()');
    return this.ptr;
  }

  /** A new simulation standing in the rest pose, PD targets at rest. */
  simulate(): Sim {
    if (this.ptr === 0) throw new EngineError('Character used after free()');
    const sim = this.core.mod._mc_sim_from_character(this.ptr);
    if (sim === 0) throw new EngineError(this.core.lastError());
    return new Sim(this.core, sim);
  }

  free(): void {
    if (this.ptr !== 0) this.core.mod._mc_character_free(this.ptr);
    this.ptr = 0;
  }
}

/** One mjModel + mjData. Buffers are allocated once, here, not per call. */
export class Sim {
  readonly dims: SimDims;
  private ptr: number;
  private readonly stateBuf: number;
  private readonly posesBuf: number;
  private readonly targetBuf: number;

  constructor(
    private readonly core: Core,
    ptr: number,
  ) {
    this.ptr = ptr;
    const m = core.mod;
    const dim = core.readOut('HEAP32', MC.DIMS_COUNT, (d) => m._mc_sim_dims(ptr, d));
    this.dims = { nq: dim[MC.DIM_NQ], nv: dim[MC.DIM_NV], na: dim[MC.DIM_NA], nu: dim[MC.DIM_NU], nbody: dim[MC.DIM_NBODY], state: dim[MC.DIM_STATE] };
    this.stateBuf = m._malloc(8 * this.dims.state);
    this.posesBuf = m._malloc(8 * MC.BODY_POSE * this.dims.nbody);
    this.targetBuf = m._malloc(8 * TARGET_DOF);
  }

  private get live(): number {
    if (this.ptr === 0) throw new EngineError('Sim used after free()');
    return this.ptr;
  }

  /** Runs n steps; throws EngineError if MuJoCo reported an instability. */
  step(n = 1): void {
    if (this.core.mod._mc_sim_step(this.live, n) !== 0) throw new EngineError(this.core.lastError());
  }

  getState(): Float64Array {
    this.core.mod._mc_sim_get_state(this.live, this.stateBuf);
    return this.heapCopy(this.stateBuf, this.dims.state);
  }

  setState(state: ArrayLike<number>): void {
    if (state.length !== this.dims.state) {
      throw new EngineError(`setState: expected ${this.dims.state} values, got ${state.length}`);
    }
    this.core.mod.HEAPF64.set(state, this.stateBuf >> 3);
    if (this.core.mod._mc_sim_set_state(this.live, this.stateBuf) !== 0) {
      throw new EngineError(this.core.lastError());
    }
  }

  reset(): void {
    this.core.mod._mc_sim_reset(this.live);
  }

  /** nbody × (x, y, z, qw, qx, qy, qz) for the current qpos. */
  bodyPoses(): Float64Array {
    this.core.mod._mc_sim_body_poses(this.live, this.posesBuf);
    return this.heapCopy(this.posesBuf, MC.BODY_POSE * this.dims.nbody);
  }

  /** PD targets of a character sim: 51 axis-angle values, joint order of the description. */
  setPdTargets(axisAngle: ArrayLike<number>): void {
    if (axisAngle.length !== TARGET_DOF) {
      throw new EngineError(`setPdTargets: expected ${TARGET_DOF} values, got ${axisAngle.length}`);
    }
    this.core.mod.HEAPF64.set(axisAngle, this.targetBuf >> 3);
    if (this.core.mod._mc_sim_set_pd_targets(this.live, this.targetBuf) !== 0) throw new EngineError(this.core.lastError());
  }

  /** n control steps of 1/240 s with the PD torque recomputed at each. */
  controlStep(n = 1): void {
    if (this.core.mod._mc_sim_control_step(this.live, n) !== 0) throw new EngineError(this.core.lastError());
  }

  /** The clamped PD torques of the last control step (51). */
  pdTorques(): Float64Array {
    this.core.mod._mc_sim_pd_torques(this.live, this.targetBuf);
    return this.heapCopy(this.targetBuf, TARGET_DOF);
  }

  /** Lowest world z of the body's geometry for the current qpos. */
  lowestPoint(): number {
    return this.core.mod._mc_sim_lowest_point(this.live);
  }

  /** Centre of mass of the whole body for the current qpos (world, metres). */
  centreOfMass(): [number, number, number] {
    this.core.mod._mc_sim_com(this.live, this.targetBuf);
    const c = this.heapCopy(this.targetBuf, 3);
    return [c[0], c[1], c[2]];
  }

  /**
   * Dynamic balance of the current qpos and qvel with acceleration `qacc`
   * (nv) on the floor z = 0 (mc_sim_balance): the vertical ground force the
   * motion needs as a share of the weight, its centre of pressure, and that
   * point's distance from the support of the body's points within `height`
   * of the floor, in the current qpos and in the qpos of `window` (k × nq:
   * the frames the accelerations were differenced over). 0: on it;
   * Infinity: nothing is; NaN: a hop, under a tenth of the weight needed.
   */
  balance(qacc: ArrayLike<number>, height: number, window: ArrayLike<number> = []): { weightShare: number; cop: [number, number]; outside: number } {
    const { nq, nv } = this.dims;
    if (qacc.length !== nv) throw new EngineError(`balance: expected ${nv} accelerations, got ${qacc.length}`);
    if (window.length % nq !== 0) throw new EngineError(`balance: the window has ${window.length} values, not a multiple of nq = ${nq}`);
    const m = this.core.mod;
    // one buffer: qacc, the window, the results
    const buf = m._malloc(8 * (nv + window.length + MC.BALANCE_COUNT));
    try {
      m.HEAPF64.set(qacc, buf >> 3);
      m.HEAPF64.set(window, (buf >> 3) + nv);
      const out = buf + 8 * (nv + window.length);
      if (m._mc_sim_balance(this.live, buf, buf + 8 * nv, window.length / nq, height, out) !== 0) throw new EngineError(this.core.lastError());
      const b = this.heapCopy(out, MC.BALANCE_COUNT);
      return { weightShare: b[MC.BALANCE_WEIGHT_SHARE], cop: [b[MC.BALANCE_COP_X], b[MC.BALANCE_COP_Y]], outside: b[MC.BALANCE_OUTSIDE] };
    } finally {
      m._free(buf);
    }
  }

  ncon(): number {
    return this.core.mod._mc_sim_ncon(this.live);
  }

  /** How far the body's shapes are above the scene of `sdf` (negative: deepest penetration). */
  sceneClearance(sdf: SceneSdf): number {
    return this.core.mod._mc_sim_scene_clearance(this.live, sdf.handle);
  }

  bodyName(i: number): string {
    return this.core.mod.UTF8ToString(this.core.mod._mc_sim_body_name(this.live, i));
  }

  free(): void {
    if (this.ptr === 0) return;
    const m = this.core.mod;
    m._mc_sim_free(this.ptr);
    m._free(this.stateBuf);
    m._free(this.posesBuf);
    m._free(this.targetBuf);
    this.ptr = 0;
  }

  // The heap may grow (and HEAPF64 be replaced) on any call: read it fresh.
  private heapCopy(ptr: number, n: number): Float64Array {
    return this.core.mod.HEAPF64.slice(ptr >> 3, (ptr >> 3) + n);
  }
}

/**
 * Instantiates the module from its factory and bytes. Throws EngineError if
 * it was built from another mocon.h than web/src/engine/mc.ts (a stale build
 * or a stale generated file): every buffer size could be wrong.
 */
export async function createCore(factory: CoreFactory, wasmBinary: ArrayBuffer | Uint8Array): Promise<Core> {
  const mod = await factory({ wasmBinary });
  const hash = mod._mc_contract_hash() >>> 0;
  if (hash !== CONTRACT_HASH) {
    const hex = (h: number) => `0x${h.toString(16).padStart(8, '0')}`;
    throw new EngineError(`wasm core built from another mocon.h than mc.ts (contract hash ${hex(hash)}, expected ${hex(CONTRACT_HASH)}): rebuild with scripts/build-core.sh`);
  }
  return new Core(mod);
}

/** Cost weights of the sampler (wasm/src/cost.h). */
export interface CostWeights {
  pose: number;
  root: number;
  effector: number;
  balance: number;
  com: number;
  /** the horizontal slip over a frame of each foot the reference has planted (Sampler.setReference's `planted`); 0: off */
  stance: number;
}

const COST_INDEX: Record<keyof CostWeights, number> = {
  pose: MC.COST_POSE,
  root: MC.COST_ROOT,
  effector: MC.COST_EFFECTOR,
  balance: MC.COST_BALANCE,
  com: MC.COST_COM,
  stance: MC.COST_STANCE,
};

/** Layout of one kept-sample record (mocon.h MC_RECORD_*). */
export const RECORD = {
  sample: MC.RECORD_SAMPLE,
  start: MC.RECORD_START,
  cost: MC.RECORD_COST,
  leftFoot: MC.RECORD_LEFT_FOOT,
  rightFoot: MC.RECORD_RIGHT_FOOT,
  otherContacts: MC.RECORD_OTHER_CONTACTS,
  offset: MC.RECORD_OFFSET,
  torques: MC.RECORD_TORQUES,
  terms: MC.RECORD_TERMS,
  state: MC.RECORD_STATE,
} as const;

/**
 * One frame of sampling-based control in the core (mc_sampler_*). Buffers on
 * the wasm heap are sized once here; every call copies its inputs in.
 */
export class Sampler {
  readonly recordSize: number;
  readonly stateSize: number;
  private ptr: number;
  private readonly nq: number;
  private readonly nv: number;
  private readonly buf: { [k in 'qprev' | 'q' | 'qvel' | 'steps' | 'states' | 'mean' | 'std' | 'weights']: number };
  private costsBuf = 0;
  private recordsBuf = 0;
  private costsCap = 0;

  constructor(
    private readonly core: Core,
    ptr: number,
    private readonly maxStarts: number,
    private readonly maxKeep: number,
    desc: CharacterDescription,
  ) {
    const m = core.mod;
    this.ptr = ptr;
    this.nq = desc.nq;
    this.nv = desc.nv;
    this.recordSize = m._mc_sampler_record_size(ptr);
    // a record is its header and one state (MC_DIM_STATE of the character's sim)
    this.stateSize = this.recordSize - RECORD.state;
    this.buf = {
      qprev: m._malloc(8 * this.nq),
      q: m._malloc(8 * this.nq),
      qvel: m._malloc(8 * this.nv),
      steps: m._malloc(8 * MC.STEP_QUATS),
      states: m._malloc(8 * maxStarts * this.stateSize),
      mean: m._malloc(8 * maxStarts * TARGET_DOF),
      std: m._malloc(8 * maxStarts * TARGET_DOF),
      weights: m._malloc(8 * MC.COST_COUNT),
    };
    this.recordsBuf = m._malloc(8 * Math.max(1, maxKeep) * this.recordSize);
  }

  private get live(): number {
    if (this.ptr === 0) throw new EngineError('Sampler used after free()');
    return this.ptr;
  }

  private put(ptr: number, values: ArrayLike<number>, expected: number, what: string): void {
    if (values.length !== expected) throw new EngineError(`${what}: expected ${expected} values, got ${values.length}`);
    this.core.mod.HEAPF64.set(values, ptr >> 3);
  }

  setWeights(w: CostWeights): void {
    for (const k of Object.keys(COST_INDEX) as (keyof CostWeights)[]) {
      if (typeof w[k] !== 'number') throw new EngineError(`weights: expected a number for ${k}, got ${String(w[k])}`);
    }
    putIndexed(this.core.mod.HEAPF64, this.buf.weights >> 3, COST_INDEX, w);
    this.core.mod._mc_sampler_set_weights(this.live, this.buf.weights);
  }

  /** planted: whether the reference has the left and the right foot planted at the frame to reach (the stance term's feet) */
  setReference(
    qposPrev: ArrayLike<number>, qpos: ArrayLike<number>, qvel: ArrayLike<number>, stepQuats: ArrayLike<number>,
    planted: readonly [number, number] = [0, 0],
  ): void {
    this.put(this.buf.qprev, qposPrev, this.nq, 'reference qpos_prev');
    this.put(this.buf.q, qpos, this.nq, 'reference qpos');
    this.put(this.buf.qvel, qvel, this.nv, 'reference qvel');
    this.put(this.buf.steps, stepQuats, MC.STEP_QUATS, 'reference step quaternions');
    if (this.core.mod._mc_sampler_set_reference(this.live, this.buf.qprev, this.buf.q, this.buf.qvel, this.buf.steps) !== 0) {
      throw new EngineError(this.core.lastError());
    }
    this.core.mod._mc_sampler_set_planted(this.live, planted[0] ? 1 : 0, planted[1] ? 1 : 0);
  }

  setStarts(k: number, states: ArrayLike<number>, mean: ArrayLike<number>, std: ArrayLike<number>): void {
    if (!(k >= 1 && k <= this.maxStarts)) throw new EngineError(`start states: expected 1..${this.maxStarts}, got ${k}`);
    this.put(this.buf.states, states, k * this.stateSize, 'start states');
    this.put(this.buf.mean, mean, k * TARGET_DOF, 'sampling mean');
    this.put(this.buf.std, std, k * TARGET_DOF, 'sampling std');
    if (this.core.mod._mc_sampler_set_starts(this.live, k, this.buf.states, this.buf.mean, this.buf.std) !== 0) {
      throw new EngineError(this.core.lastError());
    }
  }

  /** Evaluates sample ids [first, first+count); returns their costs and the best `keep` records. */
  run(seed: number, frame: number, first: number, count: number, keep: number): { costs: Float64Array; records: Float64Array } {
    const m = this.core.mod;
    if (keep > this.maxKeep) throw new EngineError(`keep: at most ${this.maxKeep}, got ${keep}`);
    if (count > this.costsCap) {
      if (this.costsBuf) m._free(this.costsBuf);
      this.costsCap = count;
      this.costsBuf = m._malloc(8 * Math.max(1, count));
    }
    const kept = m._mc_sampler_run(this.live, seed | 0, frame, first, count, keep, this.costsBuf, this.recordsBuf);
    if (kept < 0) throw new EngineError(this.core.lastError());
    return {
      costs: m.HEAPF64.slice(this.costsBuf >> 3, (this.costsBuf >> 3) + count),
      records: m.HEAPF64.slice(this.recordsBuf >> 3, (this.recordsBuf >> 3) + kept * this.recordSize),
    };
  }

  /**
   * CMA-ES on this frame's cost from start state `start` (the paper's Sec. 1.2:
   * population 6, 30 generations by default): the final mean and std of the
   * 51-D offset, the best sample's record, and the rollouts it took.
   */
  optimize(start: number, seed: number, frame: number, generations = 30, population = 6, sigma0 = 0.1): { mean: Float64Array; std: Float64Array; record: Float64Array; evaluations: number } {
    const m = this.core.mod;
    const mean = m._malloc(8 * TARGET_DOF);
    const std = m._malloc(8 * TARGET_DOF);
    const rec = m._malloc(8 * this.recordSize);
    try {
      const evals = m._mc_sampler_optimize(this.live, start, seed | 0, frame, generations, population, sigma0, mean, std, rec);
      if (evals < 0) throw new EngineError(this.core.lastError());
      return {
        mean: m.HEAPF64.slice(mean >> 3, (mean >> 3) + TARGET_DOF),
        std: m.HEAPF64.slice(std >> 3, (std >> 3) + TARGET_DOF),
        record: m.HEAPF64.slice(rec >> 3, (rec >> 3) + this.recordSize),
        evaluations: evals,
      };
    } finally {
      m._free(mean);
      m._free(std);
      m._free(rec);
    }
  }

  free(): void {
    if (this.ptr === 0) return;
    const m = this.core.mod;
    m._mc_sampler_free(this.ptr);
    for (const p of Object.values(this.buf)) m._free(p);
    m._free(this.recordsBuf);
    if (this.costsBuf) m._free(this.costsBuf);
    this.ptr = 0;
  }
}

/** The grid of a scene SDF (mc_sdf_info). */
export interface SdfInfo {
  /** samples along x, y, z */
  size: [number, number, number];
  /** world position of sample (0, 0, 0), metres */
  origin: [number, number, number];
  /** voxel size, metres */
  spacing: number;
  /** the most memory the build held at once */
  peakBytes: number;
  /** samples of the exact narrow band */
  seeds: number;
}

/** Builds a scene SDF (the paper's Sec. 1.6) from a triangle mesh; throws EngineError naming the bad vertex or triangle. */
export function buildSdf(core: Core, vertices: Float64Array, triangles: Int32Array, resolution = 256, margin = 0.1): SceneSdf {
  const m = core.mod;
  const v = m._malloc(8 * Math.max(1, vertices.length));
  const t = m._malloc(4 * Math.max(1, triangles.length));
  try {
    m.HEAPF64.set(vertices, v >> 3);
    m.HEAP32.set(triangles, t >> 2);
    const ptr = m._mc_sdf_build(v, Math.floor(vertices.length / 3), t, Math.floor(triangles.length / 3), resolution, margin);
    if (ptr === 0) throw new EngineError(core.lastError());
    return new SceneSdf(core, ptr);
  } finally {
    m._free(v);
    m._free(t);
  }
}

/** A built scene SDF: trilinear signed distances and gradients at points. */
export class SceneSdf {
  readonly info: SdfInfo;
  private ptr: number;

  constructor(
    private readonly core: Core,
    ptr: number,
  ) {
    this.ptr = ptr;
    const m = core.mod;
    const i = core.readOut('HEAPF64', MC.SDF_INFO_COUNT, (out) => m._mc_sdf_info(ptr, out));
    this.info = {
      size: [i[MC.SDF_NX], i[MC.SDF_NY], i[MC.SDF_NZ]],
      origin: [i[MC.SDF_ORIGIN_X], i[MC.SDF_ORIGIN_Y], i[MC.SDF_ORIGIN_Z]],
      spacing: i[MC.SDF_SPACING],
      peakBytes: i[MC.SDF_PEAK_BYTES],
      seeds: i[MC.SDF_SEEDS],
    };
  }

  /** Signed distances at points (3n, world frame), and their gradients (3n) when asked. */
  query(points: ArrayLike<number>, withGradients = false): { distances: Float64Array; gradients: Float64Array | null } {
    if (this.ptr === 0) throw new EngineError('SceneSdf used after free()');
    const m = this.core.mod;
    const n = Math.floor(points.length / 3);
    const p = m._malloc(8 * Math.max(1, 3 * n));
    const d = m._malloc(8 * Math.max(1, n));
    const g = withGradients ? m._malloc(8 * Math.max(1, 3 * n)) : 0;
    try {
      m.HEAPF64.set(points, p >> 3);
      if (m._mc_sdf_query(this.ptr, p, n, d, g) !== 0) throw new EngineError(this.core.lastError());
      return {
        distances: m.HEAPF64.slice(d >> 3, (d >> 3) + n),
        gradients: g ? m.HEAPF64.slice(g >> 3, (g >> 3) + 3 * n) : null,
      };
    } finally {
      m._free(p);
      m._free(d);
      if (g) m._free(g);
    }
  }

  /** The raw pointer, for other core calls that take an mc_sdf. */
  get handle(): number {
    if (this.ptr === 0) throw new EngineError('SceneSdf used after free()');
    return this.ptr;
  }

  free(): void {
    if (this.ptr !== 0) this.core.mod._mc_sdf_free(this.ptr);
    this.ptr = 0;
  }
}

/** A triangle mesh: vertices (x y z, world frame, z up, metres) and vertex-index triples. */
export interface TriangleMesh {
  vertices: Float64Array;
  triangles: Int32Array;
}

/**
 * A scene in the core (mc_scene_*): ground plane, boxes, height field. Its
 * flat description (docs/scenes.md) is what crosses to workers and links.
 */
export class Scene {
  private ptr: number;

  private constructor(
    private readonly core: Core,
    ptr: number,
  ) {
    this.ptr = ptr;
  }

  /** From a flat description; throws EngineError naming the bad field. */
  static create(core: Core, description: ArrayLike<number>): Scene {
    const m = core.mod;
    const d = m._malloc(8 * Math.max(1, description.length));
    try {
      m.HEAPF64.set(description, d >> 3);
      const ptr = m._mc_scene_create(d, description.length);
      if (ptr === 0) throw new EngineError(core.lastError());
      return new Scene(core, ptr);
    } finally {
      m._free(d);
    }
  }

  /** A terrain mesh sampled into a height field, `spacing` metres apart. */
  static fromTerrain(core: Core, mesh: TriangleMesh, spacing: number): Scene {
    const m = core.mod;
    const v = m._malloc(8 * Math.max(1, mesh.vertices.length));
    const t = m._malloc(4 * Math.max(1, mesh.triangles.length));
    try {
      m.HEAPF64.set(mesh.vertices, v >> 3);
      m.HEAP32.set(mesh.triangles, t >> 2);
      const ptr = m._mc_scene_from_terrain(v, Math.floor(mesh.vertices.length / 3), t, Math.floor(mesh.triangles.length / 3), spacing);
      if (ptr === 0) throw new EngineError(core.lastError());
      return new Scene(core, ptr);
    } finally {
      m._free(v);
      m._free(t);
    }
  }

  get handle(): number {
    if (this.ptr === 0) throw new EngineError('Scene used after free()');
    return this.ptr;
  }

  description(): Float64Array {
    const m = this.core.mod;
    return this.core.readOut('HEAPF64', m._mc_scene_description_size(this.handle), (out) => m._mc_scene_description(this.handle, out));
  }

  /** The scene's triangles, the ground a square of half-size floorHalf around floorCenter (x, y). */
  mesh(floorCenter: [number, number], floorHalf: number): TriangleMesh {
    const m = this.core.mod;
    const c = m._malloc(8 * 2);
    const size = m._malloc(4 * 2);
    try {
      m.HEAPF64.set(floorCenter, c >> 3);
      m._mc_scene_mesh_size(this.handle, c, floorHalf, size);
      const [nv, nt] = [m.HEAP32[size >> 2], m.HEAP32[(size >> 2) + 1]];
      const v = m._malloc(8 * 3 * nv);
      const t = m._malloc(4 * 3 * nt);
      m._mc_scene_mesh(this.handle, c, floorHalf, v, t);
      const mesh = { vertices: m.HEAPF64.slice(v >> 3, (v >> 3) + 3 * nv), triangles: m.HEAP32.slice(t >> 2, (t >> 2) + 3 * nt) };
      m._free(v);
      m._free(t);
      return mesh;
    } finally {
      m._free(c);
      m._free(size);
    }
  }

  free(): void {
    if (this.ptr !== 0) this.core.mod._mc_scene_free(this.ptr);
    this.ptr = 0;
  }
}
