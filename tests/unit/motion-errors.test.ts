// Bad input: each case gives a MotionFormatError naming the file and the
// field, quickly; random corruptions of real files never crash or hang.
import { zipSync } from 'fflate';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';

import { MotionFormatError } from '../../web/src/motion/errors';
import { readMotion, writeMotion } from '../../web/src/motion/index';
import { writeNpy } from '../../web/src/motion/npy';
import { cachedBvh, randomMotion } from './motion-fixtures';

const enc = (s: string) => new TextEncoder().encode(s);

function expectFormatError(fn: () => unknown, file: string, field: RegExp): MotionFormatError {
  const t0 = performance.now();
  let err: unknown;
  try { fn(); } catch (e) { err = e; }
  expect(performance.now() - t0).toBeLessThan(2000);
  expect(err).toBeInstanceOf(MotionFormatError);
  const e = err as MotionFormatError;
  expect(e.file).toBe(file);
  expect(e.field).toMatch(field);
  expect(e.message).toContain(file);
  return e;
}

const goodNpz = writeMotion(randomMotion(10, 1), 'npz');
const smallBvh = writeMotion(randomMotion(6, 2), 'bvh');
const bvhText = new TextDecoder().decode(smallBvh);

describe('bad input gives a typed error naming file and field', () => {
  it('truncated zip', () => {
    expectFormatError(() => readMotion(goodNpz.subarray(0, goodNpz.length - 40), 'cut.npz'), 'cut.npz', /^zip$/);
    expectFormatError(() => readMotion(goodNpz.subarray(0, 100), 'cut.npz'), 'cut.npz', /^zip$/);
  });

  it('wrong array shape', () => {
    const bytes = zipSync({
      'poses.npy': writeNpy([4, 70], new Float64Array(280)), 'trans.npy': writeNpy([4, 3], new Float64Array(12)),
      'mocap_framerate.npy': writeNpy([], [30]),
    });
    expectFormatError(() => readMotion(bytes, 'shape.npz'), 'shape.npz', /^poses$/);
    const trans = zipSync({
      'poses.npy': writeNpy([4, 72], new Float64Array(288)), 'trans.npy': writeNpy([5, 3], new Float64Array(15)),
      'mocap_framerate.npy': writeNpy([], [30]),
    });
    expect(expectFormatError(() => readMotion(trans, 'trans.npz'), 'trans.npz', /^trans$/).expected).toBe('shape (4, 3)');
  });

  it('NaN / Inf values', () => {
    const p = new Float64Array(288); p[100] = NaN;
    const bytes = zipSync({ 'poses.npy': writeNpy([4, 72], p), 'trans.npy': writeNpy([4, 3], new Float64Array(12)), 'mocap_framerate.npy': writeNpy([], [30]) });
    expectFormatError(() => readMotion(bytes, 'nan.npz'), 'nan.npz', /^poses$/);
    const t = new Float64Array(12); t[5] = Infinity;
    const bytes2 = zipSync({ 'poses.npy': writeNpy([4, 72], new Float64Array(288)), 'trans.npy': writeNpy([4, 3], t), 'mocap_framerate.npy': writeNpy([], [30]) });
    expectFormatError(() => readMotion(bytes2, 'inf.npz'), 'inf.npz', /^trans$/);
    const lines = bvhText.split('\n');
    const at = lines.findIndex((l) => l.startsWith('Frame Time')) + 2;
    lines[at] = lines[at].replace(/\S+/, 'nan');
    expectFormatError(() => readMotion(enc(lines.join('\n')), 'nan.bvh'), 'nan.bvh', /^frame 1 \(line \d+\) channel 0$/);
    const json = JSON.parse(new TextDecoder().decode(writeMotion(randomMotion(3, 1), 'json')));
    json.poses[2][7] = '1e999';
    expectFormatError(() => readMotion(enc(JSON.stringify(json)), 'nan.json'), 'nan.json', /^poses\[2\]\[7\]$/);
  });

  it('a BVH without a MOTION section', () => {
    const cut = bvhText.slice(0, bvhText.indexOf('MOTION'));
    expectFormatError(() => readMotion(enc(cut), 'nomotion.bvh'), 'nomotion.bvh', /^MOTION$/);
  });

  it('a channel count that does not match', () => {
    const lines = bvhText.split('\n');
    const at = lines.findIndex((l) => l.startsWith('Frame Time')) + 3;
    lines[at] = lines[at].split(' ').slice(0, -1).join(' ');
    const e = expectFormatError(() => readMotion(enc(lines.join('\n')), 'chan.bvh'), 'chan.bvh', /^frame 2 \(line \d+\)$/);
    expect(e.expected).toMatch(/^75 values/);
    const bad = bvhText.replace('CHANNELS 3 Zrotation Yrotation Xrotation', 'CHANNELS 4 Zrotation Yrotation Xrotation');
    expectFormatError(() => readMotion(enc(bad), 'chan2.bvh'), 'chan2.bvh', /CHANNELS/);
  });

  it('a 2 GB claimed frame count errors at once, without allocating', () => {
    const huge = bvhText.replace(/Frames: \d+/, 'Frames: 2147483647');
    const e = expectFormatError(() => readMotion(enc(huge), 'huge.bvh'), 'huge.bvh', /^Frames$/);
    expect(e.message).toMatch(/2147483647/);
    const real = cachedBvh('01_01.bvh').replace(/Frames: \d+/, 'Frames: 536870912');
    expectFormatError(() => readMotion(enc(real), 'huge2.bvh'), 'huge2.bvh', /^Frames$/);
  });

  it('a JSON of the wrong version', () => {
    const json = JSON.parse(new TextDecoder().decode(writeMotion(randomMotion(3, 1), 'json')));
    json.version = 2;
    const e = expectFormatError(() => readMotion(enc(JSON.stringify(json)), 'v2.json'), 'v2.json', /^version$/);
    expect(e.expected).toBe('1');
    expectFormatError(() => readMotion(enc('{"format":"mocon-motion"'), 'broken.json'), 'broken.json', /^json$/);
  });

  it('missing frame rate, unknown extension', () => {
    const bytes = zipSync({ 'poses.npy': writeNpy([4, 72], new Float64Array(288)), 'trans.npy': writeNpy([4, 3], new Float64Array(12)) });
    expectFormatError(() => readMotion(bytes, 'norate.npz'), 'norate.npz', /^mocap_framerate$/);
    expectFormatError(() => readMotion(bytes, 'motion.fbx'), 'motion.fbx', /file name/);
  });
});

