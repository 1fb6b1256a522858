// Where the reference stands: the contact rule puts the floor at the median
// lowest point over the frames a foot is slow and the body is near the clip's
// lowest point; the old rule at that lowest point. A clip held still in the
// air for most of its frames must not be sunk into the floor.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import type { Character, Sim } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { clearances, CONTACT_BAND, makeReference } from '../../web/src/tracking/reference';

let ch: Character;
let sim: Sim;
beforeAll(async () => {
  const core = await loadCoreNode();
  ch = core.buildCharacter();
  sim = ch.simulate();
});
afterAll(() => {
  sim.free();
  ch.free();
});

// the T-pose, upright (z-up), its pelvis at height(f) above where it starts
function motion(frames: number, height: (f: number) => number): ReferenceMotion {
  const poses = new Float64Array(frames * 72);
  const trans = new Float64Array(frames * 3);
  for (let f = 0; f < frames; f++) {
    poses[f * 72] = Math.PI / 2;
    trans[3 * f + 2] = height(f);
  }
  return { fps: 30, frames, poses, trans, meta: { source: 'test', format: 'json', sourceFps: 30, sourceFrames: frames, units: 'm', upAxis: 'z', steps: [] } };
}

const lowestOf = (m: ReferenceMotion, floor: 'contact' | 'lowest') => {
  const ref = makeReference(m, ch, sim, null, floor);
  return { ref, lowest: clearances(sim, ref.qpos, ref.nq) };
};

describe('floor rule', () => {
  it('a still stance stands on the floor by either rule', () => {
    for (const floor of ['contact', 'lowest'] as const) {
      const { lowest } = lowestOf(motion(20, () => 0), floor);
      for (const c of lowest) expect(c).toBeCloseTo(0, 6);
    }
  });

  it('contact: a stance with a 2 cm dip in two frames stands where its feet rest; the lowest-point rule floats it 2 cm', () => {
    const dip = motion(40, (f) => (f === 20 || f === 21 ? 0 : 0.02));
    const c = lowestOf(dip, 'contact').lowest;
    const l = lowestOf(dip, 'lowest').lowest;
    for (const f of [0, 10, 30, 39]) {
      expect(c[f]).toBeCloseTo(0, 6);
      expect(l[f]).toBeCloseTo(0.02, 6);
    }
    expect(c[20]).toBeCloseTo(-0.02, 6);
    expect(l[20]).toBeCloseTo(0, 6);
  });

  it('contact: a clip held still 1.5 m up for most of its frames stands on its standing frames, not sunk 1.5 m', () => {
    const held = motion(40, (f) => (f < 10 ? 0 : 1.5));
    const { lowest } = lowestOf(held, 'contact');
    for (let f = 0; f < 10; f++) expect(lowest[f]).toBeCloseTo(0, 6);
    for (let f = 10; f < 40; f++) expect(lowest[f]).toBeGreaterThan(CONTACT_BAND);
  });
});
