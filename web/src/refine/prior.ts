// The refinement's pose prior (models/pose-prior.json, fitted by
// scripts/fit-pose-prior.ts): a Gaussian over the axis-angle values of the
// character's 17 movable joints, stored as its mean and whitening matrix.
export const POSE_PRIOR_FORMAT = 'mocon-pose-prior/1';
/** SMPL indices of the movable joints, in the character's target-pose order (wasm/src/character.cc kMovableSmpl). */
export const PRIOR_JOINTS: readonly number[] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 14, 15, 16, 17, 18, 19];
export const PRIOR_DIM = 3 * PRIOR_JOINTS.length;

export interface PosePrior {
  /** SMPL joint of each 3 values */
  joints: number[];
  /** PRIOR_DIM */
  mean: Float64Array;
  /** PRIOR_DIM × PRIOR_DIM row-major: E = ‖W (a − mean)‖² */
  whitening: Float64Array;
  /** where it came from (data files and their sha256, frames, regularisation) */
  provenance: unknown;
}

/** A pose prior file that cannot be used: which file, which field, what was expected. */
export class PosePriorError extends Error {
  constructor(readonly file: string, readonly field: string, readonly expected: string) {
    super(`${file}: ${field}: expected ${expected}`);
    this.name = 'PosePriorError';
  }
}

function numbers(file: string, field: string, v: unknown, n: number): Float64Array {
  if (!Array.isArray(v) || v.length !== n) {
    throw new PosePriorError(file, field, `${n} numbers, got ${Array.isArray(v) ? v.length : typeof v}`);
  }
  const out = Float64Array.from(v as number[]);
  const bad = (v as unknown[]).findIndex((x) => typeof x !== 'number' || !Number.isFinite(x));
  if (bad >= 0) throw new PosePriorError(file, `${field}[${bad}]`, `a finite number, got ${JSON.stringify(v[bad])}`);
  return out;
}

/** Checks a parsed pose prior JSON document. */
export function parsePosePrior(doc: unknown, file = 'pose-prior.json'): PosePrior {
  if (typeof doc !== 'object' || doc === null) throw new PosePriorError(file, 'document', 'a JSON object');
  const d = doc as Record<string, unknown>;
  if (d.format !== POSE_PRIOR_FORMAT) throw new PosePriorError(file, 'format', `'${POSE_PRIOR_FORMAT}', got ${JSON.stringify(d.format)}`);
  const joints = numbers(file, 'joints', d.joints, PRIOR_JOINTS.length);
  if (joints.some((j, i) => j !== PRIOR_JOINTS[i])) {
    throw new PosePriorError(file, 'joints', `the character's movable joints ${PRIOR_JOINTS.join(',')}`);
  }
  return {
    joints: Array.from(joints),
    mean: numbers(file, 'mean', d.mean, PRIOR_DIM),
    whitening: numbers(file, 'whitening', d.whitening, PRIOR_DIM * PRIOR_DIM),
    provenance: d.provenance ?? null,
  };
}
