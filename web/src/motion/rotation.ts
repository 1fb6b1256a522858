// Rotation helpers shared by motion IO, the tracker and the view.
// Quaternions are (w, x, y, z) (MuJoCo order), unit length, Hamilton product;
// axis-angle is a 3-vector whose direction is the axis and length the angle
// (radians). Functions return new tuples; the `*At` variants read/write flat
// arrays at an offset for per-frame loops over `poses`.
import { dsin, dcos, datan2, dacos, dhypot } from './detmath';

export type Vec3 = [number, number, number];
export type Quat = [number, number, number, number];
/** Row-major 3×3 matrix. */
export type Mat3 = [number, number, number, number, number, number, number, number, number];

export const QUAT_IDENTITY: Readonly<Quat> = [1, 0, 0, 0];

export function quatMul(a: Readonly<Quat>, b: Readonly<Quat>): Quat {
  const [aw, ax, ay, az] = a;
  const [bw, bx, by, bz] = b;
  return [
    aw * bw - ax * bx - ay * by - az * bz,
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
  ];
}

export function quatConj(q: Readonly<Quat>): Quat {
  return [q[0], -q[1], -q[2], -q[3]];
}

export function quatNormalize(q: Readonly<Quat>): Quat {
  const n = dhypot(q[0], q[1], q[2], q[3]);
  if (n === 0) return [1, 0, 0, 0];
  return [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
}

export function quatRotate(q: Readonly<Quat>, v: Readonly<Vec3>): Vec3 {
  // v' = v + 2w (u×v) + 2 u×(u×v), u = vector part
  const [w, x, y, z] = q;
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

export function quatFromAxisAngle(aa: Readonly<Vec3>): Quat {
  return quatFromAxisAngleAt(aa, 0);
}

/** Quaternion of the axis-angle vector at `src[offset..offset+3]`. */
export function quatFromAxisAngleAt(src: ArrayLike<number>, offset: number): Quat {
  const x = src[offset], y = src[offset + 1], z = src[offset + 2];
  const angle = dhypot(x, y, z);
  if (angle < 1e-12) return quatNormalize([1, x / 2, y / 2, z / 2]);
  const s = dsin(angle / 2) / angle;
  return [dcos(angle / 2), x * s, y * s, z * s];
}

/** Axis-angle of q with angle in [0, π] (q and -q give the same vector). */
export function axisAngleFromQuat(q: Readonly<Quat>): Vec3 {
  let [w, x, y, z] = q;
  if (w < 0) { w = -w; x = -x; y = -y; z = -z; }
  const s = dhypot(x, y, z);
  if (s < 1e-12) return [2 * x, 2 * y, 2 * z];
  const k = (2 * datan2(s, w)) / s;
  return [x * k, y * k, z * k];
}

export function writeAxisAngleAt(q: Readonly<Quat>, dst: { [i: number]: number }, offset: number): void {
  const aa = axisAngleFromQuat(q);
  dst[offset] = aa[0]; dst[offset + 1] = aa[1]; dst[offset + 2] = aa[2];
}

/** Spherical interpolation along the shorter arc; t = 0 gives a, t = 1 gives b (up to sign). */
export function quatSlerp(a: Readonly<Quat>, b: Readonly<Quat>, t: number): Quat {
  let [bw, bx, by, bz] = b;
  let dot = a[0] * bw + a[1] * bx + a[2] * by + a[3] * bz;
  if (dot < 0) { dot = -dot; bw = -bw; bx = -bx; by = -by; bz = -bz; }
  let ka: number, kb: number;
  if (dot > 0.9999995) {
    ka = 1 - t; kb = t;            // nearly equal: lerp, then normalise
  } else {
    const theta = dacos(dot);
    const s = dsin(theta);
    ka = dsin((1 - t) * theta) / s;
    kb = dsin(t * theta) / s;
  }
  return quatNormalize([ka * a[0] + kb * bw, ka * a[1] + kb * bx, ka * a[2] + kb * by, ka * a[3] + kb * bz]);
}

/** Angle (radians, in [0, π]) of the rotation taking a to b. */
export function quatAngle(a: Readonly<Quat>, b: Readonly<Quat>): number {
  // 2·atan2(|vec(a⁻¹b)|, |w|): exact 0 for a = b and accurate near 0, where acos of the dot is not
  const d = quatMul(quatConj(a), b);
  return 2 * datan2(dhypot(d[1], d[2], d[3]), Math.abs(d[0]));
}

export function quatFromAxisAngleParts(axis: Readonly<Vec3>, angle: number): Quat {
  const n = dhypot(axis[0], axis[1], axis[2]);
  const s = dsin(angle / 2) / n;
  return [dcos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s];
}

/** Smallest rotation taking direction u onto direction v (neither need be unit). */
export function quatBetween(u: Readonly<Vec3>, v: Readonly<Vec3>): Quat {
  const nu = dhypot(u[0], u[1], u[2]);
  const nv = dhypot(v[0], v[1], v[2]);
  if (nu === 0 || nv === 0) return [1, 0, 0, 0];
  const a: Vec3 = [u[0] / nu, u[1] / nu, u[2] / nu];
  const b: Vec3 = [v[0] / nv, v[1] / nv, v[2] / nv];
  const dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const c = cross(a, b);
  if (dot < 0 && dhypot(c[0], c[1], c[2]) < 1e-9) {
    // Opposite: half turn about any axis perpendicular to a.
    const axis: Vec3 = Math.abs(a[0]) < 0.9 ? cross(a, [1, 0, 0]) : cross(a, [0, 1, 0]);
    return quatFromAxisAngleParts(axis, Math.PI);
  }
  return quatNormalize([1 + dot, c[0], c[1], c[2]]);
}

export function mat3FromQuat(q: Readonly<Quat>): Mat3 {
  const [w, x, y, z] = q;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
  ];
}

export function quatFromMat3(m: Readonly<Mat3>): Quat {
  const [m00, m01, m02, m10, m11, m12, m20, m21, m22] = m;
  const tr = m00 + m11 + m22;
  let q: Quat;
  if (tr > 0) {
    const s = Math.sqrt(tr + 1) * 2;
    q = [0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s];
  } else if (m00 > m11 && m00 > m22) {
    const s = Math.sqrt(1 + m00 - m11 - m22) * 2;
    q = [(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s];
  } else if (m11 > m22) {
    const s = Math.sqrt(1 + m11 - m00 - m22) * 2;
    q = [(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s];
  } else {
    const s = Math.sqrt(1 + m22 - m00 - m11) * 2;
    q = [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s];
  }
  return quatNormalize(q);
}

export type EulerAxis = 'x' | 'y' | 'z';

const UNIT: Record<EulerAxis, Vec3> = { x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1] };

/** Rotation of elementary rotations applied in `order` as matrices multiplied left to right
 *  (R = R_order[0] · R_order[1] · R_order[2]), the BVH channel convention; angles in radians. */
export function quatFromEuler(angles: ArrayLike<number>, order: readonly EulerAxis[]): Quat {
  let q: Quat = [1, 0, 0, 0];
  for (let i = 0; i < order.length; i++) q = quatMul(q, quatFromAxisAngleParts(UNIT[order[i]], angles[i]));
  return q;
}

/** Inverse of `quatFromEuler` for a three-axis order with distinct axes (Tait–Bryan). */
export function eulerFromQuat(q: Readonly<Quat>, order: readonly EulerAxis[]): Vec3 {
  // Write R = R_a(α) R_b(β) R_c(γ) with (a, b, c) a permutation of (x, y, z).
  const idx = { x: 0, y: 1, z: 2 };
  const i = idx[order[0]], j = idx[order[1]], k = idx[order[2]];
  const m = mat3FromQuat(q);
  const at = (r: number, c: number) => m[r * 3 + c];
  // Parity: +1 for cyclic (xyz, yzx, zxy), -1 otherwise.
  const sgn = (j - i + 3) % 3 === 1 ? 1 : -1;
  const sb = sgn * at(i, k);
  const cb = dhypot(at(i, i), at(i, j));
  const beta = datan2(sb, cb);
  let alpha: number, gamma: number;
  if (cb > 1e-7) {
    alpha = datan2(-sgn * at(j, k), at(k, k));
    gamma = datan2(-sgn * at(i, j), at(i, i));
  } else {
    // Gimbal lock: only α ± γ is defined; put it all in α.
    alpha = datan2(sgn * at(k, j), at(j, j));
    gamma = 0;
  }
  return [alpha, beta, gamma];
}

export function cross(a: Readonly<Vec3>, b: Readonly<Vec3>): Vec3 {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

export function dot(a: Readonly<Vec3>, b: Readonly<Vec3>): number {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

export function sub(a: Readonly<Vec3>, b: Readonly<Vec3>): Vec3 {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

export function norm(a: Readonly<Vec3>): number {
  return dhypot(a[0], a[1], a[2]);
}

/**
 * Rotation R minimising Σ w_i |R·u_i − v_i|² (Horn's quaternion method,
 * eigenvector of the 4×4 key matrix by Jacobi sweeps). Used to fit a joint
 * with several child bones. Falls back to identity when the problem is empty.
 */
export function fitRotation(u: readonly Vec3[], v: readonly Vec3[], w?: readonly number[]): Quat {
  let sxx = 0, sxy = 0, sxz = 0, syx = 0, syy = 0, syz = 0, szx = 0, szy = 0, szz = 0;
  for (let i = 0; i < u.length; i++) {
    const k = w ? w[i] : 1;
    const a = u[i], b = v[i];
    sxx += k * a[0] * b[0]; sxy += k * a[0] * b[1]; sxz += k * a[0] * b[2];
    syx += k * a[1] * b[0]; syy += k * a[1] * b[1]; syz += k * a[1] * b[2];
    szx += k * a[2] * b[0]; szy += k * a[2] * b[1]; szz += k * a[2] * b[2];
  }
  const n = [
    [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
    [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
    [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
    [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
  ];
  const vecs = symmetricEigen4(n);
  let best = 0;
  for (let i = 1; i < 4; i++) if (vecs.values[i] > vecs.values[best]) best = i;
  const q: Quat = [vecs.vectors[0][best], vecs.vectors[1][best], vecs.vectors[2][best], vecs.vectors[3][best]];
  return quatNormalize(q);
}

/** Eigen-decomposition of a symmetric 4×4 matrix by cyclic Jacobi rotations (columns of `vectors`). */
function symmetricEigen4(input: number[][]): { values: number[]; vectors: number[][] } {
  const a = input.map((r) => r.slice());
  const v = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
  for (let sweep = 0; sweep < 50; sweep++) {
    let off = 0;
    for (let p = 0; p < 4; p++) for (let q = p + 1; q < 4; q++) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (let p = 0; p < 4; p++) {
      for (let q = p + 1; q < 4; q++) {
        if (Math.abs(a[p][q]) < 1e-300) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let k = 0; k < 4; k++) {
          const akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq; a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < 4; k++) {
          const apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk; a[q][k] = s * apk + c * aqk;
        }
        for (let k = 0; k < 4; k++) {
          const vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq; v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  return { values: [a[0][0], a[1][1], a[2][2], a[3][3]], vectors: v };
}
