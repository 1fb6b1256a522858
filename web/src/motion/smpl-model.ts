// SMPL-format body model files (.npz with v_template, shapedirs, J_regressor,
// kintree_table) → the 24 T-pose joints of a body shape, for building a
// shape-specific character. The official files are licensed: they stay on
// the user's machine, and tests make their own tiny file of the same layout.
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
}

const ARRAYS = ['v_template', 'shapedirs', 'J_regressor', 'kintree_table'] as const;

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
  for (let i = 1; i < 24; i++) {
    if (k.data[i] !== SMPL_PARENTS[i]) {
      throw new MotionFormatError(file, 'kintree_table', `the SMPL kinematic tree (parent of joint ${i} = ${SMPL_PARENTS[i]})`, `got ${k.data[i]}`);
    }
  }
  return {
    file,
    vertices: V,
    vTemplate: v.data,
    shapedirs: s.data,
    numBetas: s.shape[2],
    jRegressor: j.data,
    regressorJoints: j.shape[0],
  };
}

/** joints = J_regressor · (v_template + shapedirs · betas), first 24 joints, 72 numbers. */
export function smplJoints(model: SmplModel, betas: ArrayLike<number> = []): Float64Array {
  if (betas.length > model.numBetas) {
    throw new MotionFormatError(model.file, 'betas', `at most ${model.numBetas} shape coefficients`, `got ${betas.length}`);
  }
  requireFinite(model.file, 'betas', betas);
  const V = model.vertices;
  const K = model.numBetas;
  const shaped = new Float64Array(V * 3);
  for (let i = 0; i < V * 3; i++) {
    let x = model.vTemplate[i];
    for (let b = 0; b < betas.length; b++) x += model.shapedirs[i * K + b] * betas[b];
    shaped[i] = x;
  }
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
