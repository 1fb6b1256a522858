// `npx mocon convert IN OUT`: real conversions through the launcher, and a
// clear message with a non-zero exit code on failure.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { readMotion } from '../../web/src/motion/index';
import { maxAbsDiff, motionCache, repo } from './motion-fixtures';

const dir = mkdtempSync(join(tmpdir(), 'mocon-cli-'));
const run = (...args: string[]) => spawnSync(process.execPath, [resolve(repo, 'bin/mocon.js'), ...args], { encoding: 'utf8', timeout: 60_000 });

describe('mocon convert', () => {
  it('BVH → npz (30 Hz, ground) → json → bvh, formats from the extensions', () => {
    const npz = join(dir, 'box.npz'), json = join(dir, 'box.json'), bvh = join(dir, 'box.bvh');
    const a = run('convert', resolve(motionCache, 'Boxing_Toes.bvh'), npz, '--fps', '30', '--ground', '--end', '600');
    expect(a.stderr).toBe('');
    expect(a.status).toBe(0);
    expect(a.stdout).toMatch(/180 frames at 30 Hz; BVH preset motionbuilder/);
    expect(run('convert', npz, json).status).toBe(0);
    expect(run('convert', json, bvh).status).toBe(0);
    const m1 = readMotion(readFileSync(npz), 'box.npz');
    const m2 = readMotion(readFileSync(json), 'box.json');
    const m3 = readMotion(readFileSync(bvh), 'box.bvh');
    expect(m1.meta.steps.map((s) => s.op)).toEqual(['trim', 'ground', 'resample']);
    expect(maxAbsDiff(m1.poses, m2.poses)).toBe(0);
    expect(maxAbsDiff(m2.trans, m3.trans)).toBeLessThan(1e-5);
  });

  it('fails with a message naming file and field, and exit code 1', () => {
    const bad = join(dir, 'bad.bvh');
    writeFileSync(bad, 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n');
    const r = run('convert', bad, join(dir, 'out.npz'));
    expect(r.status).toBe(1);
    expect(r.stderr).toBe("mocon: error: bad.bvh: MOTION: expected a 'MOTION' section after the HIERARCHY\n");
    const ext = run('convert', bad, join(dir, 'out.txt'));
    expect(ext.status).toBe(1);
    expect(ext.stderr).toMatch(/out\.txt: \(file name\): expected an extension/);
    expect(run('convert', join(dir, 'missing.bvh'), join(dir, 'o.npz')).stderr).toMatch(/cannot read .*missing\.bvh/);
    expect(run('convert', bad).status).not.toBe(0);
  });
});
