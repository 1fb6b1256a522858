// Tracking in a scene: a real walk (CMU 01_03) put onto the box preset is
// tracked onto the box, not through it; presets and scene descriptions.
import { beforeAll, describe, expect, it } from 'vitest';

import { EngineError, Scene, type Core } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';
import { fkAll } from '../../web/src/motion/fk';
import { LEG, type Leg } from '../../web/src/motion/lift-leg';
import type { ReferenceMotion } from '../../web/src/motion/types';
import { BOX, PRESET_NAMES, presetDescription, sceneSdf, xyExtent } from '../../web/src/scene/index';
import { boxHeight, footStances, onTerrain, placedWalk, WALK_PLACE } from '../../web/src/scene/terrain-motions';
import { underMode } from '../../web/src/tracking/modes';
import { spawnNodeWorker } from '../../web/src/tracking/pool-node';
import { trackMotion } from '../../web/src/tracking/session';
import { cachedBvh } from './motion-fixtures';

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

  it('cover the x-y rectangle of the pelvis: from translations (shifted by the rest pelvis) or from qpos rows', () => {
    const trans = [1, -2, 0.9, -0.5, 3, 1.0, 0.25, 0, 0.8];
    expect(xyExtent(trans, 3)).toEqual([-0.5, -2, 1, 3]);
    expect(xyExtent(trans, 3, [0.1, -1, 7])).toEqual([-0.4, -3, 1.1, 2]);
    // qpos rows of 5: x, y, z, then two more numbers that are not a position
    expect(xyExtent([2, 4, 1, 99, -99, -1, 5, 1, 99, -99], 5)).toEqual([-1, 4, 2, 5]);
  });

  it('rejects a bad description naming the field', () => {
    expect(() => Scene.create(core, [0, 1, 2, 0, 0.1, 1, 1, 0, 0, 0])).toThrow(new EngineError('scene: box 0 half size z must be 1 mm..10 km, got 0'));
  });
});

describe('a walk put onto the box (CMU 01_03)', () => {
  const flat = placedWalk(cachedBvh('01_03.bvh'), WALK_PLACE.box);
  const walk = onTerrain(flat, boxHeight);
  const stances = (m: ReferenceMotion, leg: Leg) => footStances(m, fkAll(m), leg, boxHeight);

  it('has its first two footfalls on the ground and the next three on the box', () => {
    // found on the walk as 01_03 has it (flat ground); heights: the box under each footfall
    expect(stances(flat, LEG.left).map((s) => s.height)).toEqual([0, BOX.height, BOX.height]);
    expect(stances(flat, LEG.right).map((s) => s.height)).toEqual([0, BOX.height]);
  });

  it('leaves a motion on flat terrain as it was, bit for bit', () => {
    const same = onTerrain(flat, () => 0);
    expect(same.poses).toEqual(flat.poses);
    expect(same.trans).toEqual(flat.trans);
  });

  it('rejects a motion in which a foot is never planted, naming the foot', () => {
    // the walk dragged forward at 2 m/s: no foot is ever slow
    const trans = flat.trans.slice();
    for (let f = 0; f < flat.frames; f++) trans[3 * f] += (2 * f) / flat.fps;
    expect(() => onTerrain({ ...flat, trans }, boxHeight)).toThrow(
      'terrain motion: the left foot is never planted (expected frames in which its toe base moves slower than 0.6 m/s within 5 cm of its lowest height)');
  });

  it('is tracked onto the box, not through it, without a fall (robust mode)', async () => {
    // the step up succeeds in 5 of seeds 1–8 at the defaults, the others lag it by
    // over 0.5 m (docs/scenes.md, "Tracked"); seed 2 is one that succeeds
    const run = underMode('robust', { samples: 1000, seed: 2 });
    const { result, reference } = await trackMotion(core, walk, spawnNodeWorker, 2, run.settings, {
      options: run.options, weights: run.weights, scene: { name: 'box', description: presetDescription('box') },
    });
    const ch = core.buildCharacter();
    const sim = ch.simulate();
    const state = new Float64Array(sim.dims.state);
    const lowest = (qpos: Float64Array, f: number): number => {
      state.set(qpos.subarray(f * reference.nq, (f + 1) * reference.nq), 1);
      sim.setState(state);
      return sim.lowestPoint();
    };
    // the reference walks on the ground first and ends standing on the box;
    // the floor rule 'contact' puts its feet's median resting clearance at 0,
    // so a standing frame may sit a few millimetres into the box (a soft contact's depth)
    expect(lowest(reference.qpos, 0)).toBeLessThan(0.03);
    expect(lowest(reference.qpos, reference.frames - 1)).toBeGreaterThan(BOX.height - 0.015);
    expect(lowest(reference.qpos, reference.frames - 1)).toBeLessThan(BOX.height + 0.03);
    expect(result.failedFrames).toEqual([]);
    expect(result.success).toBe(true);
    // the simulated body ends on the box where the reference does: pelvis
    // over it at a standing height, no shape inside it (SDF clearance; the
    // lowest point alone would count a heel over the box's edge as sinking)
    const last = result.frames - 1;
    const q = result.qpos.subarray(last * result.nq, (last + 1) * result.nq);
    const r = reference.qpos.subarray(last * reference.nq);
    expect(Math.hypot(q[0] - r[0], q[1] - r[1])).toBeLessThan(0.3);
    expect(q[0]).toBeGreaterThan(BOX.start + 0.3);
    expect(Math.abs(q[1])).toBeLessThan(BOX.halfWidth - 0.3);
    expect(q[2]).toBeGreaterThan(BOX.height + 0.7);
    const scene = Scene.create(core, presetDescription('box'));
    const sdf = sceneSdf(core, scene, [q[0] - 1, q[1] - 1, q[0] + 1, q[1] + 1]);
    state.set(q, 1);
    sim.setState(state);
    const clearance = sim.sceneClearance(sdf);
    expect(clearance).toBeGreaterThan(-0.01);
    expect(clearance).toBeLessThan(0.02);
    sdf.free();
    scene.free();
    sim.free();
    ch.free();
  }, 300_000);
});
