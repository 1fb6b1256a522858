// The wasm core through its TypeScript wrapper, in Node: load, step, state
// round trip, errors that leave the module usable, and the native cross-check.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';

import { EngineError, type Core } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';

const humanoidPath = resolve(repoRoot, '.cache/third_party/mujoco/model/humanoid/humanoid.xml');
const nativeTool = resolve(repoRoot, '.cache/build/native/mocon_native');
const ball = `<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
  <body pos="0 0 1"><freejoint/><geom type="sphere" size=".1"/></body></worldbody></mujoco>`;

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

describe('wasm core', () => {
  it('reports MuJoCo 2.2.2', () => {
    expect(core.mujocoVersion()).toBe('2.2.2');
    expect(core.version()).toMatch(/^mocon \S+ \/ MuJoCo 2\.2\.2$/);
  });

  it('loads humanoid.xml and steps', () => {
    const sim = core.loadXml(readFileSync(humanoidPath, 'utf8'));
    expect(sim.dims).toMatchObject({ nq: 28, nv: 27, state: 1 + 28 + 54 + sim.dims.na });
    sim.step(200);
    const s = sim.getState();
    expect(s[0]).toBeCloseTo(1.0, 12);
    expect(s.every(Number.isFinite)).toBe(true);
    sim.free();
  });

  it('restores a state and continues with the same bits', () => {
    const xml = readFileSync(humanoidPath, 'utf8');
    const a = core.loadXml(xml);
    const b = core.loadXml(xml);
    a.step(50);
    b.setState(a.getState());
    a.step(50);
    b.step(50);
    expect(Array.from(b.getState())).toEqual(Array.from(a.getState()));
    a.free();
    b.free();
  });

  it('reads body poses of the current state', () => {
    const sim = core.loadXml(ball);
    expect(Array.from(sim.bodyPoses().subarray(7, 14))).toEqual([0, 0, 1, 1, 0, 0, 0]);
    sim.step(100);
    expect(sim.bodyPoses()[9]).toBeLessThan(1);
    expect(sim.bodyName(0)).toBe('world');
    sim.free();
  });

  it('gives the centre of mass of the current qpos', () => {
    // 1 kg at x = 0 and 3 kg at x = 1, both at z = 1 (a free body each): the centre is at x = 0.75
    const sim = core.loadXml(`<mujoco><option gravity="0 0 0"/><worldbody>
      <body pos="0 0 1"><freejoint/><geom type="sphere" size="0.1" mass="1"/></body>
      <body pos="1 0 1"><freejoint/><geom type="sphere" size="0.1" mass="3"/></body>
    </worldbody></mujoco>`);
    const c = sim.centreOfMass();
    [0.75, 0, 1].forEach((v, i) => expect(c[i]).toBeCloseTo(v, 12));
    const state = sim.getState();
    state[1 + 7] += 2; // the 3 kg body's x
    sim.setState(state);
    expect(sim.centreOfMass()[0]).toBeCloseTo(0.75 + 1.5, 12);
    sim.free();
  });

  it('gives a readable error for broken MJCF and keeps working', () => {
    expect(() => core.loadXml('<mujoco><worldbody><body></mujoco>')).toThrow(EngineError);
    expect(() => core.loadXml('<mujoco><worldbody><body></mujoco>')).toThrow(/MJCF: .*(XML|Error)/i);
    expect(() => core.loadXml('<mujoco><bogus/></mujoco>')).toThrow(/bogus/);
    expect(() => core.loadXml('')).toThrow(/empty/);
    const sim = core.loadXml(ball);
    sim.step(10);
    expect(core.lastError()).toBe('');
    sim.free();
  });

  it('rejects a non-finite state without changing the current one', () => {
    const sim = core.loadXml(ball);
    const before = sim.getState();
    const bad = Array.from(before);
    bad[3] = Number.NaN;
    expect(() => sim.setState(bad)).toThrow(/not finite/);
    expect(() => sim.setState([1, 2, 3])).toThrow(/expected \d+ values/);
    expect(Array.from(sim.getState())).toEqual(Array.from(before));
    sim.free();
  });
});

describe('native vs wasm on humanoid.xml', () => {
  // Both builds compile the same sources with FMA contraction off and no
  // fast-math, and use the same qsort_r; what still differs is libm (glibc vs
  // musl: sin/cos/exp/pow may differ in the last bit) and code generation.
  // 1e-9 m/rad after 200 steps of a falling, contacting humanoid leaves room
  // for those last-bit differences to grow through contacts, yet is six
  // orders of magnitude below anything visible or that changes contacts.
  const TOL = 1e-9;

  it('agrees for 200 steps from the same state', () => {
    const native = JSON.parse(execFileSync(nativeTool, ['trace', humanoidPath, '200'], { encoding: 'utf8', maxBuffer: 64 << 20 }));
    const sim = core.loadXml(readFileSync(humanoidPath, 'utf8'));
    let maxDiff = 0;
    let contactSteps = 0;
    for (const ref of native.steps as { ncon: number; qpos: number[] }[]) {
      sim.step(1);
      const q = sim.getState().subarray(1, 1 + sim.dims.nq);
      expect(sim.ncon()).toBe(ref.ncon);
      if (ref.ncon > 0) contactSteps++;
      for (let j = 0; j < q.length; j++) maxDiff = Math.max(maxDiff, Math.abs(q[j] - ref.qpos[j]));
    }
    console.log(`native vs wasm, humanoid.xml, 200 steps: max |dqpos| = ${maxDiff.toExponential(3)}, steps with contact: ${contactSteps}`);
    expect(contactSteps).toBeGreaterThan(0); // the comparison covers contacts
    expect(maxDiff).toBeLessThan(TOL);
    sim.free();
  });
});
