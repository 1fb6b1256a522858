// The one success rule inside the tracker: an upright body in another pose
// is off track, the tracker rolls back and retries as at a fall, and the
// run's outcome is the rule's (the same object the metrics report holds).
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { RECORD, type Character, type Sim } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { demoMotion } from '../../web/src/motion/demo';
import { quatFromAxisAngle } from '../../web/src/motion/rotation';
import { evaluateTracking, judgeRun } from '../../web/src/tracking/evaluate';
import type { SamplerPool } from '../../web/src/tracking/pool';
import { makeReference, type TrackingReference } from '../../web/src/tracking/reference';
import { track, type FrameSampler } from '../../web/src/tracking/tracker';

let ch: Character;
let sim: Sim;
let ref: TrackingReference;
let S: number;
beforeAll(async () => {
  const core = await loadCoreNode();
  ch = core.buildCharacter();
  sim = ch.simulate();
  ref = makeReference(demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8')), ch, sim);
  S = sim.dims.state;
});
afterAll(() => {
  sim.free();
  ch.free();
});

/**
 * A sampler that "simulates" by handing back the reference's next state,
 * bent forward 90° at the lower back from frame `bendFrom` on: upright
 * pelvis, low cost, another pose. `frames` records every frame it was asked for.
 */
function bendingSampler(bendFrom: number, frames: number[]): FrameSampler {
  const spine1 = ref.description.joints.find((j) => j.name === 'spine1')!;
  return async ({ base }) => {
    frames.push(base.frame);
    const record = new Float64Array(RECORD.state + S);
    record[RECORD.sample] = 0;
    record[RECORD.start] = 0;
    record[RECORD.cost] = 1;
    const state = record.subarray(RECORD.state);
    state.set(ref.qpos.subarray(base.frame * ref.nq, (base.frame + 1) * ref.nq), 1);
    if (base.frame >= bendFrom) state.set(quatFromAxisAngle([Math.PI / 2, 0, 0]), 1 + spine1.qposadr);
    return { records: [record], costs: new Float64Array([1]), evaluated: 1 };
  };
}

const pool = (): SamplerPool => ({ stateSize: S, size: 1, restarts: 0, recordSize: RECORD.state + S }) as unknown as SamplerPool;

describe('the success rule in the tracker', () => {
  it('rolls back and retries when the best chain goes off track, gives the stretch up, and the run fails off track', async () => {
    const asked: number[] = [];
    const settings = { samples: 1, saved: 1, seed: 1, first: 0, last: 80, rollback: 5, retries: 2 };
    const result = await track(ref, pool(), settings, { sampler: bendingSampler(20, asked) });
    // off track once 30 bent frames would average over 150 mm: retried (twice per failure), then given up
    expect(result.stats.retries).toBeGreaterThanOrEqual(2);
    expect(asked.length).toBeGreaterThan(80);
    expect(result.failedFrames.length).toBeGreaterThan(0);
    expect(result.failedFrames[0]).toBeGreaterThan(20);
    expect(result.success).toBe(false);
    expect(result.outcome).toMatchObject({ success: false, reason: 'off-track' });
    expect(result.outcome!.failedAt!).toBeGreaterThanOrEqual(0);
    expect(result.outcome!.failedAt!).toBeLessThanOrEqual(20);
    expect(result.outcome!.worstWindowMm!).toBeGreaterThan(150);
    // one rule: the run's outcome is what the metrics report says of it
    expect(judgeRun(result, ref)).toEqual(result.outcome);
    expect(evaluateTracking(result, ref, sim).run).toEqual(result.outcome);
  });

  it('the same sampler without the bend tracks without a retry and succeeds', async () => {
    const asked: number[] = [];
    const result = await track(ref, pool(), { samples: 1, saved: 1, seed: 1, first: 0, last: 80 }, { sampler: bendingSampler(Infinity, asked) });
    expect(result.stats.retries).toBe(0);
    expect(asked).toHaveLength(80);
    expect(result.outcome).toMatchObject({ success: true, reason: null });
    expect(result.outcome!.worstWindowMm!).toBeLessThan(1);
    expect(result.success).toBe(true);
  });
});
