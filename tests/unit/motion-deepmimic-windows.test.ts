// The suite's DeepMimic windows read as a person on a floor (scripts/eval-suite.ts):
// y-up read right, pelvis at standing height, feet at the floor, knees
// bending the right way, planted feet still in the input. Prints, per window
// (and 01_03-walk, a BVH window, beside them), the figures docs/motion.md lists.
import { describe, expect, it } from 'vitest';

import { SUITE_WINDOWS, windowMotion } from '../../scripts/eval-suite';
import { plausibilityReport } from '../../web/src/metrics/index';
import { contactSliding, jointContacts } from '../../web/src/motion/contacts';
import { fkAll } from '../../web/src/motion/fk';
import { plausibilityWarnings } from '../../web/src/motion/plausibility';
import { heading } from '../../web/src/motion/process';
import { quatFromAxisAngleAt } from '../../web/src/motion/rotation';
import { smplIndex } from '../../web/src/motion/skeleton';
import type { ReferenceMotion } from '../../web/src/motion/types';

const FEET = ['left_ankle', 'right_ankle', 'left_foot', 'right_foot'].map(smplIndex);
const KNEES = ['left_knee', 'right_knee'].map(smplIndex);
const noCom = () => [0, 0, 0] as [number, number, number]; // only the lift leg balances a body

interface Figures { pelvis: [number, number]; foot: number; knee: [number, number]; slidingMmPerS: number | null; skating: number; headingDeg: number; warnings: string[] }

function figures(m: ReferenceMotion): Figures {
  const pos = fkAll(m);
  let plo = Infinity, phi = -Infinity, foot = Infinity, klo = Infinity, khi = -Infinity;
  for (let t = 0; t < m.frames; t++) {
    const z = pos[72 * t + 2];
    plo = Math.min(plo, z); phi = Math.max(phi, z);
    for (const j of FEET) foot = Math.min(foot, pos[72 * t + 3 * j + 2]);
    for (const k of KNEES) {
      // flexion: the knee rotation's twist about SMPL's +x (positive: the shin swings back)
      const q = quatFromAxisAngleAt(m.poses, 72 * t + 3 * k);
      const a = 2 * Math.atan2(q[1], q[0]) * (180 / Math.PI);
      klo = Math.min(klo, a); khi = Math.max(khi, a);
    }
  }
  const sliding = contactSliding(pos, m.frames, m.fps, jointContacts(pos, m.frames, m.fps));
  const own = pos.slice();
  for (let i = 2; i < own.length; i += 3) own[i] -= foot; // skating on its own floor
  const skating = plausibilityReport({ fps: m.fps, frames: m.frames, joints: own }).footSkating!.ratio;
  return { pelvis: [plo, phi], foot, knee: [klo, khi], slidingMmPerS: sliding === null ? null : 1000 * sliding, skating, headingDeg: (heading(m, 0) * 180) / Math.PI, warnings: plausibilityWarnings(m) };
}

describe('the DeepMimic windows of the suite', () => {
  const rows: string[] = ['| window | frames | pelvis height m | lowest foot joint m | knee flexion ° | input foot sliding mm/s | skating ratio | heading at frame 0 |', '|---|---:|---|---:|---|---:|---:|---:|'];
  const windows = SUITE_WINDOWS.filter((w) => w.source.startsWith('deepmimic/') || w.name === '01_03-walk');
  for (const w of windows) {
    it(`${w.name}: a person standing on a floor, knees bending backwards, planted feet still`, () => {
      const m = windowMotion(w, noCom);
      const f = figures(m);
      rows.push(`| ${w.name} | ${m.frames} | ${f.pelvis[0].toFixed(2)}–${f.pelvis[1].toFixed(2)} | ${f.foot.toFixed(3)} | ${f.knee[0].toFixed(0)} – ${f.knee[1].toFixed(0)} | ${f.slidingMmPerS === null ? '–' : f.slidingMmPerS.toFixed(0)} | ${f.skating.toFixed(3)} | ${f.headingDeg.toFixed(0)}° |`);
      expect(f.warnings, w.name).toEqual([]);
      expect(f.pelvis[0]).toBeGreaterThan(0.55);   // upright throughout: no clip here goes down to the floor
      expect(f.pelvis[1]).toBeLessThan(1.3);
      expect(f.knee[1]).toBeLessThan(150);
      expect(f.knee[1]).toBeGreaterThan(20);       // the knees bend …
      if (!w.source.startsWith('deepmimic/')) return;
      // … backwards: a straight DeepMimic knee is −5° of SMPL's (its rest leg is slightly bent); the
      // spinkick's straightest is −17° (the file's right knee reaches +0.22 rad, past straight)
      expect(f.knee[0]).toBeGreaterThan(-20);
      expect(Math.abs(f.foot)).toBeLessThan(0.12); // near z = 0, the file's floor, up to the SMPL legs' length
      expect(Math.abs(f.headingDeg + 90)).toBeLessThan(20); // faces world −y, as AMASS's standing pose
      if (f.slidingMmPerS !== null) expect(f.slidingMmPerS).toBeLessThan(100);
    });
  }
  it('prints the figures', () => {
    console.log(rows.join('\n'));
    expect(rows.length).toBe(windows.length + 2);
  });
});
