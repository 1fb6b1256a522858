// Rotation helpers: conversions are inverse to each other, slerp is the
// geodesic, the rotation fit recovers a known rotation.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';

import {
  axisAngleFromQuat, eulerFromQuat, fitRotation, quatAngle, quatBetween, quatFromAxisAngle, quatFromEuler,
  quatFromMat3, mat3FromQuat, quatMul, quatNormalize, quatRotate, quatSlerp, type EulerAxis, type Quat, type Vec3,
} from '../../web/src/motion/rotation';

const angle = fc.double({ min: -Math.PI, max: Math.PI, noNaN: true });
const vec = fc.tuple(angle, angle, angle) as fc.Arbitrary<Vec3>;
const quat = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }),
  fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
  .filter((q) => Math.hypot(...q) > 0.1).map((q) => quatNormalize(q as Quat));
const coord = fc.integer({ min: -1000, max: 1000 }).map((i) => i / 500);
const dir = fc.tuple(coord, coord, coord) as fc.Arbitrary<Vec3>;
const ORDERS: EulerAxis[][] = [['x', 'y', 'z'], ['x', 'z', 'y'], ['y', 'x', 'z'], ['y', 'z', 'x'], ['z', 'x', 'y'], ['z', 'y', 'x']];

describe('rotation helpers', () => {
  it('axis-angle → quaternion → axis-angle is the identity (angles < π)', () => {
    fc.assert(fc.property(vec, (v) => {
      fc.pre(Math.hypot(...v) < Math.PI - 1e-6);
      const back = axisAngleFromQuat(quatFromAxisAngle(v));
      expect(Math.max(...back.map((x, i) => Math.abs(x - v[i])))).toBeLessThan(1e-9);
    }));
  });

  it('rotates like the matrix, and matrix ↔ quaternion round-trips', () => {
    fc.assert(fc.property(quat, vec, (q, v) => {
      const m = mat3FromQuat(q);
      const mv = [0, 1, 2].map((r) => m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2]);
      const qv = quatRotate(q, v);
      expect(Math.max(...qv.map((x, i) => Math.abs(x - mv[i])))).toBeLessThan(1e-9);
      expect(quatAngle(quatFromMat3(m), q)).toBeLessThan(1e-6);
    }));
  });

  it('Euler angles in every BVH channel order round-trip, gimbal lock included', () => {
    for (const order of ORDERS) {
      fc.assert(fc.property(quat, (q) => {
        expect(quatAngle(quatFromEuler(eulerFromQuat(q, order), order), q)).toBeLessThan(1e-6);
      }), { numRuns: 200 });
      const locked = quatFromEuler([0.3, Math.PI / 2, -0.4], order);
      expect(quatAngle(quatFromEuler(eulerFromQuat(locked, order), order), locked)).toBeLessThan(1e-6);
    }
    // R = R_z(90°) · R_x(90°): x first maps y to z, then z stays; the order matters.
    const q = quatFromEuler([Math.PI / 2, Math.PI / 2], ['z', 'x']);
    const v = quatRotate(q, [0, 1, 0]);
    expect(v.map((x) => Math.round(x * 1e9) / 1e9 + 0)).toEqual([0, 0, 1]);
  });

  it('slerp: endpoints, constant speed along the geodesic, shorter arc', () => {
    fc.assert(fc.property(quat, quat, fc.double({ min: 0, max: 1, noNaN: true }), (a, b, t) => {
      const total = quatAngle(a, b);
      const s = quatSlerp(a, b, t);
      expect(Math.abs(quatAngle(a, s) - t * total)).toBeLessThan(1e-6);
      expect(Math.abs(quatAngle(s, b) - (1 - t) * total)).toBeLessThan(1e-6);
    }));
    const a: Quat = [1, 0, 0, 0];
    expect(quatAngle(quatSlerp(a, [-1, 0, 0, 0], 0.5), a)).toBeLessThan(1e-12);
  });

  it('quatBetween takes u onto v, opposite vectors included', () => {
    fc.assert(fc.property(vec, vec, (u, v) => {
      fc.pre(Math.hypot(...u) > 1e-3 && Math.hypot(...v) > 1e-3);
      const r = quatRotate(quatBetween(u, v), u);
      const k = Math.hypot(...u) / Math.hypot(...v);
      expect(Math.max(...r.map((x, i) => Math.abs(x - v[i] * k)))).toBeLessThan(1e-7);
    }));
    const r = quatRotate(quatBetween([0, 1, 0], [0, -1, 0]), [0, 1, 0]);
    expect(r[1]).toBeCloseTo(-1, 12);
  });

  it('fitRotation recovers a rotation from rotated directions, also with noise', () => {
    fc.assert(fc.property(quat, fc.array(dir, { minLength: 2, maxLength: 6 }), (q, us) => {
      fc.pre(us.every((u) => Math.hypot(...u) > 0.1));
      // Two directions that are not parallel pin the rotation down.
      const u0 = us[0];
      const spread = us.some((u) => Math.hypot(u[1] * u0[2] - u[2] * u0[1], u[2] * u0[0] - u[0] * u0[2], u[0] * u0[1] - u[1] * u0[0]) / (Math.hypot(...u) * Math.hypot(...u0)) > 0.1);
      fc.pre(spread);
      const vs = us.map((u) => quatRotate(q, u));
      expect(quatAngle(fitRotation(us, vs), q)).toBeLessThan(1e-6);
    }));
    const q = quatFromAxisAngle([0.3, -1.1, 0.4]);
    const us: Vec3[] = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]];
    const vs = us.map((u, i) => quatRotate(q, u).map((x, k) => x + 1e-3 * Math.sin(7 * i + k)) as Vec3);
    expect(quatAngle(fitRotation(us, vs), q)).toBeLessThan(5e-3);
    expect(quatAngle(quatMul(q, [1, 0, 0, 0]), q)).toBeLessThan(1e-15); // zero up to rounding
  });
});
