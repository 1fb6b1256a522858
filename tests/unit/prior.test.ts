// The learned prior in Node (onnxruntime-web, wasm backend): the committed
// model loads and gives finite means and positive stds per start state, the
// network input is the pseudo-gt layout, tracking with it is deterministic
// over worker counts, and a missing, corrupt or mismatched model or
// prior.json is an error naming the file and what is wrong.
import { copyFileSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import type { Character, Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { priorDistribution, priorInputs } from '../../web/src/prior/distribution';
import { DEFAULT_PRIOR, loadPriorNode, nodePrior } from '../../web/src/prior/load-node';
import type { PriorModel } from '../../web/src/prior/model';
import { parsePriorSpec } from '../../web/src/prior/spec';
import { STATE_DIM, stateVector } from '../../web/src/prior/state';
import { SamplerPool } from '../../web/src/tracking/pool';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { initialState, makeReference, type TrackingReference } from '../../web/src/tracking/reference';
import { DEFAULT_WEIGHTS, resultHash, track } from '../../web/src/tracking/tracker';

const SPEC = resolve(repoRoot, 'models/prior.json');
const init = { type: 'init', joints: null, options: {}, maxStarts: 6, maxKeep: 6, weights: DEFAULT_WEIGHTS } as const;

let core: Core;
let ch: Character;
let ref: TrackingReference;
let model: PriorModel;
let S: number;
beforeAll(async () => {
  core = await loadCoreNode();
  ch = core.buildCharacter();
  const sim = ch.simulate();
  S = sim.dims.state;
  ref = makeReference(demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8')), ch, sim);
  sim.free();
  model = (await loadPriorNode(DEFAULT_PRIOR)).model;
});
afterAll(async () => {
  await model.release();
  ch.free();
});

function startStates(t: number, k: number): Float64Array {
  const states = new Float64Array(k * S);
  for (let i = 0; i < k; i++) states.set(initialState(ref, t - i, S), i * S);
  return states;
}

describe('prior inputs and outputs', () => {
  it('builds the pseudo-gt layout: start states, the reference at t and at t + 1', () => {
    const x = priorInputs(ref, 40, startStates(40, 3), 3);
    const v = new Float64Array(STATE_DIM);
    stateVector(ref.description, ref.qpos, 40 * ref.nq, ref.qvel, 40 * ref.nv, v);
    // start state 0 is the reference's own state at t, so it equals reference_prev
    expect(Array.from(x.state.subarray(0, STATE_DIM))).toEqual(Array.from(Float32Array.from(v)));
    expect(Array.from(x.reference_prev.subarray(2 * STATE_DIM))).toEqual(Array.from(Float32Array.from(v)));
    stateVector(ref.description, ref.qpos, 41 * ref.nq, ref.qvel, 41 * ref.nv, v);
    expect(Array.from(x.reference.subarray(STATE_DIM, 2 * STATE_DIM))).toEqual(Array.from(Float32Array.from(v)));
    expect(x.state.subarray(STATE_DIM, 2 * STATE_DIM)).not.toEqual(x.state.subarray(0, STATE_DIM));
  });

  it('gives finite means and positive stds per start state, the same bits on every call', async () => {
    const dist = priorDistribution((x) => model.run(x));
    const a = await dist(ref, 60, startStates(60, 20), 20, new Float64Array(20 * 51));
    const b = await dist(ref, 60, startStates(60, 20), 20, new Float64Array(20 * 51));
    expect(a.mean.length).toBe(20 * 51);
    expect(a.mean.every(Number.isFinite)).toBe(true);
    expect(a.std.every((s) => s > 0 && s < 3)).toBe(true);
    expect(Buffer.from(a.mean.buffer).equals(Buffer.from(b.mean.buffer))).toBe(true);
    expect(Buffer.from(a.std.buffer).equals(Buffer.from(b.std.buffer))).toBe(true);
    // different start states, different distributions
    expect(a.mean.subarray(0, 51)).not.toEqual(a.mean.subarray(51 * 19, 51 * 20));
  });

  it('tracks with bit-identical results on 1 and 2 workers', async () => {
    const hashWith = async (workers: number): Promise<string> => {
      const pool = await SamplerPool.create(workers, spawnNodeWorker, init);
      try {
        const r = await track(ref, pool, { samples: 60, saved: 6, seed: 3, first: 0, last: 5 }, { distribution: priorDistribution((x) => model.run(x)) });
        return resultHash(r);
      } finally {
        pool.close();
      }
    };
    expect(await hashWith(2)).toBe(await hashWith(1));
  });
});

describe('prior files', () => {
  const dir = mkdtempSync(join(tmpdir(), 'mocon-prior-'));
  const spec = readFileSync(SPEC, 'utf8');

  it('a missing model or prior.json is an error naming the file', async () => {
    await expect(loadPriorNode(join(dir, 'none.onnx'))).rejects.toThrow(/none\.onnx: the prior model not found/);
    copyFileSync(DEFAULT_PRIOR, join(dir, 'lonely.onnx'));
    await expect(loadPriorNode(join(dir, 'lonely.onnx'))).rejects.toThrow(/lonely\.json: the prior description \(prior\.json\) of the model not found/);
    await expect(nodePrior(join(dir, 'none.onnx'))).rejects.toThrow(/not found/);
    await expect(loadPriorNode(join(dir, 'model.txt'))).rejects.toThrow(/expected an \.onnx file/);
  });

  it('--no-prior samples the Gaussian', async () => {
    const p = await nodePrior(false);
    expect(p.distribution).toBeUndefined();
    expect(p.label).toMatch(/Gaussian/);
  });

  it('a truncated or foreign model is refused (sha256 of prior.json), a matching but corrupt one by onnxruntime', async () => {
    const bytes = readFileSync(DEFAULT_PRIOR);
    writeFileSync(join(dir, 'cut.onnx'), bytes.subarray(0, 5000));
    writeFileSync(join(dir, 'cut.json'), spec);
    await expect(loadPriorNode(join(dir, 'cut.onnx'))).rejects.toThrow(/cut\.onnx: sha256 .* does not match prior\.json/);

    const junk = new Uint8Array(5000).fill(7);
    const sha = Buffer.from(await crypto.subtle.digest('SHA-256', junk)).toString('hex');
    const j = JSON.parse(spec);
    j.onnx.sha256 = sha;
    writeFileSync(join(dir, 'junk.onnx'), junk);
    writeFileSync(join(dir, 'junk.json'), JSON.stringify(j));
    await expect(loadPriorNode(join(dir, 'junk.onnx'))).rejects.toThrow(/junk\.onnx: onnxruntime cannot load it as an ONNX model/);
  });

  it('prior.json with a wrong field names the field and what was expected', () => {
    const j = JSON.parse(spec);
    expect(() => parsePriorSpec('{"format": ', 'p.json')).toThrow(/p\.json: not JSON/);
    expect(() => parsePriorSpec(JSON.stringify({ ...j, format: 'other/9' }), 'p.json')).toThrow(/p\.json: field 'format' must be 'mocon-prior\/1', got 'other\/9'/);
    const shape = structuredClone(j);
    shape.inputs[1].shape = ['batch', 113];
    expect(() => parsePriorSpec(JSON.stringify(shape), 'p.json')).toThrow(/field 'inputs\[1\]\.shape' must be \["batch", 114\]/);
    const names = structuredClone(j);
    names.outputs = [names.outputs[1], names.outputs[0]];
    expect(() => parsePriorSpec(JSON.stringify(names), 'p.json')).toThrow(/field 'outputs\[0\]\.name' must be 'mean', got 'std'/);
    expect(() => parsePriorSpec('[1]', 'p.json')).toThrow(/'\(top level\)' must be an object/);
  });

  it('the committed model matches the sha256 its prior.json records', async () => {
    copyFileSync(DEFAULT_PRIOR, join(dir, 'copy.onnx'));
    writeFileSync(join(dir, 'copy.json'), spec);
    const { model: m, spec: s } = await loadPriorNode(join(dir, 'copy.onnx'));
    expect(s.onnx.file).toBe('prior.onnx');
    await m.release();
  });
});
