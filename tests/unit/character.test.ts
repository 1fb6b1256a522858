// The physical character through the wasm build: what the viewer and the
// tracker rely on (the native suite covers the physics in more depth).
import { beforeAll, describe, expect, it } from 'vitest';

import { EngineError, type Core } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';
import neutral from '../../wasm/data/smpl_neutral.json';

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

const flat = (): number[] => neutral.joints.flat();

describe('character (wasm)', () => {
  it('has the structure the paper gives: 57 DoF, 17 ball joints, 53.5 kg', () => {
    const ch = core.buildCharacter();
    const d = ch.description;
    expect(d.nv).toBe(57);
    expect(d.joints).toHaveLength(17);
    expect(d.total_mass).toBeCloseTo(53.5, 9);
    expect(d.bodies.map((b) => b.name)).not.toContain('left_foot'); // merged into the ankle link
    expect(d.sites.map((s) => s.name).sort()).toEqual(['left_foot', 'left_hand', 'right_foot', 'right_hand']);
    expect(d.joints.find((j) => j.name === 'left_hip')).toMatchObject({ kp: 500, kd: 50, force_limit: 300 });
    expect(d.joints.find((j) => j.name === 'left_knee')?.upper).toEqual([1.57, 0.27, 0]);
    expect(ch.mjcf).toContain('<freejoint name="root"/>');
    ch.free();
  });

  it('builds from explicit joints and symmetrises them', () => {
    const joints = flat();
    joints[3 * 4] += 0.02; // left knee 2 cm further out than the right
    const ch = core.buildCharacter(joints);
    const r = ch.restJoints;
    // mirrored bones: x of left knee - left hip equals -(x of right knee - right hip)
    expect(r[3 * 4] - r[3 * 1]).toBeCloseTo(-(r[3 * 5] - r[3 * 2]), 12);
    ch.free();
  });

  it('holds still for a second under PD without blowing up, bit-identically twice', () => {
    const ch = core.buildCharacter();
    const run = (): Float64Array => {
      const sim = ch.simulate();
      sim.setPdTargets(new Array(51).fill(0));
      sim.controlStep(240);
      const s = sim.getState();
      sim.free();
      return s;
    };
    const a = run();
    expect(a.every(Number.isFinite)).toBe(true);
    expect(Array.from(run())).toEqual(Array.from(a));
    ch.free();
  });

  it('rejects bad skeletons and options with a reason, and keeps working', () => {
    const nan = flat();
    nan[3 * 18 + 2] = Number.NaN;
    expect(() => core.buildCharacter(nan)).toThrow(/left_elbow/);
    const zero = flat();
    zero.splice(3 * 2, 3, ...zero.slice(0, 3)); // right hip on the pelvis
    expect(() => core.buildCharacter(zero)).toThrow(/pelvis -> right_hip/);
    expect(() => core.buildCharacter(flat().slice(0, 70))).toThrow(/expected 72 values/);
    expect(() => core.buildCharacter(undefined, { substeps: 0 })).toThrow(EngineError);
    expect(() => core.buildCharacter(undefined, { totalMass: 20 })).toThrow(/total_mass/);
    expect(() => core.buildCharacter(undefined, { solverIterations: 0 })).toThrow(/solver_iterations 1..1000/);
    const ok = core.buildCharacter();
    expect(() => ok.simulate().setPdTargets([1, 2])).toThrow(/expected 51/);
    ok.free();
  });

  it('takes PGS iterations and self-contacts as options; the defaults leave the MJCF as it was', () => {
    const d = core.buildCharacter();
    const c = core.buildCharacter(undefined, { solverIterations: 5, selfContacts: false });
    try {
      expect(d.mjcf).toMatch(/iterations="10" solver="PGS"/);
      expect(d.mjcf).not.toMatch(/contype/);
      expect(c.mjcf).toMatch(/iterations="5" solver="PGS"/);
      // every body geom, none of the world's: the feet still stand on the floor
      const bodyGeoms = (d.mjcf.match(/<geom type="(sphere|capsule|box)"/g) ?? []).length;
      expect(bodyGeoms).toBeGreaterThan(15);
      expect((c.mjcf.match(/<geom contype="0" type=/g) ?? []).length).toBe(bodyGeoms);
      const sim = c.simulate();
      sim.controlStep(24);
      expect(sim.ncon()).toBeGreaterThan(0);
      sim.free();
    } finally {
      c.free();
      d.free();
    }
  });

  it('takes a force scale as an option: every Table 1 force limit (the PD clamp) times it, the gains and the MJCF as they were', () => {
    const d = core.buildCharacter(undefined, { gainScale: 2 });
    const c = core.buildCharacter(undefined, { gainScale: 2, forceScale: 1.5 });
    try {
      expect(c.mjcf).toBe(d.mjcf);
      for (const [j, k] of d.description.joints.map((x, i) => [x, c.description.joints[i]] as const)) {
        expect(k).toMatchObject({ name: j.name, kp: j.kp, kd: j.kd, force_limit: 1.5 * j.force_limit });
      }
      // Table 1's ankle: 100
      expect(c.description.joints.find((j) => j.name === 'left_ankle')?.force_limit).toBe(150);
      for (const forceScale of [0, -1, 11, Number.NaN]) expect(() => core.buildCharacter(undefined, { forceScale })).toThrow(/force_scale in \(0, 10\]/);
    } finally {
      c.free();
      d.free();
    }
  });

  it('takes Kd in the mass as an option: armature 0.05 + h·Kd, no joint damping', () => {
    const d = core.buildCharacter(undefined, { gainScale: 2 });
    const c = core.buildCharacter(undefined, { gainScale: 2, dampingInMass: true });
    try {
      // the left hip: Table 1's Kd 50 × 2
      const hip = (x: string): string => /<joint name="left_hip"[^>]*>/.exec(x)![0];
      expect(hip(d.mjcf)).toMatch(/armature="0\.05" damping="100"/);
      expect(hip(c.mjcf)).not.toMatch(/damping=/);
      const armature = Number(/armature="([^"]+)"/.exec(hip(c.mjcf))![1]);
      expect(armature).toBeCloseTo(0.05 + 100 / 240, 12);
    } finally {
      c.free();
      d.free();
    }
  });
});
