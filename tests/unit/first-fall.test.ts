// firstFall (web/src/tracking/evaluate.ts): the tracker's fall test applied
// to an output, so that the eval tells a run that fell from one that failed
// only on its cost bound; and the frame runs the summaries list.
import { describe, expect, it } from 'vitest';

import { fallNote, firstFall, frameRuns } from '../../web/src/tracking/evaluate';
import type { TrackingReference } from '../../web/src/tracking/reference';
import type { PhysicalMotion } from '../../web/src/tracking/tracker';

const NQ = 7;
// only the pelvis height (qpos[2]) matters to the test
function qposWithPelvis(z: number[]): Float64Array {
  const q = new Float64Array(z.length * NQ);
  z.forEach((h, f) => (q[f * NQ + 2] = h));
  return q;
}
const reference = (z: number[]) => ({ nq: NQ, frames: z.length, qpos: qposWithPelvis(z) }) as unknown as TrackingReference;
const output = (z: number[], first = 0, fallDrop = 0.35) =>
  ({ nq: NQ, first, frames: z.length, qpos: qposWithPelvis(z), settings: { fallDrop } }) as unknown as PhysicalMotion;

describe('firstFall', () => {
  const ref = reference([0.9, 0.9, 0.8, 0.8, 0.9, 0.9]);

  it('is null for an output that stays within the drop of the reference, even when it crouches', () => {
    expect(firstFall(output([0.9, 0.7, 0.5, 0.46, 0.6, 0.9]), ref)).toBeNull();
  });

  it('is the first frame more than 0.35 m below the reference pelvis', () => {
    expect(firstFall(output([0.9, 0.8, 0.44, 0.2, 0.1, 0.1]), ref)).toBe(2);
  });

  it('compares output frame f with reference frame first + f, with the run\'s own fall drop or another', () => {
    expect(firstFall(output([0.8, 0.8, 0.5], 2), ref)).toBe(2);
    expect(firstFall(output([0.8, 0.65, 0.85], 2, 0.1), ref)).toBe(1);
    expect(firstFall(output([0.8, 0.65, 0.85], 2), ref, 0.1)).toBe(1);
    expect(firstFall(output([0.8, 0.65, 0.85], 2), ref)).toBeNull();
  });
});

describe('the summary of a failed run (mocon track, the app)', () => {
  const ref = reference([0.9, 0.9, 0.9]);
  it('says where it fell, or that it failed on its cost and did not fall', () => {
    expect(fallNote(firstFall(output([0.9, 0.5, 0.3]), ref))).toBe(' (fell at 1)');
    expect(fallNote(firstFall(output([0.9, 0.8, 0.8]), ref))).toBe(' (it did not fall: given up on its cost bound or off track)');
  });
});

describe('frame runs in a summary', () => {
  it('joins consecutive frames and stops after the first few runs', () => {
    expect(frameRuns([])).toBe('');
    expect(frameRuns([7])).toBe('7');
    expect(frameRuns([20, 21, 22, 23, 24, 39, 43, 44])).toBe('20–24, 39, 43–44');
    expect(frameRuns([1, 3, 5, 7, 9, 11, 13, 15])).toBe('1, 3, 5, 7, 9, 11, …');
    expect(frameRuns([1, 3, 5], 2)).toBe('1, 3, …');
  });
});
