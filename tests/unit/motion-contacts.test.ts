// Contacts kept through retargeting: on rigs whose legs are not SMPL's
// length (after the body scale), copying rotations lets planted feet slide;
// with `contacts` the root follows the planted feet and the sliding drops,
// measured on the source's own contact frames; poses and heights stay.
import { describe, expect, it } from 'vitest';

import { parseBvh } from '../../web/src/motion/bvh';
import { bvhTargetPositions, planRetarget, retargetBvh } from '../../web/src/motion/bvh-retarget';
import { contactOffsets, contactSliding, jointContacts } from '../../web/src/motion/contacts';
import { fkAll } from '../../web/src/motion/fk';
import { plausibilityReport } from '../../web/src/metrics/index';
import { norm, sub } from '../../web/src/motion/rotation';
import { SMPL_REST, smplIndex } from '../../web/src/motion/skeleton';
import { cachedBvh } from './motion-fixtures';

/** Penetration, floating (on the frames `contact` marks) and skating of joint positions, on their own floor (lowest foot joint). */
function footFigures(joints: Float64Array, frames: number, fps: number, contact: Uint8Array): string {
  const p = joints.slice();
  let lo = Infinity;
  for (let t = 0; t < frames; t++) for (const j of [7, 8, 10, 11]) lo = Math.min(lo, p[72 * t + 3 * j + 2]);
  for (let i = 2; i < p.length; i += 3) p[i] -= lo;
  const r = plausibilityReport({ fps, frames, joints: p }, { contact });
  return `penetration ${r.penetration.meanMm.toFixed(1)} mm, floating ${r.floating.meanMm!.toFixed(1)} mm, skating ${r.footSkating!.ratio.toFixed(3)}`;
}

/** Source leg length (hip → knee → ankle, at SMPL scale) over SMPL's. */
function legRatio(file: string): number {
  const bvh = parseBvh(cachedBvh(file), file);
  const plan = planRetarget(bvh);
  const p = bvhTargetPositions(bvh, plan, 0);
  const at = (n: string) => { const k = smplIndex(n); return [p[3 * k], p[3 * k + 1], p[3 * k + 2]] as [number, number, number]; };
  const src = norm(sub(at('left_knee'), at('left_hip'))) + norm(sub(at('left_ankle'), at('left_knee')));
  const smpl = norm(sub(SMPL_REST[smplIndex('left_knee')], SMPL_REST[smplIndex('left_hip')])) + norm(sub(SMPL_REST[smplIndex('left_ankle')], SMPL_REST[smplIndex('left_knee')]));
  return src / smpl;
}

describe('contact-preserving retargeting', () => {
  for (const f of ['01_01.bvh', '01_03.bvh', 'Boxing_Toes.bvh']) {
    it(`${f}: planted feet slide less than with plain rotation copying; poses and heights unchanged`, () => {
      const bvh = parseBvh(cachedBvh(f), f);
      const plain = retargetBvh(bvh);
      const kept = retargetBvh(bvh, { contacts: true });
      const c = kept.meta.retarget!.contacts!;
      console.log(`${f}: legs ${legRatio(f).toFixed(3)} × SMPL's; planted in ${c.frames}/${kept.frames} frames; ` +
        `sliding ${c.slidingSourceMmPerS!.toFixed(1)} mm/s source, ${c.slidingCopiedMmPerS!.toFixed(1)} copied, ${c.slidingKeptMmPerS!.toFixed(1)} kept`);
      expect(c.frames).toBeGreaterThan(kept.frames * 0.4);
      expect(c.slidingKeptMmPerS!).toBeLessThan(0.6 * c.slidingCopiedMmPerS!);
      expect(kept.poses).toEqual(plain.poses);
      for (let t = 0; t < kept.frames; t++) expect(kept.trans[3 * t + 2]).toBe(plain.trans[3 * t + 2]);
      expect(plain.meta.retarget!.contacts).toBeUndefined();
      // the same figures the metrics give any motion: heights are untouched, so floating and penetration stay
      const plan = planRetarget(bvh);
      const source = new Float64Array(kept.frames * 72);
      for (let t = 0; t < kept.frames; t++) source.set(bvhTargetPositions(bvh, plan, t), 72 * t);
      const flags = jointContacts(source, kept.frames, kept.fps);
      const any = Uint8Array.from({ length: kept.frames }, (_, t) => (flags.subarray(4 * t, 4 * t + 4).some(Boolean) ? 1 : 0));
      for (let i = 0; i < source.length; i++) if (Number.isNaN(source[i])) source[i] = source[i % 3]; // unmapped joints: at the pelvis
      console.log(`  source ${footFigures(source, kept.frames, kept.fps, any)}\n  copied ${footFigures(fkAll(plain), plain.frames, plain.fps, any)}\n  kept   ${footFigures(fkAll(kept), kept.frames, kept.fps, any)}`);
    });
  }

  it('a foot planted on a moving body is held: the offset cancels the drift, without a step where contacts change', () => {
    // one joint (left ankle) planted for frames 0-9 while the copied body drifts +x 1 cm a frame; then lifts; the right ankle lands at 15
    const frames = 30, pos = new Float64Array(frames * 72), flags = new Uint8Array(frames * 4);
    for (let t = 0; t < frames; t++) {
      for (let j = 0; j < 24; j++) pos[72 * t + 3 * j] = 0.01 * t;
      if (t < 10) flags[4 * t] = 1;
      if (t >= 15) flags[4 * t + 1] = 1;
    }
    const o = contactOffsets(pos, frames, flags);
    for (let t = 0; t < 10; t++) expect(o[2 * t] + 0.01 * t).toBeCloseTo(0, 12); // held at x = 0
    for (let t = 10; t < 15; t++) expect(o[2 * t]).toBeCloseTo(-0.09, 12);     // swing: the last offset
    // lands where the corrected body has it (0.15 − 0.09): no step at 15, held there after
    for (let t = 15; t < frames; t++) expect(o[2 * t] + 0.01 * t).toBeCloseTo(0.06, 12);
    const kept = pos.slice();
    for (let t = 0; t < frames; t++) for (let j = 0; j < 24; j++) kept[72 * t + 3 * j] += o[2 * t];
    expect(contactSliding(kept, frames, 30, flags)).toBeCloseTo(0, 12);
    expect(contactSliding(pos, frames, 30, flags)).toBeCloseTo(0.3, 12);
    // contacts are found on still, low joints only
    const still = jointContacts(kept, frames, 30);
    expect(still[0]).toBe(1);
  });
});
