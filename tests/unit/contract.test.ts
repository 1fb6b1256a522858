// The C/TypeScript contract: wasm/include/mocon.h is its one source. These
// tests fail when the generated web/src/engine/mc.ts and contract.ts, the
// built core and the layouts TypeScript reads records with disagree.
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

import { CONTRACT_HASH } from '../../web/src/engine/contract';
import { createCore, EngineError, MC, RECORD, TARGET_DOF, type Character, type Core, type CoreModule } from '../../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';

const gen = resolve(repoRoot, 'scripts/gen-contract.mjs');
const exportsOfHeader = (): string[] => execFileSync('node', [gen, 'exports'], { encoding: 'utf8' }).split(',');

describe('mc.ts, contract.ts and mocon.h', () => {
  it('mc.ts and contract.ts are what scripts/gen-contract.mjs makes of mocon.h (else run scripts/build-core.sh and commit them)', () => {
    const r = spawnSync('node', [gen, 'ts', '--check'], { encoding: 'utf8' });
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
  });

  it('--check names a generated file that is not what the header makes', () => {
    const dir = mkdtempSync(join(tmpdir(), 'mocon-contract-'));
    execFileSync('node', [gen, 'ts', '--dir', dir]);
    expect(spawnSync('node', [gen, 'ts', '--check', '--dir', dir]).status).toBe(0);
    writeFileSync(join(dir, 'mc.ts'), readFileSync(join(dir, 'mc.ts'), 'utf8').replace('RECORD_STATE = ', 'RECORD_STATE = 1 + '));
    const r = spawnSync('node', [gen, 'ts', '--check', '--dir', dir], { encoding: 'utf8' });
    expect(r.status).toBe(1);
    expect(r.stderr).toMatch(/mc\.ts is not what .*mocon\.h makes: run scripts\/build-core\.sh/);
  });

  it('the export list holds every function the header declares, the contract ones among them', () => {
    const names = exportsOfHeader();
    expect(names).toContain('_mc_contract');
    expect(names).toContain('_mc_contract_hash');
    expect(new Set(names).size).toBe(names.length);
  });

  describe('a header the reader cannot take is refused, naming the line', () => {
    const dir = mkdtempSync(join(tmpdir(), 'mocon-contract-'));
    const run = (text: string): { status: number | null; stderr: string } => {
      const file = join(dir, 'bad.h');
      writeFileSync(file, text);
      const r = spawnSync('node', [gen, 'exports', '--header', file], { encoding: 'utf8' });
      return { status: r.status, stderr: r.stderr };
    };
    const ok = 'const char* mc_version(void);\n';
    it.each([
      ['a #define constant', `${ok}#define MC_X 3\n`, /bad\.h:2: a constant as #define/],
      ['a value naming no earlier constant', `${ok}enum {\n  MC_A = MC_B + 1\n};\n`, /bad\.h:3: 'MC_B' is not a constant defined above/],
      ['a value it cannot evaluate', `${ok}enum { MC_A = 1 << 2 };\n`, /bad\.h:2: cannot read the value '1 << 2'/],
      ['a constant without the MC_ prefix', `${ok}enum { OTHER = 1 };\n`, /bad\.h:2: enum constant 'OTHER' does not start with MC_/],
      ['a 64-bit parameter (a BigInt in wasm)', `${ok}int mc_f(long long n);\n`, /bad\.h:2: mc_f, parameter n: type 'long long'/],
      ['a parameter without a name', `${ok}int mc_f(double*);\n`, /bad\.h:2: mc_f: cannot read the parameter 'double\*'/],
      ['a definition', `${ok}static int mc_f(void) { return 1; }\n`, /bad\.h:2: cannot read/],
      ['a declaration without its semicolon', `${ok}int mc_f(void)\n`, /bad\.h:2: cannot read the text from here on/],
      ['a function declared twice', `${ok}${ok}`, /bad\.h:2: mc_version is declared twice/],
    ])('%s', (_what, text, message) => {
      const r = run(text);
      expect(r.status).toBe(1);
      expect(r.stderr).toMatch(message);
    });
    it('and a good one gives its functions and evaluated constants', () => {
      const file = join(dir, 'good.h');
      writeFileSync(file, `${ok}enum { MC_A = 2, MC_B, MC_C = (MC_B + 1) * 4 - MC_A };\ntypedef struct mc_x mc_x;\nvoid mc_x_free(mc_x* x);\n`);
      expect(execFileSync('node', [gen, 'exports', '--header', file], { encoding: 'utf8' })).toBe('_mc_version,_mc_x_free');
      const out = mkdtempSync(join(tmpdir(), 'mocon-contract-'));
      execFileSync('node', [gen, 'ts', '--dir', out, '--header', file]);
      expect(readFileSync(join(out, 'mc.ts'), 'utf8')).toMatch(/export const A = 2;\nexport const B = 3;\nexport const C = 14;\n/);
      expect(readFileSync(join(out, 'contract.ts'), 'utf8')).toContain('_mc_x_free(x: number): void;');
    });
  });
});

describe('the built core and mc.ts', () => {
  let core: Core;
  beforeAll(async () => {
    core = await loadCoreNode();
  });
  const reported = (): Record<string, number> => JSON.parse(core.mod.UTF8ToString(core.mod._mc_contract())) as Record<string, number>;

  it('the core reports every constant of mc.ts with the same value, in the same order, and no other', () => {
    const ours = Object.fromEntries(Object.entries(MC).map(([k, v]) => [`MC_${k}`, v]));
    expect(Object.keys(reported()).sort()).toEqual(Object.keys(ours).sort());
    expect(reported()).toEqual(ours);
  });

  it('its hash of them is the one contract.ts expects', () => {
    expect(core.mod._mc_contract_hash() >>> 0).toBe(CONTRACT_HASH);
  });

  it('the module exports exactly the functions of mocon.h (besides the allocator)', () => {
    const mod = core.mod as unknown as Record<string, unknown>;
    const names = exportsOfHeader();
    for (const name of names) expect(typeof mod[name], name).toBe('function');
    expect(Object.keys(mod).filter((k) => k.startsWith('_mc_')).sort()).toEqual([...names].sort());
  });

  it('createCore refuses a module built from another header', async () => {
    const stale = Object.create(core.mod, { _mc_contract_hash: { value: () => (CONTRACT_HASH ^ 1) | 0 } }) as CoreModule;
    await expect(createCore(async () => stale, new Uint8Array())).rejects.toThrow(EngineError);
    await expect(createCore(async () => stale, new Uint8Array())).rejects.toThrow(/another mocon\.h than mc\.ts \(contract hash 0x[0-9a-f]{8}, expected 0x[0-9a-f]{8}\): rebuild/);
  });
});

// What the sampler writes, read through RECORD: each field where mocon.h puts it.
describe('a kept-sample record as the core writes it', () => {
  let core: Core;
  let ch: Character;
  beforeAll(async () => {
    core = await loadCoreNode();
    ch = core.buildCharacter();
  });
  afterAll(() => ch.free());

  // offsets around `mean` (default: inside every joint's bounds, so that clamping leaves it as it is)
  function standingFrame(k: number, keep: number, std: number, mean = insideBounds()) {
    const sim = ch.simulate();
    const start = sim.getState();
    const dims = sim.dims;
    sim.free();
    const s = ch.sampler(k, keep);
    const qpos = start.subarray(MC.STATE_QPOS, MC.STATE_QPOS + dims.nq);
    const quats = new Float64Array(MC.STEP_QUATS);
    for (let q = 0; q < quats.length; q += 4) quats[q] = 1;
    s.setReference(qpos, qpos, new Float64Array(dims.nv), quats);
    const states = new Float64Array(k * s.stateSize);
    const means = new Float64Array(k * TARGET_DOF);
    for (let i = 0; i < k; i++) {
      states.set(start, i * s.stateSize);
      means.set(mean, i * TARGET_DOF);
    }
    s.setStarts(k, states, means, new Float64Array(k * TARGET_DOF).fill(std));
    return { s, start, dims, mean };
  }
  function insideBounds(): Float64Array {
    const mean = new Float64Array(TARGET_DOF);
    ch.description.joints.forEach((j, i) => [0, 1, 2].forEach((a) => (mean[3 * i + a] = 0.25 * j.lower[a] + 0.75 * j.upper[a])));
    return mean;
  }

  it('is its header and one simulation state (1 + nq + 2 nv + na)', () => {
    const { s, dims } = standingFrame(1, 1, 0);
    expect(dims.state).toBe(1 + dims.nq + 2 * dims.nv + dims.na);
    expect(s.stateSize).toBe(dims.state);
    expect(s.recordSize).toBe(RECORD.state + dims.state);
    s.free();
  });

  it('holds the sample, its start, its cost, contacts, torques, terms and end state at the header offsets', () => {
    const weights = { pose: 2, root: 5, effector: 20, balance: 50, com: 20, stance: 0 };
    const { s, start } = standingFrame(2, 3, 0.05, new Float64Array(TARGET_DOF));
    s.setWeights(weights);
    const first = 4;
    const { costs, records } = s.run(7, 1, first, 6, 3);
    const rec = (i: number) => records.subarray(i * s.recordSize, (i + 1) * s.recordSize);
    const sorted = [...costs].sort((a, b) => a - b);
    expect(new Set(costs).size).toBe(costs.length);
    for (let i = 0; i < 3; i++) {
      const r = rec(i);
      const sample = r[RECORD.sample];
      expect(sample).toBeGreaterThanOrEqual(first);
      expect(r[RECORD.start]).toBe(sample % 2);
      expect(r[RECORD.cost]).toBe(costs[sample - first]);
      expect(r[RECORD.cost]).toBe(sorted[i]);
      // standing still on both feet in the rest pose
      expect(r[RECORD.leftFoot]).toBeGreaterThan(0);
      expect(r[RECORD.rightFoot]).toBeGreaterThan(0);
      expect(r[RECORD.otherContacts]).toBe(0);
      const torques = r.subarray(RECORD.torques, RECORD.torques + TARGET_DOF);
      ch.description.joints.forEach((j, k) => [0, 1, 2].forEach((a) => expect(Math.abs(torques[3 * k + a])).toBeLessThanOrEqual(j.force_limit)));
      expect(torques.some((t) => t !== 0)).toBe(true);
      const t = r.subarray(RECORD.terms, RECORD.terms + MC.COST_COUNT);
      const weighted = weights.pose * t[MC.COST_POSE] + weights.root * t[MC.COST_ROOT] + weights.effector * t[MC.COST_EFFECTOR] + weights.balance * t[MC.COST_BALANCE] + weights.com * t[MC.COST_COM];
      expect(weighted).toBeCloseTo(r[RECORD.cost], 12);
      const end = r.subarray(RECORD.state);
      expect(end.length).toBe(s.stateSize);
      expect(end[MC.STATE_TIME]).toBeCloseTo(start[MC.STATE_TIME] + MC.CONTROL_STEPS / 240, 12);
    }
    s.free();
  });

  it('holds the offset drawn: the mean itself when the deviation is 0', () => {
    const { s, mean } = standingFrame(1, 2, 0);
    const { records } = s.run(7, 1, 0, 2, 2);
    for (let i = 0; i < 2; i++) {
      const offset = records.subarray(i * s.recordSize + RECORD.offset, i * s.recordSize + RECORD.offset + TARGET_DOF);
      expect([...offset]).toEqual([...mean]);
    }
    s.free();
  });

  it('marks the best of a CMA-ES search as sample -1', () => {
    const { s } = standingFrame(1, 1, 0.1);
    const { record } = s.optimize(0, 3, 1, 2, 4, 0.05);
    expect(record.length).toBe(s.recordSize);
    expect(record[RECORD.sample]).toBe(-1);
    expect(record[RECORD.start]).toBe(0);
    s.free();
  });
});
