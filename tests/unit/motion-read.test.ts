// Reading a motion as a user meets it: the T-pose a take starts with is
// trimmed (or kept) with a note; a misread motion fails the plausibility
// check with the option that fixes it; the CLI's read options are checked in
// one place and every command says how it read the file.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { readInput, readKey, readOptions, smoothMode, trackInput } from '../../web/src/cli/motion-options';
import { perturbMotion } from '../../web/src/motion/perturb';
import { SHAKY_JITTER } from '../../web/src/motion/smooth';
import { calibrationFrames, calibrationNote, handleCalibration } from '../../web/src/motion/calibration';
import { demoMotion } from '../../web/src/motion/demo';
import { readMotion, type ReferenceMotion } from '../../web/src/motion/index';
import { motionNotes, plausibilityWarnings } from '../../web/src/motion/plausibility';
import { convertUpAxis, trim } from '../../web/src/motion/process';
import { cachedBvh, maxAbsDiff, motionCache, repo } from './motion-fixtures';

const bytes = (f: string) => new TextEncoder().encode(cachedBvh(f));
const demo = demoMotion(cachedBvh('Boxing_Toes.bvh'));

/** `motion` with `n` frames of the SMPL T-pose (standing where its first frame stands) in front. */
function withTPose(motion: ReferenceMotion, n: number): ReferenceMotion {
  const poses = new Float64Array((motion.frames + n) * 72), trans = new Float64Array((motion.frames + n) * 3);
  for (let f = 0; f < n; f++) {
    poses[72 * f] = Math.PI / 2; // standing: the body's y-up turned to z-up, every joint at rest
    trans.set(motion.trans.subarray(0, 3), 3 * f);
  }
  poses.set(motion.poses, 72 * n);
  trans.set(motion.trans, 3 * n);
  return { ...motion, frames: motion.frames + n, poses, trans };
}

describe('calibration frames', () => {
  it("01_01.bvh starts with one T-pose frame: trimmed as the CLI and the app read it, with a note; kept on request and by the library's default", () => {
    const m = readMotion(bytes('01_01.bvh'), '01_01.bvh', readOptions({}));
    expect(m.meta.calibration).toEqual({ frames: 1, kept: false });
    expect(m.frames).toBe(2751);
    expect(m.meta.steps.at(-1)).toMatchObject({ op: 'trim', start: 1, end: 2752 });
    expect(calibrationNote(m)).toBe('calibration: 1 frame of a T-pose held at the start trimmed (--keep-calibration keeps it)');
    const kept = readMotion(bytes('01_01.bvh'), '01_01.bvh', readOptions({ keepCalibration: true }));
    expect(kept.meta.calibration).toEqual({ frames: 1, kept: true });
    // scripts (eval, pseudo ground truth) call readMotion bare: the file as it was
    expect(readMotion(bytes('01_01.bvh'), '01_01.bvh').frames).toBe(2752);
    expect(kept.frames).toBe(2752);
    expect(maxAbsDiff(kept.poses.subarray(72), m.poses)).toBe(0);
  });

  it('Boxing_Toes.bvh and the demo do not start in a T-pose: nothing trimmed', () => {
    expect(readMotion(bytes('Boxing_Toes.bvh'), 'Boxing_Toes.bvh').meta.calibration).toEqual({ frames: 0, kept: true });
    expect(calibrationFrames(demo)).toBe(0);
  });

  it('a T-pose held for 12 frames before a take: 12 found; a clip that is all T-pose: none', () => {
    const m = withTPose(trim(demo, 0, 60), 12);
    expect(calibrationFrames(m)).toBe(12);
    const cut = handleCalibration(m);
    expect(cut.frames).toBe(60);
    expect(maxAbsDiff(cut.poses, trim(demo, 0, 60).poses)).toBe(0);
    expect(calibrationFrames(trim(withTPose(demo, 5), 0, 5))).toBe(0);
  });
});

