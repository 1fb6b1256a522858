// SMPL-format body model files (.npz with v_template, shapedirs, J_regressor,
// kintree_table, and for a skinned mesh weights and f) → the 24 T-pose joints
// of a body shape, for building a shape-specific character, and the shaped
// mesh with its skinning weights. The official files are licensed: they stay
// on the user's machine, and tests make their own tiny file of the same layout.
import { unzipSync } from 'fflate';

import { MotionFormatError, requireFinite } from './errors';
import { readNpzArrays } from './npz';
import { SMPL_PARENTS } from './skeleton';

export interface SmplModel {
  file: string;
  vertices: number;
  /** V×3 T-pose template, SMPL frame (+y up), metres */
  vTemplate: Float64Array;
  /** V×3×K shape blend shapes */
  shapedirs: Float64Array;
  numBetas: number;
  /** J×V joint regressor (J ≥ 24: SMPL-H/X list more joints after SMPL's 24) */
  jRegressor: Float64Array;
  regressorJoints: number;
  /** parent of every regressor joint (row 0 of kintree_table), −1 for the root */
  parents: Int32Array;
  /** V×J skinning weights and F×3 triangles; null when the file has neither */
  mesh: { weights: Float64Array; faces: Uint32Array } | null;
}

const REQUIRED = ['v_template', 'shapedirs', 'J_regressor', 'kintree_table'] as const;
const ARRAYS = [...REQUIRED, 'weights', 'f'] as const;

/** Whether an .npz holds a body model rather than a motion (reads the zip directory only). */
export function isSmplModelFile(bytes: Uint8Array): boolean {
  const names = new Set<string>();
  try {
    unzipSync(bytes, { filter: (f) => (names.add(f.name.replace(/\.npy$/, '')), false) });
  } catch {
    return false; // not a zip: the motion reader says what is wrong with it
  }
  return names.has('v_template') && names.has('J_regressor');
}

export function readSmplModel(bytes: Uint8Array, file: string): SmplModel {
  const arrays = readNpzArrays(bytes, file, ARRAYS);
  const numeric = (key: (typeof ARRAYS)[number]): { shape: number[]; data: Float64Array } => {
    const a = arrays.get(key);
    if (!a) throw new MotionFormatError(file, key, `an array '${key}' (SMPL model layout)`, `found ${[...arrays.keys()].join(', ') || 'none'}`);
    if (!(a.data instanceof Float64Array)) throw new MotionFormatError(file, key, 'a numeric array', `dtype ${a.dtype}`);
    requireFinite(file, key, a.data);
    return { shape: a.shape, data: a.data };
  };

  const v = numeric('v_template');
  if (v.shape.length !== 2 || v.shape[1] !== 3 || v.shape[0] < 24) {
    throw new MotionFormatError(file, 'v_template', 'shape (V, 3) with V ≥ 24', `got (${v.shape.join(', ')})`);
  }
  const V = v.shape[0];
  const s = numeric('shapedirs');
  if (s.shape.length !== 3 || s.shape[0] !== V || s.shape[1] !== 3 || s.shape[2] < 1) {
    throw new MotionFormatError(file, 'shapedirs', `shape (${V}, 3, K) with K ≥ 1`, `got (${s.shape.join(', ')})`);
  }
  const j = numeric('J_regressor');
  if (j.shape.length !== 2 || j.shape[1] !== V || j.shape[0] < 24) {
    throw new MotionFormatError(file, 'J_regressor', `shape (J, ${V}) with J ≥ 24`, `got (${j.shape.join(', ')})`);
  }
  const k = numeric('kintree_table');
  if (k.shape.length !== 2 || k.shape[0] !== 2 || k.shape[1] !== j.shape[0]) {
    throw new MotionFormatError(file, 'kintree_table', `shape (2, ${j.shape[0]})`, `got (${k.shape.join(', ')})`);
  }
  // Row 0 holds the parents; the root's is -1 or its unsigned 32-bit form.
  const J = j.shape[0];
  const parents = new Int32Array(J);
  parents[0] = -1;
  for (let i = 1; i < J; i++) {
    const p = k.data[i];
    if (i < 24 && p !== SMPL_PARENTS[i]) {
      throw new MotionFormatError(file, 'kintree_table', `the SMPL kinematic tree (parent of joint ${i} = ${SMPL_PARENTS[i]})`, `got ${p}`);
    }
    // parents before children, so every walk towards the root ends
    if (!(Number.isInteger(p) && p >= 0 && p < i)) {
      throw new MotionFormatError(file, 'kintree_table', `the parent of joint ${i} to be a joint listed before it`, `got ${p}`);
    }
    parents[i] = p;
  }
  return {
    file,
    vertices: V,
    vTemplate: v.data,
    shapedirs: s.data,
    numBetas: s.shape[2],
    jRegressor: j.data,
    regressorJoints: J,
    parents,
    mesh: readMesh(file, V, J, arrays.has('weights') || arrays.has('f') ? numeric : null),
  };
}

