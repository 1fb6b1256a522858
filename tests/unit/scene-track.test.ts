// Tracking in a scene: a real jump (CMU 01_01) that lands on the box preset is
// tracked onto the box, not through it; presets and scene descriptions.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';

import { EngineError, Scene, type Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { BOX, PRESET_NAMES, presetDescription, sceneSdf } from '../../web/src/scene/index';
import { jumpOntoBox } from '../../web/src/scene/terrain-motions';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { trackMotion } from '../../web/src/tracking/session';

const walkBvh = resolve(repoRoot, '.cache/motion/01_01.bvh');

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

describe('scene presets', () => {
  it('are valid scene descriptions the character can stand in', () => {
    for (const name of PRESET_NAMES) {
      const scene = Scene.create(core, presetDescription(name));
      expect(Array.from(scene.description())).toEqual(Array.from(presetDescription(name)));
      const ch = core.buildCharacter(undefined, {}, scene);
      expect(ch.mjcf).toContain(name === 'slope' ? 'type="hfield"' : 'name="scene_box0"');
      ch.free();
      scene.free();
    }
  });

  it('rejects a bad description naming the field', () => {
    expect(() => Scene.create(core, [0, 1, 2, 0, 0.1, 1, 1, 0, 0, 0])).toThrow(new EngineError('scene: box 0 half size z must be 1 mm..10 km, got 0'));
  });
});

describe('tracking in a scene', () => {
  it('tracks a jump onto the box preset onto the box, not through it', async () => {
    const motion = jumpOntoBox(readFileSync(walkBvh, 'utf8'));
    const { result, reference } = await trackMotion(core, motion, spawnNodeWorker, 2, { samples: 300, saved: 10, seed: 3, retries: 1 }, {
      scene: { name: 'box', description: presetDescription('box') },
    });
    // the reference stands on the ground before the jump and on the box after it
    const ch = core.buildCharacter();
    const sim = ch.simulate();
    const state = new Float64Array(sim.dims.state);
    const lowest = (qpos: Float64Array, f: number): number => {
      state.set(qpos.subarray(f * reference.nq, (f + 1) * reference.nq), 1);
      sim.setState(state);
      return sim.lowestPoint();
    };
    expect(lowest(reference.qpos, 10)).toBeLessThan(0.03);
    expect(lowest(reference.qpos, reference.frames - 1)).toBeCloseTo(BOX.height, 2);
    // the simulated body ends over the box and on it: pelvis above its top,
    // no shape inside it (SDF clearance; the lowest point alone would count a
    // heel over the box's edge as sinking). Whether it lands standing is the
    // tracker's quality (issue 5), not the scene's.
    const last = result.frames - 1;
    const q = result.qpos.subarray(last * result.nq, (last + 1) * result.nq);
    expect(q[0]).toBeGreaterThan(BOX.start + 0.3);
    expect(q[2]).toBeGreaterThan(BOX.height + 0.1);
    const scene = Scene.create(core, presetDescription('box'));
    const sdf = sceneSdf(core, scene, [q[0] - 1, q[1] - 1, q[0] + 1, q[1] + 1]);
    state.set(q, 1);
    sim.setState(state);
    expect(sim.sceneClearance(sdf)).toBeGreaterThan(-0.01);
    sdf.free();
    scene.free();
    sim.free();
    ch.free();
  }, 120_000);
});
