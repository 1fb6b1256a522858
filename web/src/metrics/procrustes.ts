// Similarity (Procrustes) alignment of two point sets: the least-squares
// scale s, proper rotation R and translation t with y ≈ s·R·x + t
// (Umeyama 1991, "Least-squares estimation of transformation parameters
// between two point patterns", IEEE TPAMI 13(4)). The 3×3 SVD it needs is a
// one-sided Jacobi (Hestenes) SVD: column rotations until the columns are
// orthogonal, which is accurate for small matrices and needs no eigen solver.
//
// Matrices are row-major Float64Array(9): m[3*r + c].

export interface Svd3 {
  /** left singular vectors (columns), orthonormal; det may be −1 */
  u: Float64Array;
  /** singular values, descending, >= 0 */
  s: Float64Array;
  /** right singular vectors (columns), orthonormal; det may be −1 */
  v: Float64Array;
}

const JACOBI_MAX_SWEEPS = 40;
const PAIRS: readonly (readonly [number, number])[] = [
  [0, 1],
  [0, 2],
  [1, 2],
];

/** a = U·diag(s)·Vᵀ for a 3×3 matrix a (row-major). */
export function svd3(a: ArrayLike<number>): Svd3 {
  // Work on a / max|a|: products of tiny entries would underflow to 0 and
  // make non-orthogonal columns look orthogonal; the scale returns at the end.
  let scale = 0;
  for (let i = 0; i < 9; i++) scale = Math.max(scale, Math.abs(a[i]));
  const inv = scale > 0 ? 1 / scale : 1;
  const w = Float64Array.from({ length: 9 }, (_, i) => a[i] * inv); // becomes U·diag(s)
  const v = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  for (let sweep = 0; sweep < JACOBI_MAX_SWEEPS; sweep++) {
    let rotated = false;
    for (const [p, q] of PAIRS) {
      let alpha = 0;
      let beta = 0;
      let gamma = 0;
      for (let r = 0; r < 3; r++) {
        alpha += w[3 * r + p] * w[3 * r + p];
        beta += w[3 * r + q] * w[3 * r + q];
        gamma += w[3 * r + p] * w[3 * r + q];
      }
      // columns p, q already orthogonal to working precision
      if (gamma === 0 || Math.abs(gamma) <= 1e-15 * Math.sqrt(alpha * beta)) continue;
      rotated = true;
      const zeta = (beta - alpha) / (2 * gamma);
      const t = (zeta >= 0 ? 1 : -1) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
      const c = 1 / Math.sqrt(1 + t * t);
      const s = c * t;
      rotateColumns(w, p, q, c, s);
      rotateColumns(v, p, q, c, s);
    }
    if (!rotated) break;
  }

  // singular values are the column norms; order them descending
  const norms = [0, 1, 2].map((k) => Math.hypot(w[k], w[3 + k], w[6 + k]));
  const order = [0, 1, 2].sort((i, j) => norms[j] - norms[i]);
  const s = new Float64Array(order.map((k) => norms[k]));
  const unit = new Float64Array(s);
  const u = new Float64Array(9);
  const vs = new Float64Array(9);
  for (let c = 0; c < 3; c++) {
    for (let r = 0; r < 3; r++) {
      vs[3 * r + c] = v[3 * r + order[c]];
      u[3 * r + c] = w[3 * r + order[c]];
    }
  }
  completeLeftVectors(u, unit);
  for (let k = 0; k < 3; k++) s[k] = unit[k] * (scale > 0 ? scale : 1);
  return { u, s, v: vs };
}

function rotateColumns(m: Float64Array, p: number, q: number, c: number, s: number): void {
  for (let r = 0; r < 3; r++) {
    const mp = m[3 * r + p];
    const mq = m[3 * r + q];
    m[3 * r + p] = c * mp - s * mq;
    m[3 * r + q] = s * mp + c * mq;
  }
}

/**
 * Normalises the columns of u (which hold U·diag(s)); columns of (near-)zero
 * singular value carry no direction, so they are rebuilt orthonormal to the rest.
 */