describe('plausibility at load', () => {
  it('the three real rigs and the demo pass; how they were read is said', () => {
    for (const f of ['01_01.bvh', '01_03.bvh', 'Boxing_Toes.bvh']) {
      const m = readMotion(bytes(f), f);
      expect(plausibilityWarnings(m)).toEqual([]);
      expect(motionNotes(m)[0]).toMatch(/^up y: the head is above the feet in (9\d|100) % of frames$/);
    }
    expect(plausibilityWarnings(demo)).toEqual([]);
  });

  it('read upside down, lying or at the wrong size: a warning naming the option that fixes it', () => {
    const down = plausibilityWarnings(readMotion(bytes('Boxing_Toes.bvh'), 'b.bvh', { bvh: { upAxis: '-y' } }));
    expect(down.join('\n')).toMatch(/head is below the pelvis in 100 % of frames.*pass --bvh-up y \(the app: BVH up axis y; in the motion the head is above the feet in 9\d % of frames\)/);
    const lying = plausibilityWarnings(readMotion(bytes('01_03.bvh'), 'c.bvh', { bvh: { upAxis: 'x' } }));
    expect(lying.join('\n')).toMatch(/lies within 30° of level.*--bvh-up/);
    const huge = plausibilityWarnings(readMotion(bytes('01_01.bvh'), 'd.bvh', { bvh: { units: 'm' } }));
    expect(huge.join('\n')).toMatch(/17 times the size of a person.*--units/);
  });

  it('a non-BVH motion whose pelvis rises 5 m is told to convert its up axis', () => {
    const m = trim(demo, 0, 50);
    const trans = m.trans.slice();
    for (let f = 0; f < m.frames; f++) trans[3 * f + 2] += (5 * f) / (m.frames - 1);
    const w = plausibilityWarnings({ ...m, trans, meta: { ...m.meta, format: 'json', retarget: undefined } });
    expect(w.join('\n')).toMatch(/pelvis height spans 5\.\d m.*mocon convert IN OUT --up AXIS/);
  });

  it('a y-up SMPL file read as z-up is told the axis its frames show', () => {
    const yUp = convertUpAxis(trim(demo, 0, 60), '-y'); // the demo's world turned so that +y is up
    const w = plausibilityWarnings({ ...yUp, meta: { ...yUp.meta, format: 'npz', retarget: undefined } });
    expect(w.join('\n')).toMatch(/lies within 30° of level in 100 % of frames.*mocon convert IN OUT --up y \(in the motion the head is above the feet in 100 % of frames\)/);
  });
});

