// `mocon batch` / `mocon batch-report`: manifests, shards, output names,
// sidecars and completeness in-process; then the CLI for real: three shard
// processes over ten small clips (one corrupt), one of them SIGKILLed
// mid-run and rerun, against a clean single-process run.
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { hostname, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';

import { globBase, inShard, outputStem, parseShard, readManifest, sha256Hex, shardOf } from '../../web/src/batch/manifest';
import { batchReport, formatReport } from '../../web/src/batch/report';
import {
  completeness, parseSidecar, readSidecar, removeStaleTemporaries, SIDECAR_FORMAT, tmpName, writeFileAtomic, type RunKey,
} from '../../web/src/batch/sidecar';
import { runKey } from '../../web/src/batch/run-key';
import { trackSettings } from '../../web/src/cli/track';
import { loadCoreNode, repoRoot } from '../../web/src/engine/load-node';
import { readMotion, writeMotion } from '../../web/src/motion/index';
import { readNpzArrays } from '../../web/src/motion/npz';
import { resample, trim } from '../../web/src/motion/process';
import { DEFAULT_WEIGHTS, floatsHash } from '../../web/src/tracking/tracker';
import { ROBUST_STANCE } from '../../web/src/tracking/modes';

const tmp = (name: string): string => mkdtempSync(join(tmpdir(), `mocon-batch-${name}-`));
const touch = (p: string, text: string | Uint8Array = 'x'): void => {
  mkdirSync(resolve(p, '..'), { recursive: true });
  writeFileSync(p, text);
};

describe('manifests', () => {
  it('reads paths and globs relative to the manifest, skips comments, blank lines and duplicates', () => {
    const d = tmp('manifest');
    for (const f of ['a.bvh', 'b.json', 'sub/c.bvh', 'sub/deep/d.npz', 'other.txt']) touch(join(d, 'data', f));
    touch(join(d, 'lists', 'm.txt'), '# a dataset\r\n\r\n../data/a.bvh\n../data/**/*.bvh\n  ../data/sub/deep/d.npz  \n../data/a.bvh\n');
    const m = readManifest(join(d, 'lists', 'm.txt'));
    expect(m.root).toBe(join(d, 'lists'));
    expect(m.entries.map((e) => e.rel)).toEqual(['../data/a.bvh', '../data/sub/c.bvh', '../data/sub/deep/d.npz']);
    expect(m.entries[1].abs).toBe(join(d, 'data/sub/c.bvh'));
    expect(m.entries[0].origin).toMatch(/m\.txt:3$/);
  });

  it('takes a glob in place of a manifest file, relative to its static base', () => {
    const d = tmp('glob');
    for (const f of ['x/a.bvh', 'x/s/b.bvh', 'x/s/c.json']) touch(join(d, f));
    const m = readManifest(join(d, 'x/**/*.bvh'));
    expect(m.root).toBe(join(d, 'x'));
    expect(m.entries.map((e) => e.rel)).toEqual(['a.bvh', 's/b.bvh']);
    expect(readManifest('x/s/*', d).entries.map((e) => e.rel)).toEqual(['b.bvh', 'c.json']);
    expect(globBase('/data/amass/**/*.npz')).toEqual({ base: '/data/amass', rest: '**/*.npz' });
    expect(globBase('*.bvh')).toEqual({ base: '.', rest: '*.bvh' });
  });

  it('fails clearly: glob without a match (file and line), empty manifest, directory, missing file', () => {
    const d = tmp('bad');
    touch(join(d, 'm.txt'), 'a.bvh\nnone/*.bvh\n');
    expect(() => readManifest(join(d, 'm.txt'))).toThrow(/m\.txt:2: the glob 'none\/\*\.bvh' matches no file/);
    touch(join(d, 'empty.txt'), '# nothing\n\n');
    expect(() => readManifest(join(d, 'empty.txt'))).toThrow(/empty\.txt: the manifest lists no input file/);
    expect(() => readManifest(d)).toThrow(/is a directory; give a manifest file, or a glob/);
    expect(() => readManifest(join(d, 'missing.txt'))).toThrow(/cannot read manifest .*missing\.txt: no such file/);
    expect(() => readManifest(join(d, 'nothing/*.bvh'))).toThrow(/matches no file/);
  });
});

describe('shards', () => {
  it('parses i/n and auto/n (JOB_COMPLETION_INDEX), refuses the rest with the reason', () => {
    expect(parseShard(undefined)).toEqual({ index: 0, count: 1 });
    expect(parseShard('2/3')).toEqual({ index: 2, count: 3 });
    expect(parseShard('auto/4', { JOB_COMPLETION_INDEX: '3' })).toEqual({ index: 3, count: 4 });
    expect(() => parseShard('3/3')).toThrow(/i must be in \[0, 2\]/);
    expect(() => parseShard('0/0')).toThrow(/n must be an integer in \[1,/);
    expect(() => parseShard('1-3')).toThrow(/--shard must look like i\/n/);
    expect(() => parseShard('auto/3', {})).toThrow(/JOB_COMPLETION_INDEX is not set/);
    expect(() => parseShard('auto/3', { JOB_COMPLETION_INDEX: '3' })).toThrow(/JOB_COMPLETION_INDEX=3 is not below n = 3/);
    expect(() => parseShard('auto/3', { JOB_COMPLETION_INDEX: 'x' })).toThrow(/must be a non-negative integer/);
  });

  it('is the first 64 bits of sha256(relative path) mod n: pinned values, independent of the machine', () => {
    // Literals computed outside Node (Python's hashlib): they pin the rule itself.
    const first64 = (s: string) => BigInt('0x' + sha256Hex(s).slice(0, 16));
    expect(sha256Hex('sub/clip0.json').slice(0, 16)).toBe('7a85bb8e7f457183');
    expect(shardOf('sub/clip0.json', 3)).toBe(Number(first64('sub/clip0.json') % 3n));
    expect([0, 1, 2, 3, 4, 5, 6, 7, 8].map((i) => shardOf(`clip${i}.json`, 3))).toEqual([0, 1, 2, 0, 0, 0, 1, 0, 2]);
  });

  it('splits a set into disjoint shards that cover it, roughly evenly', () => {
    fc.assert(fc.property(fc.uniqueArray(fc.string({ minLength: 1 }), { minLength: 1, maxLength: 60 }), fc.integer({ min: 1, max: 9 }), (names, n) => {
      const entries = names.map((rel) => ({ rel, abs: rel, origin: 't' }));
      const parts = Array.from({ length: n }, (_, i) => inShard(entries, { index: i, count: n }).map((e) => e.rel));
      expect(parts.flat().sort()).toEqual([...names].sort());
    }));
    const counts = [0, 0, 0];
    for (let i = 0; i < 3000; i++) counts[shardOf(`amass/subject${i % 97}/clip_${i}.npz`, 3)]++;
    for (const c of counts) expect(Math.abs(c - 1000)).toBeLessThan(100);
  });
});

describe('output names', () => {
  it('are injective, flat, not hidden, and short enough for a file system', () => {
    fc.assert(fc.property(fc.string({ unit: fc.constantFrom('a', '/', '%', '.', '2', 'F', 'é', '_') }), fc.string({ unit: fc.constantFrom('a', '/', '%', '.', '2', 'F', 'é', '_') }), (a, b) => {
      if (a !== b) expect(outputStem(a)).not.toBe(outputStem(b));
    }), { numRuns: 2000 });
    expect(outputStem('sub/dir/clip.bvh')).toBe('sub%2Fdir%2Fclip.bvh');
    expect(outputStem('../data/a%2Fb.bvh')).toBe('%2E.%2Fdata%2Fa%252Fb.bvh');
    const long = outputStem('é'.repeat(300) + '/x.bvh');
    expect(Buffer.byteLength(long)).toBeLessThanOrEqual(200);
    expect(long).not.toBe(outputStem('é'.repeat(301) + '/x.bvh'));
    expect(long).not.toMatch(/\//);
  });
});

describe('run key', () => {
  it('of a robust-mode batch holds its weights, no cost bound (null), its gains (in the MJCF sha256) and its force limits\' scale; a paper one the key earlier sidecars have', async () => {
    const core = await loadCoreNode();
    const keyOf = async (mode: string): Promise<RunKey> => {
      const t = trackSettings({ samples: '1000', seed: '3', mode }, 1);
      const ch = core.buildCharacter(undefined, t.control.options);
      try {
        return await runKey(core, t.settings, ch.mjcf, null, false, t.control.weights, t.control.options);
      } finally {
        ch.free();
      }
    };
    const paper = await keyOf('paper');
    const robust = await keyOf('robust');
    expect(paper.settings).toMatchObject({ saved: 20, costBound: 25, weights: DEFAULT_WEIGHTS });
    expect(robust.settings).toMatchObject({ saved: 400, costBound: null, weights: { ...DEFAULT_WEIGHTS, root: 5, com: 200, balance: 5000, stance: ROBUST_STANCE } });
    expect(robust.settings.forceScale).toBe(2);
    expect(Object.keys(JSON.parse(JSON.stringify(paper)).settings)).not.toContain('forceScale');
    expect(JSON.parse(JSON.stringify(robust))).toEqual(robust);
    expect(robust.engine.characterSha256).not.toBe(paper.engine.characterSha256);
    expect({ ...robust.engine, characterSha256: null }).toEqual({ ...paper.engine, characterSha256: null });
  });

  it('holds the lineage ρ (default 0.9); at 0 it has none, as the sidecars written before it; the floor rule unless it is the old one', async () => {
    const core = await loadCoreNode();
    const ch = core.buildCharacter();
    try {
      const keyOf = (lineage?: string, floor?: string) => runKey(core, trackSettings({ samples: '100', saved: '20', seed: '3', lineage, floor }, 1).settings, ch.mjcf);
      const json = async (lineage?: string, floor?: string) => JSON.parse(JSON.stringify(await keyOf(lineage, floor))) as RunKey;
      expect((await json()).settings.lineage).toBe(0.9);
      expect(Object.keys((await json('0')).settings)).not.toContain('lineage');
      expect((await json('0.5')).settings.lineage).toBe(0.5);
      expect((await json()).settings.floor).toBe('contact');
      expect(Object.keys((await json(undefined, 'lowest')).settings)).not.toContain('floor');
    } finally {
      ch.free();
    }
  });
});

describe('sidecars and completeness', () => {
  const key: RunKey = {
    settings: { samples: 32, saved: 4, seed: 1, last: null },
    engine: { version: 'mocon 0.1.0 / MuJoCo 2.2.2', wasmSha256: 'a'.repeat(64), characterSha256: 'b'.repeat(64), prior: null },
  };
  const sidecar = (over: Record<string, unknown> = {}) => ({
    format: SIDECAR_FORMAT, input: 'c.json', inputSha256: 'i'.repeat(64), status: 'tracked', error: null, output: 'c.json.npz',
    outputSha256: sha256Hex('OUTPUT'), success: true, resultHash: 'r', referenceHash: 'q', frames: 6, failedFrames: [], seconds: 1,
    wallSeconds: 1.2, cpuSeconds: 1.1, samplesEvaluated: 160, retries: 0, workers: 1, metrics: null, metricsError: null, shard: '0/1',
    host: 'h', pid: 1, startedAt: '2025-01-01T00:00:00Z', finishedAt: '2025-01-01T00:00:01Z', ...key, ...over,
  });

  it('is complete only with output and sidecar present and input, settings, engine and output all matching', () => {
    const d = tmp('complete');
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toEqual({ complete: false, reason: 'new' });
    writeFileAtomic(join(d, 'c.json.npz'), 'OUTPUT');
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toEqual({ complete: false, reason: 'sidecar missing' });
    writeFileAtomic(join(d, 'c.json.meta.json'), JSON.stringify(sidecar()));
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toEqual({ complete: true });
    // key order does not matter, values do
    expect(completeness(d, 'c.json', 'i'.repeat(64), { engine: key.engine, settings: { last: null, seed: 1, saved: 4, samples: 32 } }).complete).toBe(true);
    expect(completeness(d, 'c.json', 'i'.repeat(64), { ...key, settings: { ...key.settings, seed: 2 } })).toEqual({ complete: false, reason: 'settings changed' });
    expect(completeness(d, 'c.json', 'i'.repeat(64), { ...key, engine: { ...key.engine, wasmSha256: 'c'.repeat(64) } })).toEqual({ complete: false, reason: 'engine changed' });
    expect(completeness(d, 'c.json', 'j'.repeat(64), key)).toEqual({ complete: false, reason: 'input changed' });
    writeFileSync(join(d, 'c.json.npz'), 'OUTPU');
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toEqual({ complete: false, reason: 'output does not match its sidecar' });
    writeFileAtomic(join(d, 'c.json.meta.json'), JSON.stringify(sidecar({ status: 'error', error: 'boom' })));
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toEqual({ complete: false, reason: 'failed before' });
    writeFileSync(join(d, 'c.json.meta.json'), '{"format": "mocon-batch/1", "inp');
    expect(completeness(d, 'c.json', 'i'.repeat(64), key)).toMatchObject({ complete: false, reason: expect.stringMatching(/unreadable sidecar .*not valid JSON/) });
  });

  it('rejects a bad sidecar naming file and field', () => {
    expect(() => parseSidecar('[]', 'x.meta.json')).toThrow(/x\.meta\.json: expected a JSON object/);
    expect(() => parseSidecar(JSON.stringify(sidecar({ format: 'other' })), 'x.meta.json')).toThrow(/x\.meta\.json: format: expected 'mocon-batch\/1'/);
    expect(() => parseSidecar(JSON.stringify(sidecar({ frames: '6' })), 'x.meta.json')).toThrow(/x\.meta\.json: frames: expected a number, got "6"/);
    expect(() => parseSidecar(JSON.stringify(sidecar({ status: 'done' })), 'x.meta.json')).toThrow(/status: expected 'tracked' or 'error'/);
    expect(readSidecar(join(tmp('none'), 'absent.meta.json'))).toBeNull();
  });

  it('writes atomically and removes only the temporaries of dead processes on this host', () => {
    const d = tmp('atomic');
    writeFileAtomic(join(d, 'f.npz'), new Uint8Array([1, 2, 3]));
    expect(readdirSync(d)).toEqual(['f.npz']);
    expect(tmpName(join(d, 'f.npz'))).toMatch(new RegExp(`f\\.npz\\.tmp-.+-${process.pid}$`));
    const dead = spawnSync(process.execPath, ['-e', 'process.stdout.write(String(process.pid))'], { encoding: 'utf8' }).stdout;
    const host = hostname().replace(/[^A-Za-z0-9_.-]/g, '_');
    for (const f of [`a.npz.tmp-${host}-${dead}`, `b.npz.tmp-${host}-${process.pid}`, `c.npz.tmp-${host}-${process.ppid}`, `d.npz.tmp-otherhost-${dead}`]) writeFileSync(join(d, f), 'partial');
    expect(removeStaleTemporaries(d)).toEqual([`a.npz.tmp-${host}-${dead}`]);
    expect(readdirSync(d).sort()).toEqual([`b.npz.tmp-${host}-${process.pid}`, `c.npz.tmp-${host}-${process.ppid}`, `d.npz.tmp-otherhost-${dead}`, 'f.npz']);
  });
});

// --- the CLI for real -------------------------------------------------------------

const cli = resolve(repoRoot, 'bin/mocon.js');
const TRACK = ['--samples', '32', '--saved', '4', '--seed', '3', '--workers', '1', '--quiet'];
const CLIPS = 9;

interface Run { child: ChildProcess; err: () => string; done: Promise<number | null> }
function start(args: string[]): Run {
  const child = spawn(process.execPath, [cli, ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  let err = '';
  child.stderr!.on('data', (d) => (err += d));
  child.stdout!.on('data', (d) => (err += d));
  return { child, err: () => err, done: new Promise((r) => child.on('exit', (code) => r(code))) };
}
const sidecars = (dir: string) => readdirSync(dir).filter((f) => f.endsWith('.meta.json')).map((f) => readSidecar(join(dir, f))!);
/** The items a batch log reports as handled (tracked, skipped or failed). */
const logged = (log: string): string[] => [...log.matchAll(/^\[\d+\/\d+\] (.+?): /gm)].map((m) => m[1]);

describe('mocon batch (CLI)', () => {
  const d = tmp('cli');
  const manifest = join(d, 'data', 'clips.txt');
  let rels: string[] = [];
  beforeAll(() => {
    // Ten 6-frame clips at 30 Hz cut from a CMU walk, in two folders; one truncated.
    const src = readMotion(readFileSync(resolve(repoRoot, '.cache/motion/01_01.bvh')), '01_01.bvh');
    for (let i = 0; i < CLIPS; i++) {
      const m = resample(trim(src, 200 + 40 * i, 200 + 40 * i + 24), 30);
      touch(join(d, 'data', i % 3 === 0 ? 'b' : 'a', `clip${i}.json`), writeMotion(m, 'json'));
    }
    const whole = writeMotion(resample(trim(src, 0, 24), 30), 'json');
    writeFileSync(join(d, 'data', 'b', 'corrupt.json'), whole.slice(0, whole.length >> 1));
    writeFileSync(manifest, '# test clips\na/*.json\nb/clip0.json\nb/clip3.json\nb/clip6.json\nb/corrupt.json\n');
    rels = readManifest(manifest).entries.map((e) => e.rel);
    expect(rels).toHaveLength(CLIPS + 1);
  });

  it('three shards cover the set exactly once; one killed mid-run and rerun gives the hashes of a clean run; a corrupt clip is reported', async () => {
    const clean = join(d, 'clean');
    const shared = join(d, 'shared');
    const shardItems = [0, 1, 2].map((i) => rels.filter((r) => shardOf(r, 3) === i));
    // kill the biggest shard once it has written one output and before its last
    const victim = shardItems.reduce((best, s, i) => (s.length > shardItems[best].length ? i : best), 0);
    expect(shardItems[victim].length).toBeGreaterThanOrEqual(3);

    const runs = [0, 1, 2].map((i) => start(['batch', manifest, '--out', shared, '--shard', `${i}/3`, ...TRACK]));
    let killedWith = -1;
    for (let t = 0; t < 1200 && killedWith < 0; t++) {
      await new Promise((r) => setTimeout(r, 25));
      if (!existsSync(shared)) continue;
      const mine = sidecars(shared).filter((s) => s.shard === `${victim}/3`);
      if (mine.length >= 1) {
        runs[victim].child.kill('SIGKILL');
        killedWith = mine.length;
      }
    }
    const codes = await Promise.all(runs.map((r) => r.done));
    expect(killedWith, 'the victim was never seen mid-run').toBeGreaterThanOrEqual(1);
    expect(killedWith, 'the victim finished before it could be killed').toBeLessThan(shardItems[victim].length);
    expect(codes[victim]).toBeNull(); // killed by the signal
    codes.forEach((c, i) => i !== victim && expect(c).toBe(0));

    // Nothing partial under a final name: every visible output reads as a whole file.
    for (const f of readdirSync(shared).filter((f) => f.endsWith('.npz'))) {
      expect(() => readMotion(readFileSync(join(shared, f)), f)).not.toThrow();
    }
    // The surviving shards handled exactly their own items.
    for (const i of [0, 1, 2].filter((i) => i !== victim)) {
      expect(logged(runs[i].err()).sort()).toEqual([...shardItems[i]].sort());
      expect(runs[i].err()).toMatch(new RegExp(`shard ${i}/3 has ${shardItems[i].length}`));
    }

    const rerun = start(['batch', manifest, '--out', shared, '--shard', `${victim}/3`, ...TRACK]);
    expect(await rerun.done).toBe(0);
    expect(logged(rerun.err()).sort()).toEqual([...shardItems[victim]].sort());
    expect(rerun.err().match(/complete, skipped/g)?.length ?? 0).toBeGreaterThanOrEqual(killedWith - (shardItems[victim].includes('b/corrupt.json') ? 1 : 0));
    expect(readdirSync(shared).filter((f) => /\.tmp-/.test(f))).toEqual([]);

    const one = start(['batch', manifest, '--out', clean, ...TRACK]);
    expect(await one.done).toBe(0);
    expect(logged(one.err()).sort()).toEqual([...rels].sort());

    const a = new Map(sidecars(shared).map((s) => [s.input, s]));
    const b = new Map(sidecars(clean).map((s) => [s.input, s]));
    expect([...a.keys()].sort()).toEqual([...rels].sort());
    expect(readdirSync(shared).filter((f) => f.endsWith('.npz'))).toHaveLength(CLIPS);
    for (const rel of rels) {
      const s = a.get(rel)!;
      expect(s.shard).toBe(`${shardOf(rel, 3)}/3`);
      expect(s.resultHash).toBe(b.get(rel)!.resultHash);
      if (rel === 'b/corrupt.json') continue;
      expect(s.status).toBe('tracked');
      expect(s.resultHash).toMatch(/^[0-9a-f]{64}$/);
      // the file holds what the sidecar says
      const bytes = readFileSync(join(shared, s.output!));
      expect(sha256Hex(bytes)).toBe(s.outputSha256);
      const qpos = readNpzArrays(bytes, s.output!, ['sim_qpos']).get('sim_qpos')!.data as Float64Array;
      expect(await floatsHash(qpos)).toBe(s.resultHash);
      expect(s.metrics!.mpjpeMm).toBeGreaterThan(0);
      expect(s.settings).toMatchObject({ samples: 32, saved: 4, seed: 3 });
      expect(s.engine.version).toMatch(/MuJoCo 2\.2\.2/);
      expect(s.inputSha256).toBe(sha256Hex(readFileSync(join(d, 'data', rel))));
    }
    const bad = a.get('b/corrupt.json')!;
    expect(bad.status).toBe('error');
    expect(bad.error).toMatch(/^corrupt\.json: json: expected valid JSON/);
    expect(existsSync(join(shared, 'b%2Fcorrupt.json.npz'))).toBe(false);

    // batch-report merges all shards
    const rep = spawnSync(process.execPath, [cli, 'batch-report', shared, '--manifest', manifest], { encoding: 'utf8' });
    expect(rep.status).toBe(0);
    expect(rep.stdout).toMatch(new RegExp(`items: ${CLIPS + 1} — tracked ${CLIPS}/${CLIPS + 1} \\(90\\.0 %`));
    expect(rep.stdout).toMatch(/errors 1/);
    expect(rep.stdout).toMatch(/\| b\/corrupt\.json \| error: corrupt\.json: json: expected valid JSON/);
    expect(rep.stdout).toMatch(/throughput per process: \d+\.\d\d frames\/s, \d+ samples\/s/);
    expect(rep.stdout).toMatch(/per core: \d+\.\d\d frames per CPU-second/);
    expect(rep.stdout).toMatch(/not done yet \(no sidecar\): 0/);
    expect(rep.stdout.split('\n').filter((l) => /^\| [ab]\//.test(l))).toHaveLength(CLIPS + 1);
    const json = JSON.parse(spawnSync(process.execPath, [cli, 'batch-report', shared, '--json'], { encoding: 'utf8' }).stdout);
    expect(json).toMatchObject({ tracked: CLIPS, errors: 1, keys: 1, frames: CLIPS * 6 });
  });

  it('redoes an item when the settings change, and reports a mixed directory', async () => {
    const out = join(d, 'reseed');
    const list = join(d, 'data', 'one.txt');
    writeFileSync(list, 'a/clip1.json\n');
    expect(await start(['batch', list, '--out', out, ...TRACK]).done).toBe(0);
    const first = sidecars(out)[0];
    const again = start(['batch', list, '--out', out, ...TRACK.map((v) => (v === '3' ? '4' : v))]);
    expect(await again.done).toBe(0);
    expect(again.err()).toMatch(/a\/clip1\.json: .*\(redone: settings changed\)/);
    const second = sidecars(out)[0];
    expect(second.settings.seed).toBe(4);
    expect(second.resultHash).not.toBe(first.resultHash);
    // a stray sidecar of other settings shows up in the report
    writeFileSync(join(out, 'x.meta.json'), JSON.stringify({ ...first, input: 'x' }));
    expect(formatReport(batchReport(out))).toMatch(/WARNING: 2 different settings/);

    // refining first is part of the key: redone, and its sidecar says so
    const refined = start(['batch', list, '--out', out, ...TRACK.map((v) => (v === '3' ? '4' : v)), '--refine']);
    expect(await refined.done).toBe(0);
    expect(refined.err()).toMatch(/refined first/);
    expect(refined.err()).toMatch(/a\/clip1\.json: .*\(redone: settings changed\)/);
    const third = sidecars(out).find((c) => c.input !== 'x')!;
    expect((third.settings.refine as { stages: unknown[] }).stages).toHaveLength(4);
    expect(second.settings.refine).toBeUndefined();
  });

  it('stops on SIGTERM (a Kubernetes pod being deleted) without writing the clip in progress', async () => {
    const out = join(d, 'term');
    const r = start(['batch', manifest, '--out', out, ...TRACK]);
    for (let t = 0; t < 1200 && !(existsSync(out) && sidecars(out).length >= 1); t++) await new Promise((res) => setTimeout(res, 25));
    r.child.kill('SIGTERM');
    expect(await r.done).toBe(143);
    expect(r.err()).toMatch(/SIGTERM: stopping; the clip in progress is dropped/);
    expect(r.err()).toMatch(/stopped by SIGTERM after \d+ of 10/);
    const names = readdirSync(out);
    expect(names.filter((f) => /\.tmp-/.test(f))).toEqual([]);
    // every output has its sidecar: the clip in progress left nothing behind
    for (const f of names.filter((f) => f.endsWith('.npz'))) expect(names).toContain(f.replace(/\.npz$/, '.meta.json'));
    expect(sidecars(out).length).toBeLessThan(rels.length);
  });

  it('fails clearly on bad arguments, before doing any work', () => {
    const run = (...args: string[]) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
    expect(run('batch', manifest, '--out', join(d, 'x'), '--shard', '3/3').stderr).toMatch(/mocon: error: --shard 3\/3: i must be in \[0, 2\]/);
    expect(run('batch', manifest, '--out', join(d, 'x'), '--shard', 'auto/3').stderr).toMatch(/JOB_COMPLETION_INDEX is not set/);
    expect(run('batch', join(d, 'nope.txt'), '--out', join(d, 'x')).stderr).toMatch(/cannot read manifest .*nope\.txt/);
    expect(run('batch', manifest, '--out', join(d, 'x'), '--samples', '4', '--saved', '8').stderr).toMatch(/--saved \(8\) cannot exceed --samples \(4\)/);
    expect(run('batch-report', join(d, 'data')).stderr).toMatch(/holds no sidecar/);
    expect(run('batch-report', join(d, 'nowhere')).stderr).toMatch(/nowhere is not a directory/);
  });
});
