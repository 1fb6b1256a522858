// Typed wrapper over the wasm module's C ABI (wasm/include/mocon.h).
// Host-neutral: the browser Worker and Node both hand in the factory and the
// wasm bytes (see load-node.ts and the worker), everything else is shared.

/** The raw exports of mocon_core.wasm that this wrapper uses. */
export interface CoreModule {
  HEAPU8: Uint8Array;
  HEAP32: Int32Array;
  HEAPF64: Float64Array;
  UTF8ToString(ptr: number): string;
  stringToUTF8(s: string, ptr: number, maxBytes: number): void;
  lengthBytesUTF8(s: string): number;
  _malloc(n: number): number;
  _free(ptr: number): void;
  _mc_version(): number;
  _mc_mujoco_version(): number;
  _mc_last_error(): number;
  _mc_sim_from_xml(xml: number): number;
  _mc_sim_free(sim: number): void;
  _mc_sim_dims(sim: number, out: number): void;
  _mc_sim_step(sim: number, n: number): number;
  _mc_sim_get_state(sim: number, out: number): void;
  _mc_sim_set_state(sim: number, state: number): number;
  _mc_sim_reset(sim: number): void;
  _mc_sim_body_poses(sim: number, out: number): void;
  _mc_sim_ncon(sim: number): number;
  _mc_sim_body_name(sim: number, i: number): number;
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

const DIMS_COUNT = 6; // MC_DIMS_COUNT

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
}

/** One mjModel + mjData. Buffers are allocated once, here, not per call. */
export class Sim {
  readonly dims: SimDims;
  private ptr: number;
  private readonly stateBuf: number;
  private readonly posesBuf: number;

  constructor(
    private readonly core: Core,
    ptr: number,
  ) {
    this.ptr = ptr;
    const m = core.mod;
    const d = m._malloc(4 * DIMS_COUNT);
    m._mc_sim_dims(ptr, d);
    const [nq, nv, na, nu, nbody, state] = Array.from(m.HEAP32.subarray(d >> 2, (d >> 2) + DIMS_COUNT));
    m._free(d);
    this.dims = { nq, nv, na, nu, nbody, state };
    this.stateBuf = m._malloc(8 * state);
    this.posesBuf = m._malloc(8 * 7 * nbody);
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
    return this.heapCopy(this.posesBuf, 7 * this.dims.nbody);
  }

  ncon(): number {
    return this.core.mod._mc_sim_ncon(this.live);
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
    this.ptr = 0;
  }

  // The heap may grow (and HEAPF64 be replaced) on any call: read it fresh.
  private heapCopy(ptr: number, n: number): Float64Array {
    return this.core.mod.HEAPF64.slice(ptr >> 3, (ptr >> 3) + n);
  }
}

/** Instantiates the module from its factory and bytes. */
export async function createCore(factory: CoreFactory, wasmBinary: ArrayBuffer | Uint8Array): Promise<Core> {
  return new Core(await factory({ wasmBinary }));
}