describe('random corruptions of real files', () => {
  const boxing = enc(cachedBvh('Boxing_Toes.bvh').slice(0, 40_000).replace(/Frames: \d+/, 'Frames: 100'));
  const real = [
    { name: 'Boxing_Toes.bvh', bytes: boxing },
    { name: 'motion.npz', bytes: goodNpz },
    { name: 'motion.json', bytes: writeMotion(randomMotion(5, 3), 'json') },
  ];
  // A corruption: overwrite bytes, delete a span, duplicate a span, or truncate.
  const corruption = fc.oneof(
    fc.record({ kind: fc.constant('set' as const), at: fc.nat(), values: fc.uint8Array({ minLength: 1, maxLength: 8 }) }),
    fc.record({ kind: fc.constant('cut' as const), at: fc.nat(), len: fc.integer({ min: 1, max: 400 }) }),
    fc.record({ kind: fc.constant('dup' as const), at: fc.nat(), len: fc.integer({ min: 1, max: 400 }) }),
    fc.record({ kind: fc.constant('end' as const), at: fc.nat() }),
  );
  type Corruption = { kind: 'set' | 'cut' | 'dup' | 'end'; at: number; values?: Uint8Array; len?: number };
  const apply = (src: Uint8Array, cs: Corruption[]) => {
    let b = src.slice();
    for (const c of cs) {
      const at = c.at % Math.max(1, b.length);
      if (c.kind === 'set') b.set(c.values!.subarray(0, b.length - at), at);
      else if (c.kind === 'cut') b = new Uint8Array([...b.subarray(0, at), ...b.subarray(at + c.len!)]);
      else if (c.kind === 'dup') b = new Uint8Array([...b.subarray(0, at + c.len!), ...b.subarray(at)]);
      else b = b.subarray(0, at);
    }
    return b;
  };

  for (const { name, bytes } of real) {
    it(`${name}: reads or throws MotionFormatError, within bounded time`, () => {
      fc.assert(fc.property(fc.array(corruption, { minLength: 1, maxLength: 4 }), (cs) => {
        const b = apply(bytes, cs);
        const t0 = performance.now();
        try {
          const m = readMotion(b, name);
          expect(m.poses.every(Number.isFinite)).toBe(true);
          expect(m.poses.length).toBe(m.frames * 72);
        } catch (e) {
          if (!(e instanceof MotionFormatError)) throw e;
          expect(e.file).toBe(name);
          expect(e.field.length).toBeGreaterThan(0);
        }
        expect(performance.now() - t0).toBeLessThan(2000);
      }), { numRuns: 150 });
    });
  }
});
