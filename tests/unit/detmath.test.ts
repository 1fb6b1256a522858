// Engine-independent trigonometry: close to Math.*, exact special values.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';

import { dacos, datan2, dcos, dhypot, dsin } from '../../web/src/motion/detmath';

describe('detmath', () => {
  it('agrees with Math to a few ulp on the range motions use', () => {
    fc.assert(fc.property(fc.double({ min: -50, max: 50, noNaN: true }), (x) => {
      expect(Math.abs(dsin(x) - Math.sin(x))).toBeLessThan(5e-15);
      expect(Math.abs(dcos(x) - Math.cos(x))).toBeLessThan(5e-15);
    }));
    fc.assert(fc.property(fc.double({ min: -1e3, max: 1e3, noNaN: true }), fc.double({ min: -1e3, max: 1e3, noNaN: true }), (y, x) => {
      expect(Math.abs(datan2(y, x) - Math.atan2(y, x))).toBeLessThan(2e-15);
    }));
    fc.assert(fc.property(fc.double({ min: -1, max: 1, noNaN: true }), (c) => {
      expect(Math.abs(dacos(c) - Math.acos(c))).toBeLessThan(2e-15);
    }));
  });

  it('keeps the special values and signs of atan2', () => {
    expect(datan2(0, 1)).toBe(0);
    expect(Object.is(datan2(-0, 1), -0)).toBe(true);
    expect(datan2(0, -1)).toBe(Math.PI);
    expect(datan2(-0, -1)).toBe(-Math.PI);
    expect(datan2(1, 0)).toBe(Math.PI / 2);
    expect(datan2(-1, 0)).toBe(-Math.PI / 2);
    expect(dacos(1)).toBe(0);
    expect(dacos(-1)).toBe(Math.PI);
    expect(Number.isNaN(dacos(1.5))).toBe(true);
    expect(Number.isNaN(dsin(Infinity))).toBe(true);
    expect(dhypot(3, 4)).toBe(5);
  });
});