describe('a rig that cannot be mapped', () => {
  it('is an error naming the missing joints and the joints the file has', () => {
    const torso = ['HIERARCHY', 'ROOT Hips', '{', 'OFFSET 0 0 0', 'CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
      'JOINT Spine', '{', 'OFFSET 0 20 0', 'CHANNELS 3 Zrotation Xrotation Yrotation',
      'JOINT Head', '{', 'OFFSET 0 30 0', 'CHANNELS 3 Zrotation Xrotation Yrotation', 'End Site', '{', 'OFFSET 0 10 0', '}', '}', '}', '}',
      'MOTION', 'Frames: 2', 'Frame Time: 0.0333333', '0 90 0 0 0 0 0 0 0 0 0 0', '0 90 0 0 0 0 0 0 0 0 0 0'].join('\n');
    expect(() => readMotion(new TextEncoder().encode(torso), 'torso.bvh')).toThrow(
      /^torso\.bvh: joints: expected a human skeleton \(pelvis, head\/neck, left_hip, .*\(no joint found for left_hip, right_hip, left_knee, right_knee, left_ankle, right_ankle, left_shoulder, right_shoulder; the file has Hips, Spine, Head\)$/);
  });
});

describe('read options of the CLI (track, batch, refine, convert)', () => {
  it('checked in one place', () => {
    expect(() => readOptions({ bvhUp: 'up' })).toThrow(/--bvh-up must be one of x, y, z, -x, -y, -z, got 'up'/);
    expect(() => readOptions({ units: 'feet' })).toThrow(/--units must be one of m, cm, mm, inch, cmu, got 'feet'/);
    expect(readOptions({ bvhUp: '-z', units: 'mm', keepCalibration: true })).toEqual({ bvh: { upAxis: '-z', units: 'mm' }, keepCalibration: true });
    expect(readKey({})).toEqual({ up: 'motion', units: 'detected', calibration: 'trim', smooth: 'auto' });
    expect(readKey({ units: 'cm', keepCalibration: true, contacts: true, smooth: 'off' })).toEqual({ up: 'motion', units: 'cm', calibration: 'keep', contacts: true });
    expect(() => readInput(new Uint8Array(), 'demo', { units: 'cm' }, () => demo)).toThrow(/apply to motion files/);
    expect(readInput(new Uint8Array(), 'demo', {}, () => demo)).toBe(demo);
  });

  it('--smooth: checked, in the run key unless off, and a cleaned input says so', () => {
    expect(() => smoothMode({ smooth: 'yes' })).toThrow(/--smooth must be one of auto, on, off, got 'yes'/);
    expect(readKey({ smooth: 'off' })).toEqual({ up: 'motion', units: 'detected', calibration: 'trim' });
    expect(readKey({ smooth: 'auto' })).toEqual({ up: 'motion', units: 'detected', calibration: 'trim', smooth: 'auto' });
    const shaky = perturbMotion(demo, { level: 2, seed: 4 }).motion;
    // the clean demo is left as it is under auto; the shaky one is cleaned, with a note
    expect(trackInput(new Uint8Array(), 'demo', { smooth: 'auto' }, () => demo)).toBe(demo);
    const cleaned = trackInput(new Uint8Array(), 'demo', { smooth: 'auto' }, () => shaky);
    expect(cleaned.meta.smoothed!.jitterBefore).toBeGreaterThan(SHAKY_JITTER);
    expect(cleaned.meta.smoothed!.jitterAfter).toBeLessThan(cleaned.meta.smoothed!.jitterBefore / 3);
    expect(motionNotes(cleaned).join('\n')).toMatch(/cleaned before tracking: median over ±50 ms, low-pass σ 50 ms; joint jitter [\d.]+ -> [\d.]+ mm\/frame²/);
    expect(trackInput(new Uint8Array(), 'demo', { smooth: 'off' }, () => shaky)).toBe(shaky);
    // the default is auto
    expect(trackInput(new Uint8Array(), 'demo', {}, () => shaky).meta.smoothed).toEqual(cleaned.meta.smoothed);
    expect(trackInput(new Uint8Array(), 'demo', {}, () => demo)).toBe(demo);
  });

  it('mocon convert says how it read the file; --start/--end count the file\'s frames with the calibration trimmed', () => {
    const dir = mkdtempSync(join(tmpdir(), 'mocon-read-'));
    const src = resolve(motionCache, '01_01.bvh');
    const run = (...args: string[]) => spawnSync(process.execPath, [resolve(repo, 'bin/mocon.js'), 'convert', src, ...args], { encoding: 'utf8', timeout: 60_000 });
    const a = run(join(dir, 'a.json'), '--start', '100', '--end', '200');
    expect(a.status).toBe(0);
    expect(a.stdout).toMatch(/^read: up y: the head is above the feet in 100 % of frames$/m);
    expect(a.stdout).toMatch(/^read: calibration: 1 frame of a T-pose held at the start trimmed/m);
    const b = run(join(dir, 'b.json'), '--start', '100', '--end', '200', '--keep-calibration', '--bvh-up', 'y', '--units', 'cmu');
    expect(b.stdout).toMatch(/^read: up y: given$/m);
    const ma = readMotion(readFileSync(join(dir, 'a.json')), 'a.json'), mb = readMotion(readFileSync(join(dir, 'b.json')), 'b.json');
    expect(ma.frames).toBe(100);
    expect(maxAbsDiff(ma.poses, mb.poses)).toBe(0);
    expect(run(join(dir, 'c.json'), '--bvh-up', 'q').stderr).toMatch(/--bvh-up must be one of/);
  });
});
