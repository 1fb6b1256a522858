// The prior network in onnxruntime-web (wasm backend, one thread, no
// SharedArrayBuffer), host-neutral: Node passes its import of the package,
// the browser's prior worker its own; both run the same wasm binary, so the
// same inputs give the same output bits.
import type * as Ort from 'onnxruntime-web';

import { TARGET_DOF } from '../engine/core';
import { PRIOR_INPUTS, PRIOR_OUTPUTS, type PriorSpec } from './spec';
import { STATE_DIM } from './state';

export type OrtModule = typeof Ort;

/** Rows × 114 each, in PRIOR_INPUTS order. */
export interface PriorInputs {
  rows: number;
  state: Float32Array;
  reference_prev: Float32Array;
  reference: Float32Array;
}

export interface PriorOutputs {
  /** rows × 51 */
  mean: Float32Array;
  std: Float32Array;
}

async function sha256Hex(bytes: Uint8Array): Promise<string> {
  const d = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes.slice().buffer));
  return Array.from(d, (b) => b.toString(16).padStart(2, '0')).join('');
}

/** One thread and no proxy worker: no SharedArrayBuffer needed, and results independent of the machine's cores. */
export function configureOrt(ort: OrtModule): void {
  ort.env.wasm.numThreads = 1;
  ort.env.wasm.proxy = false;
}

export class PriorModel {
  private constructor(private readonly ort: OrtModule, private readonly session: Ort.InferenceSession) {}

  /** Checks the bytes against prior.json (sha256, input and output names) and opens the session. */
  static async create(ort: OrtModule, bytes: Uint8Array, spec: PriorSpec, file: string): Promise<PriorModel> {
    const sha = await sha256Hex(bytes);
    if (sha !== spec.onnx.sha256) {
      throw new Error(`${file}: sha256 ${sha.slice(0, 16)}… does not match prior.json's onnx.sha256 ${spec.onnx.sha256.slice(0, 16)}… (export the model and its prior.json together)`);
    }
    configureOrt(ort);
    let session: Ort.InferenceSession;
    try {
      session = await ort.InferenceSession.create(bytes, { executionProviders: ['wasm'], graphOptimizationLevel: 'all' });
    } catch (e) {
      throw new Error(`${file}: onnxruntime cannot load it as an ONNX model (${(e as Error).message ?? e})`);
    }
    const same = (a: readonly string[], b: readonly string[]): boolean => a.length === b.length && a.every((x, i) => x === b[i]);
    if (!same(session.inputNames, PRIOR_INPUTS) || !same(session.outputNames, PRIOR_OUTPUTS)) {
      await session.release();
      throw new Error(`${file}: graph inputs [${session.inputNames.join(', ')}] → outputs [${session.outputNames.join(', ')}], expected [${PRIOR_INPUTS.join(', ')}] → [${PRIOR_OUTPUTS.join(', ')}]`);
    }
    return new PriorModel(ort, session);
  }

  async run(x: PriorInputs): Promise<PriorOutputs> {
    const feeds: Record<string, Ort.Tensor> = {};
    for (const name of PRIOR_INPUTS) {
      if (x[name].length !== x.rows * STATE_DIM) throw new Error(`prior input '${name}': expected ${x.rows} × ${STATE_DIM} values, got ${x[name].length}`);
      feeds[name] = new this.ort.Tensor('float32', x[name], [x.rows, STATE_DIM]);
    }
    const out = await this.session.run(feeds);
    const get = (name: string): Float32Array => {
      const t = out[name];
      if (!t || t.type !== 'float32' || t.data.length !== x.rows * TARGET_DOF) throw new Error(`prior output '${name}': expected float32 ${x.rows} × ${TARGET_DOF}`);
      return (t.data as Float32Array).slice();
    };
    const r = { mean: get('mean'), std: get('std') };
    for (const t of Object.values(out)) t.dispose();
    return r;
  }

  release(): Promise<void> {
    return this.session.release();
  }
}
