// The shared link's reading of a BVH clip: up axis, units and calibration
// frames survive a round trip; a link without them reads the file as links
// made before these keys did (rest-pose up axis, calibration kept); bad
// values are errors naming the key.
import { describe, expect, it } from 'vitest';

import { readMotion } from '../../web/src/motion/index';
import { linkReadOptions } from '../../web/src/ui/motion-input';
import { decodeShare, encodeShare, type ShareState } from '../../web/src/ui/share-link';
import { cachedBvh, maxAbsDiff } from './motion-fixtures';

/** 01_01.bvh's first 30 frames (its T-pose frame first): small enough for a link. */
function head(frames: number): Uint8Array {
  const [hierarchy, motion] = cachedBvh('01_01.bvh').split(/^MOTION\s*$/m);
  const lines = motion.trim().split('\n');
  return new TextEncoder().encode(`${hierarchy}MOTION\nFrames: ${frames}\n${lines[1]}\n${lines.slice(2, 2 + frames).join('\n')}\n`);
}
const bytes = head(30);
const settings = decodeShare('#v=1&src=demo&samples=32&saved=4&seed=3&frames=0:9', false)!.settings;
const clip: ShareState = { source: { kind: 'clip', name: 'take.bvh', bytes }, settings, run: false };

describe('share link reading keys', () => {
  it('carries up, units and calibration and restores them', () => {
    const text = encodeShare({ ...clip, read: { up: '-z', units: 'cmu', calibration: 'trim', contacts: true } });
    expect(text).toMatch(/up=-z&units=cmu&calibration=trim&contacts=1/);
    expect(decodeShare(text, false)).toEqual({ ...clip, read: { up: '-z', units: 'cmu', calibration: 'trim', contacts: true } });
    expect(linkReadOptions({ contacts: true }).bvh!.contacts).toBe(true);
    expect(linkReadOptions({}).bvh!.contacts).toBeUndefined();
  });

  it('a link without them reads the file as before: the rest-pose rule, the T-pose frame kept', () => {
    const old = decodeShare(encodeShare(clip), false)!;
    expect(old.read).toBeUndefined();
    const o = linkReadOptions(old.read);
    expect(o).toEqual({ bvh: { upRule: 'rest' }, keepCalibration: true });
    const m = readMotion(bytes, 'take.bvh', o);
    expect(m.frames).toBe(30);
    expect(m.meta.retarget!.upReason).toMatch(/rest pose/);
    // a new link writes what was read, and reads the same motion
    const again = readMotion(bytes, 'take.bvh', linkReadOptions({ up: 'y', units: 'cmu', calibration: 'keep' }));
    expect(maxAbsDiff(again.poses, m.poses)).toBe(0);
    const trimmed = readMotion(bytes, 'take.bvh', linkReadOptions({ up: 'y', units: 'cmu', calibration: 'trim' }));
    expect(trimmed.frames).toBe(29);
  });

  it('bad values, or reading keys on the demo, are errors naming the key', () => {
    const base = encodeShare(clip);
    expect(() => decodeShare(`${base}&up=north`, false)).toThrow(/^shared link: up: one of x, y, z, -x, -y, -z expected, got 'north'$/);
    expect(() => decodeShare(`${base}&units=toString`, false)).toThrow(/^shared link: units: one of m, cm/);
    expect(() => decodeShare(`${base}&calibration=drop`, false)).toThrow(/^shared link: calibration: 'trim' or 'keep' expected/);
    expect(() => decodeShare(`${base}&contacts=yes`, false)).toThrow(/^shared link: contacts: 0 or 1 expected, got 'yes'$/);
    expect(() => decodeShare('#v=1&src=demo&samples=32&saved=4&seed=3&frames=0:9&up=y', false)).toThrow(/^shared link: up: applies to a clip/);
  });
});