function completeLeftVectors(u: Float64Array, s: Float64Array): void {
  const tol = 1e-12 * s[0];
  if (!(s[0] > 0)) {
    u.set([1, 0, 0, 0, 1, 0, 0, 0, 1]);
    return;
  }
  scaleColumn(u, 0, 1 / s[0]);
  if (s[1] > tol) {
    scaleColumn(u, 1, 1 / s[1]);
  } else {
    // any unit vector orthogonal to u0: cross with the axis u0 is least aligned with
    const u0 = column(u, 0);
    const k = [0, 1, 2].reduce((best, i) => (Math.abs(u0[i]) < Math.abs(u0[best]) ? i : best), 0);
    const e = [0, 0, 0];
    e[k] = 1;
    setColumn(u, 1, normalise(cross(u0, e)));
  }
  if (s[2] > tol) scaleColumn(u, 2, 1 / s[2]);
  else setColumn(u, 2, cross(column(u, 0), column(u, 1)));
}

function column(m: Float64Array, c: number): number[] {
  return [m[c], m[3 + c], m[6 + c]];
}
function setColumn(m: Float64Array, c: number, x: readonly number[]): void {
  for (let r = 0; r < 3; r++) m[3 * r + c] = x[r];
}
function scaleColumn(m: Float64Array, c: number, k: number): void {
  for (let r = 0; r < 3; r++) m[3 * r + c] *= k;
}
function cross(a: readonly number[], b: readonly number[]): number[] {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
function normalise(a: number[]): number[] {
  const n = Math.hypot(a[0], a[1], a[2]);
  return a.map((x) => x / n);
}

/** Determinant of a 3×3 row-major matrix. */
export function det3(m: ArrayLike<number>): number {
  return (
    m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6])
  );
}

export interface Similarity {
  scale: number;
  /** proper rotation (det +1), row-major */
  rotation: Float64Array;
  translation: Float64Array;
}

/**
 * Least-squares similarity taking the n points of `source` onto those of
 * `target` (both n×3, flat; `srcOff`/`tgtOff` are offsets into the arrays).
 * Reflections are excluded (Umeyama's sign correction). When the source points
 * all coincide, no scale or rotation is observable: scale 0, rotation identity,
 * and every point maps to the target centroid.
 */
export function similarityAlign(
  source: ArrayLike<number>,
  target: ArrayLike<number>,
  n: number,
  srcOff = 0,
  tgtOff = 0,
): Similarity {
  const mx = [0, 0, 0];
  const my = [0, 0, 0];
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) {
      mx[k] += source[srcOff + 3 * i + k] / n;
      my[k] += target[tgtOff + 3 * i + k] / n;
    }
  }
  // covariance Σxy = (1/n) Σ (y − μy)(x − μx)ᵀ and source variance
  const cov = new Float64Array(9);
  let varX = 0;
  for (let i = 0; i < n; i++) {
    for (let r = 0; r < 3; r++) {
      const yr = target[tgtOff + 3 * i + r] - my[r];
      const xr = source[srcOff + 3 * i + r] - mx[r];
      varX += (xr * xr) / n;
      for (let c = 0; c < 3; c++) cov[3 * r + c] += (yr * (source[srcOff + 3 * i + c] - mx[c])) / n;
    }
  }
  const rotation = new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  let scale = 0;
  if (varX > 0) {
    const { u, s, v } = svd3(cov);
    const d = det3(u) * det3(v) < 0 ? -1 : 1;
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) {
        rotation[3 * r + c] = u[3 * r] * v[3 * c] + u[3 * r + 1] * v[3 * c + 1] + d * u[3 * r + 2] * v[3 * c + 2];
      }
    }
    scale = (s[0] + s[1] + d * s[2]) / varX;
  }
  const translation = new Float64Array(3);
  for (let r = 0; r < 3; r++) {
    translation[r] = my[r] - scale * (rotation[3 * r] * mx[0] + rotation[3 * r + 1] * mx[1] + rotation[3 * r + 2] * mx[2]);
  }
  return { scale, rotation, translation };
}

/** Applies y = s·R·x + t to n points of `points` (from offset `off`), into a new n×3 array. */
export function applySimilarity(t: Similarity, points: ArrayLike<number>, n: number, off = 0): Float64Array {
  const out = new Float64Array(3 * n);
  const R = t.rotation;
  for (let i = 0; i < n; i++) {
    const x = points[off + 3 * i];
    const y = points[off + 3 * i + 1];
    const z = points[off + 3 * i + 2];
    for (let r = 0; r < 3; r++) {
      out[3 * i + r] = t.scale * (R[3 * r] * x + R[3 * r + 1] * y + R[3 * r + 2] * z) + t.translation[r];
    }
  }
  return out;
}
