// SMPL-format model files → shape-specific characters. The file is synthetic
// (4 vertices around each neutral joint, regressor = their mean, two made-up
// shape directions: stature and girth); the official model is never used.
import { zipSync } from 'fflate';
import { beforeAll, describe, expect, it } from 'vitest';

import type { Core } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';
import { MotionFormatError } from '../../web/src/motion/errors';
import { writeNpy } from '../../web/src/motion/npy';
import { SMPL_PARENTS, SMPL_REST } from '../../web/src/motion/skeleton';
import { isSmplModelFile, readSmplModel, skinWeights, smplJoints } from '../../web/src/motion/smpl-model';

const OFFSETS = [[0.01, 0, 0], [-0.01, 0, 0], [0, 0, 0.01], [0, 0, -0.01]];

function syntheticModel(patch: Record<string, Uint8Array | null> = {}): Uint8Array {
  const V = 24 * 4;
  const v = new Float64Array(V * 3);
  const dirs = new Float64Array(V * 3 * 2);
  const reg = new Float64Array(24 * V);
  SMPL_REST.forEach((j, jn) => {
    OFFSETS.forEach((o, k) => {
      const vi = jn * 4 + k;
      for (let a = 0; a < 3; a++) v[vi * 3 + a] = j[a] + o[a];
      dirs[(vi * 3 + 1) * 2 + 0] = 0.05 * (j[1] - SMPL_REST[0][1]); // beta 0: 5 % taller per unit
      dirs[(vi * 3 + 0) * 2 + 1] = 0.04 * j[0]; // beta 1: 4 % wider per unit
      dirs[(vi * 3 + 2) * 2 + 1] = 0.04 * j[2];
      reg[jn * V + vi] = 0.25;
    });
  });
  const parents = SMPL_PARENTS.map((p) => (p < 0 ? 4294967295 : p));
  const kintree = [...parents, ...SMPL_PARENTS.map((_, i) => i)];
  const files: Record<string, Uint8Array> = {
    'v_template.npy': writeNpy([V, 3], v),
    'shapedirs.npy': writeNpy([V, 3, 2], dirs),
    'J_regressor.npy': writeNpy([24, V], reg),
    'kintree_table.npy': writeNpy([2, 24], kintree),
  };
  for (const [k, val] of Object.entries(patch)) {
    if (val === null) delete files[k];
    else files[k] = val;
  }
  return zipSync(files);
}

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

