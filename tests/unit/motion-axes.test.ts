// Up axis, units and facing of a BVH from what its animation does: the same
// real motion played on rigs whose rest pose lies along each of the six axis
// directions reads the same; the rest-pose rule (links made before) does
// not; a motion with no clear up says which option to pass.
import { describe, expect, it } from 'vitest';

import { parseBvh } from '../../web/src/motion/bvh';
import { readBvh, retargetBvh } from '../../web/src/motion/bvh-retarget';
import { demoMotion } from '../../web/src/motion/demo';
import { MotionFormatError } from '../../web/src/motion/errors';
import { fkAll } from '../../web/src/motion/fk';
import { plausibilityWarnings } from '../../web/src/motion/plausibility';
import { alignGround, normalizeFacing, trim } from '../../web/src/motion/process';
import { quatBetween, quatFromAxisAngleParts, type Quat, type Vec3 } from '../../web/src/motion/rotation';
import type { Axis } from '../../web/src/motion/types';
import { cachedBvh, maxAbsDiff } from './motion-fixtures';
import { rigBvh, rotateRest } from './motion-rigs';

const motion = trim(demoMotion(cachedBvh('Boxing_Toes.bvh')), 0, 90);
const REST_ALONG: Record<Axis, Vec3> = {
  x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1], '-x': [-1, 0, 0], '-y': [0, -1, 0], '-z': [0, 0, -1],
};
/** Rest pose upright along +y turned to lie along `a` (−y: upside down, turned about z). */
const restTo = (a: Axis): Quat => (a === '-y' ? quatFromAxisAngleParts([0, 0, 1], Math.PI) : quatBetween([0, 1, 0], REST_ALONG[a]));
/** Joint positions on the floor, facing −y, from the first pelvis: what must not depend on the rig's rest or the file's axes. */
function canonical(m: ReturnType<typeof readBvh>): Float64Array {
  const p = fkAll(normalizeFacing(alignGround(m)));
  const [x0, y0] = [p[0], p[1]];
  for (let i = 0; i < p.length; i += 3) { p[i] -= x0; p[i + 1] -= y0; }
  return p;
}