function readMesh(
  file: string, V: number, J: number,
  numeric: ((key: 'weights' | 'f') => { shape: number[]; data: Float64Array }) | null,
): SmplModel['mesh'] {
  if (numeric === null) return null;
  const w = numeric('weights');
  if (w.shape.length !== 2 || w.shape[0] !== V || w.shape[1] !== J) {
    throw new MotionFormatError(file, 'weights', `shape (${V}, ${J}) (vertices × joints)`, `got (${w.shape.join(', ')})`);
  }
  for (let v = 0; v < V; v++) {
    let sum = 0;
    for (let jn = 0; jn < J; jn++) {
      const x = w.data[v * J + jn];
      if (x < 0) throw new MotionFormatError(file, 'weights', 'non-negative weights', `vertex ${v}, joint ${jn}: ${x}`);
      sum += x;
    }
    if (!(sum > 0)) throw new MotionFormatError(file, 'weights', 'every vertex bound to some joint', `vertex ${v} has all weights 0`);
  }
  const f = numeric('f');
  if (f.shape.length !== 2 || f.shape[1] !== 3 || f.shape[0] < 1) {
    throw new MotionFormatError(file, 'f', 'shape (F, 3) of triangles with F ≥ 1', `got (${f.shape.join(', ')})`);
  }
  const faces = new Uint32Array(f.data.length);
  for (let i = 0; i < f.data.length; i++) {
    const x = f.data[i];
    if (!(Number.isInteger(x) && x >= 0 && x < V)) {
      throw new MotionFormatError(file, 'f', `vertex indices in [0, ${V})`, `triangle ${Math.floor(i / 3)} has ${x}`);
    }
    faces[i] = x;
  }
  return { weights: w.data, faces };
}

/** v_template + shapedirs · betas: the T-pose vertices of a shape (V×3, SMPL frame). */
export function shapedVertices(model: SmplModel, betas: ArrayLike<number>): Float64Array {
  if (betas.length > model.numBetas) {
    throw new MotionFormatError(model.file, 'betas', `at most ${model.numBetas} shape coefficients`, `got ${betas.length}`);
  }
  requireFinite(model.file, 'betas', betas);
  const K = model.numBetas;
  const shaped = new Float64Array(model.vertices * 3);
  for (let i = 0; i < shaped.length; i++) {
    let x = model.vTemplate[i];
    for (let b = 0; b < betas.length; b++) x += model.shapedirs[i * K + b] * betas[b];
    shaped[i] = x;
  }
  return shaped;
}

/** joints = J_regressor · (v_template + shapedirs · betas), first 24 joints, 72 numbers. */
export function smplJoints(model: SmplModel, betas: ArrayLike<number> = []): Float64Array {
  const V = model.vertices;
  const shaped = shapedVertices(model, betas);
  const joints = new Float64Array(72);
  for (let jn = 0; jn < 24; jn++) {
    for (let vi = 0; vi < V; vi++) {
      const w = model.jRegressor[jn * V + vi];
      if (w === 0) continue;
      for (let a = 0; a < 3; a++) joints[jn * 3 + a] += w * shaped[vi * 3 + a];
    }
  }
  return joints;
}

/** Influences per vertex a skinned mesh takes (three.js' SkinnedMesh uses 4). */
export const SKIN_INFLUENCES = 4;

/**
 * Skinning weights onto the joints that move (`bound`, SMPL indices): the
 * weight of any other joint goes to its nearest ancestor in `bound` (the
 * character merges toes into ankles and hands into wrists), then the 4
 * largest per vertex are kept and renormalised.
 */
export function skinWeights(model: SmplModel, bound: ReadonlySet<number>): { joints: Uint16Array; weights: Float32Array } {
  if (model.mesh === null) throw new MotionFormatError(model.file, 'weights', "skinning weights 'weights' and triangles 'f' for a mesh", 'the file has neither');
  if (!bound.has(0)) throw new Error('skinWeights: the root joint must be bound');
  const J = model.regressorJoints;
  const target = new Int32Array(J);
  for (let j = 0; j < J; j++) {
    let a = j;
    while (!bound.has(a)) a = model.parents[a];
    target[j] = a;
  }
  const V = model.vertices;
  const n = SKIN_INFLUENCES;
  const joints = new Uint16Array(V * n);
  const weights = new Float32Array(V * n);
  const acc = new Float64Array(24);
  const w = model.mesh.weights;
  for (let v = 0; v < V; v++) {
    acc.fill(0);
    for (let j = 0; j < J; j++) acc[target[j]] += w[v * J + j];
    let sum = 0;
    for (let k = 0; k < n; k++) {
      let best = 0;
      for (let j = 1; j < 24; j++) if (acc[j] > acc[best]) best = j;
      const x = Math.max(0, acc[best]); // fewer than 4 joints: the rest weigh 0
      joints[v * n + k] = best;
      weights[v * n + k] = x;
      sum += x;
      acc[best] = -1;
    }
    for (let k = 0; k < n; k++) weights[v * n + k] /= sum;
  }
  return { joints, weights };
}