describe('SMPL model file → character', () => {
  it('gives the template joints for zero betas', () => {
    const m = readSmplModel(syntheticModel(), 'model.npz');
    const j = smplJoints(m, [0, 0]);
    SMPL_REST.forEach((r, i) => r.forEach((x, a) => expect(j[3 * i + a]).toBeCloseTo(x, 12)));
  });

  it.each([
    ['short', [-2, 0]],
    ['tall', [2, 0]],
    ['heavy-set', [0, 2.5]],
  ])('a %s shape weighs 53.5 kg, stands on its feet and keeps its joints', (_name, betas) => {
    const joints = smplJoints(readSmplModel(syntheticModel(), 'model.npz'), betas);
    const ch = core.buildCharacter(joints);
    expect(ch.description.total_mass).toBeCloseTo(53.5, 9);
    expect(ch.description.nv).toBe(57);
    // rest joints: the symmetrised input, pelvis unchanged
    expect(Array.from(ch.restJoints.subarray(0, 3))).toEqual(Array.from(joints.subarray(0, 3)));
    // left/right bones of equal length
    const len = (c: number): number => {
      const p = SMPL_PARENTS[c];
      return Math.hypot(...[0, 1, 2].map((a) => ch.restJoints[3 * c + a] - ch.restJoints[3 * p + a]));
    };
    for (const [l, r] of [[4, 5], [7, 8], [18, 19], [16, 17]]) expect(len(l)).toBeCloseTo(len(r), 12);
    const sim = ch.simulate();
    sim.controlStep(48);
    expect(sim.getState().every(Number.isFinite)).toBe(true);
    sim.free();
    ch.free();
  });

  it('makes taller characters from taller betas', () => {
    const model = readSmplModel(syntheticModel(), 'model.npz');
    const height = (b: number[]): number => {
      const j = smplJoints(model, b);
      return j[3 * 15 + 1] - j[3 * 7 + 1]; // head above ankle
    };
    expect(height([2, 0])).toBeGreaterThan(height([0, 0]) * 1.08);
    expect(height([-2, 0])).toBeLessThan(height([0, 0]) * 0.92);
  });

  it('rejects malformed model files naming the field', () => {
    const bad = (patch: Record<string, Uint8Array | null>, field: RegExp): void => {
      expect(() => readSmplModel(syntheticModel(patch), 'bad.npz')).toThrow(MotionFormatError);
      expect(() => readSmplModel(syntheticModel(patch), 'bad.npz')).toThrow(field);
    };
    bad({ 'J_regressor.npy': null }, /bad\.npz: J_regressor/);
    bad({ 'shapedirs.npy': writeNpy([96, 3], new Float64Array(288)) }, /shapedirs: expected shape \(96, 3, K\)/);
    bad({ 'v_template.npy': writeNpy([96, 3], new Float64Array(288).fill(Number.NaN)) }, /v_template: expected finite/);
    bad({ 'kintree_table.npy': writeNpy([2, 24], new Float64Array(48)) }, /kintree_table: expected the SMPL kinematic tree/);
    const whole = syntheticModel();
    expect(() => readSmplModel(whole.subarray(0, whole.length >> 1), 'cut.npz')).toThrow(/cut\.npz: /);
    expect(() => smplJoints(readSmplModel(whole, 'model.npz'), [1, 2, 3])).toThrow(/betas: expected at most 2/);
    expect(() => smplJoints(readSmplModel(whole, 'model.npz'), [Number.NaN])).toThrow(/betas: expected finite/);
  });

  it('folds skinning weights of joints without a body into their ancestors, 4 per vertex, rows summing to 1', () => {
    const V = 96;
    const w = new Float64Array(V * 24);
    // vertex 0: spread over 6 joints, the toe (10) among them; vertex 1: all on the left hand (22)
    [[10, 0.3], [7, 0.1], [4, 0.25], [1, 0.2], [0, 0.1], [3, 0.05]].forEach(([j, x]) => (w[j] = x));
    w[24 + 22] = 1;
    for (let v = 2; v < V; v++) w[v * 24] = 1;
    const model = readSmplModel(syntheticModel({ 'weights.npy': writeNpy([V, 24], w), 'f.npy': writeNpy([1, 3], [0, 1, 2]) }), 'm.npz');
    const bound = new Set([0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21]);
    const skin = skinWeights(model, bound);
    expect(Array.from(skin.joints.subarray(0, 4))).toEqual([7, 4, 1, 0]); // toe 0.3 + ankle 0.1 = 0.4 first
    const kept = Array.from(skin.weights.subarray(0, 4));
    kept.forEach((x, i) => expect(x).toBeCloseTo([0.4, 0.25, 0.2, 0.1][i] / 0.95, 6));
    expect(skin.joints[4]).toBe(20); // hand → wrist
    expect(skin.weights[4]).toBeCloseTo(1, 6);
    expect(isSmplModelFile(syntheticModel())).toBe(true);
    expect(isSmplModelFile(zipSync({ 'poses.npy': writeNpy([1, 72], new Float64Array(72)) }))).toBe(false);
    expect(isSmplModelFile(new Uint8Array([1, 2, 3]))).toBe(false);
    expect(() => skinWeights(readSmplModel(syntheticModel(), 'plain.npz'), bound)).toThrow(/plain\.npz: weights: expected skinning weights/);
  });
});