describe('up axis from the motion', () => {
  const upright = canonical(readBvh(rigBvh(motion, restTo('y')), 'upright.bvh'));

  for (const along of Object.keys(REST_ALONG) as Axis[]) {
    it(`a y-up file whose rest pose lies along ${along} reads as y-up, in cm, the same joints`, () => {
      const m = readBvh(rigBvh(motion, restTo(along)), `rest-${along}.bvh`);
      const r = m.meta.retarget!;
      expect(r.upAxis).toBe('y');
      expect(r.upReason).toMatch(/^the head is above the feet in (9\d|100) % of frames$/);
      expect(r.units).toBe('cm');
      expect(maxAbsDiff(canonical(m), upright)).toBeLessThan(1e-5);
      // The rest-pose rule (what links without an up axis were read with) takes the rest's direction;
      // the plausibility check at load then names the fix.
      const old = readBvh(rigBvh(motion, restTo(along)), 'r.bvh', { upRule: 'rest' });
      expect(old.meta.retarget!.upAxis).toBe(along);
      const warnings = plausibilityWarnings(old);
      if (along !== 'y') {
        console.log(`rest along ${along}, read by the rest-pose rule: ${warnings.join(' | ')}`);
        expect(warnings.join('\n')).toMatch(/--bvh-up/);
      } else expect(warnings).toEqual([]);
      expect(plausibilityWarnings(m)).toEqual([]);
    });
  }

  it('a z-up file (rest along −x) reads as z-up', () => {
    const zUp = quatFromAxisAngleParts([1, 0, 0], Math.PI / 2);
    const m = readBvh(rigBvh(motion, restTo('-x'), zUp), 'zup.bvh');
    expect(m.meta.retarget!.upAxis).toBe('z');
    expect(maxAbsDiff(canonical(m), upright)).toBeLessThan(1e-5);
  });

  it('a rig named as common public datasets name theirs (Hips, LeftUpLeg, LeftToe, …), rest along +x, cm: y-up, cm, every body joint mapped', () => {
    const names: Record<string, string> = {
      pelvis: 'Hips', spine1: 'Spine', spine2: 'Spine1', spine3: 'Spine2', neck: 'Neck', head: 'Head',
      ...Object.fromEntries((['left', 'right'] as const).flatMap((side) => {
        const S = side === 'left' ? 'Left' : 'Right';
        return [['hip', 'UpLeg'], ['knee', 'Leg'], ['ankle', 'Foot'], ['foot', 'Toe'], ['collar', 'Shoulder'], ['shoulder', 'Arm'],
          ['elbow', 'ForeArm'], ['wrist', 'Hand'], ['hand', 'HandEnd']].map(([a, b]) => [`${side}_${a}`, `${S}${b}`]);
      })),
    };
    const text = rigBvh(motion, restTo('x')).replace(/(ROOT|JOINT) (\w+)/g, (_, kw, n) => `${kw} ${names[n]}`);
    const m = readBvh(text, 'dataset.bvh');
    expect(m.meta.retarget).toMatchObject({ upAxis: 'y', units: 'cm' });
    expect(m.meta.retarget!.unmapped).toEqual([]);
    expect(maxAbsDiff(canonical(m), upright)).toBeLessThan(1e-5);
  });

  it('a given up axis is taken as given', () => {
    const m = readBvh(rigBvh(motion, restTo('x')), 'x.bvh', { upAxis: 'y', units: 'cm' });
    expect(m.meta.retarget).toMatchObject({ upAxis: 'y', upReason: 'given', units: 'cm', unitsReason: 'given' });
  });

  it('a body leaning 45° between two axes in every frame cannot be decided: the error names --bvh-up', () => {
    const tilted = rigBvh(motion, restTo('y'), quatFromAxisAngleParts([0, 0, 1], Math.PI / 4));
    let err: unknown;
    try { readBvh(tilted, 'tilted.bvh'); } catch (e) { err = e; }
    expect(err).toBeInstanceOf(MotionFormatError);
    expect((err as Error).message).toMatch(/^tilted\.bvh: up axis: expected .*--bvh-up x\|y\|z\|-x\|-y\|-z/);
    // told the axis, it reads
    expect(readBvh(tilted, 'tilted.bvh', { upAxis: 'y' }).frames).toBe(motion.frames);
  });

  it('a clip spent lying on the floor (Boxing_Toes 24.5-27.5 s): the floor decides the line, the rest pose the side', () => {
    const bvh = parseBvh(cachedBvh('Boxing_Toes.bvh'), 'lying.bvh');
    const cpf = bvh.channelsPerFrame;
    const lying = { ...bvh, frames: 300, data: bvh.data.slice(2450 * cpf, 2750 * cpf) };
    const r = retargetBvh(lying).meta.retarget!;
    console.log(`lying: up ${r.upAxis}: ${r.upReason}`);
    expect(r.upAxis).toBe('y');
    expect(r.upReason).toMatch(/^the head and feet do not tell; the lowest point stays on a floor along the y line .*the side from the rest pose/);
    // with the rest-pose rule it reads the same; the lying clip and the standing one agree
    expect(retargetBvh(lying, { upRule: 'rest' }).meta.retarget!.upAxis).toBe('y');
  });

  for (const f of ['01_01.bvh', 'Boxing_Toes.bvh']) {
    it(`${f} with its rest pose turned to lie along each axis (same world motion, first 400 frames): read the same`, () => {
      const bvh = parseBvh(cachedBvh(f), f);
      const same = canonical(retargetBvh(rotateRest(bvh, [1, 0, 0, 0], 400)));
      for (const along of Object.keys(REST_ALONG) as Axis[]) {
        const turned = rotateRest(bvh, restTo(along), 400);
        const m = retargetBvh(turned);
        expect(m.meta.retarget!.upAxis).toBe('y');
        expect(retargetBvh(turned, { upRule: 'rest' }).meta.retarget!.upAxis).toBe(along); // the rule before: misread
        expect(m.meta.retarget!.units).toBe(f.startsWith('01') ? 'cmu' : 'cm');
        expect(maxAbsDiff(canonical(m), same)).toBeLessThan(1e-6);
      }
    });
  }

  it('the three real rigs keep their up axis and units', () => {
    for (const [f, units] of [['01_01.bvh', 'cmu'], ['01_03.bvh', 'cmu'], ['Boxing_Toes.bvh', 'cm']] as const) {
      const r = readBvh(cachedBvh(f), f).meta.retarget!;
      console.log(`${f}: up ${r.upAxis}: ${r.upReason}; units ${r.units}: ${r.unitsReason}`);
      expect(r).toMatchObject({ upAxis: 'y', units });
    }
  });
});
