// `mocon track IN --scene …` and `mocon batch … --scene` through the
// launcher: a preset or a terrain mesh is tracked in and recorded (summary
// line, `sim_scene` in the .npz, the batch sidecar's key); a bad name or a
// bad file stops before anything is written, naming it.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';

import { readSidecar } from '../../web/src/batch/sidecar';
import { readNpzArrays } from '../../web/src/motion/npz';
import { presetDescription } from '../../web/src/scene/index';
import { repo } from './motion-fixtures';

const dir = mkdtempSync(join(tmpdir(), 'mocon-scene-cli-'));
// 3 frames, few samples, one worker: the scene path, not tracking quality
const TINY = ['--frames', '0:2', '--samples', '16', '--saved', '4', '--workers', '1', '--quiet', '--no-prior'];
const mocon = (...args: string[]) => spawnSync(process.execPath, [resolve(repo, 'bin/mocon.js'), ...args], { encoding: 'utf8', timeout: 120_000 });
const track = (out: string, scene: string) => mocon('track', 'demo', '--out', out, ...TINY, '--scene', scene);

/** The `sim_scene` array of a written .npz. */
const simScene = (npz: string): number[] => Array.from(readNpzArrays(readFileSync(npz), npz, ['sim_scene']).get('sim_scene')!.data as Float64Array);

/** A 4 m × 4 m ramp rising 0.3 m along +x, as an exporter writes OBJ (y up). */
const RAMP_OBJ = ['v -2 0 2', 'v 2 0.3 2', 'v 2 0.3 -2', 'v -2 0 -2', 'f 1 2 3', 'f 1 3 4', ''].join('\n');

describe('mocon track --scene', () => {
  it('tracks in a preset and records it in the summary and the .npz', () => {
    const out = join(dir, 'box.npz');
    const r = track(out, 'box');
    expect(r.stderr).toMatch(/^scene: box preset \(docs\/scenes\.md\)$/m);
    expect(r.status).toBe(0);
    expect(simScene(out)).toEqual(Array.from(presetDescription('box')));
  }, 120_000);

  it('tracks on a dropped terrain mesh, sampled into a height field', () => {
    const obj = join(dir, 'ramp.obj');
    writeFileSync(obj, RAMP_OBJ);
    const out = join(dir, 'ramp.npz');
    const r = track(out, obj);
    // 4 m at 5 cm: 81 samples a side
    expect(r.stderr).toContain(`scene: ${obj} as a 81 × 81 height field, 5.0 cm apart`);
    expect(r.status).toBe(0);
    const d = simScene(out);
    expect([d[1], d[2], d[7], d[8]]).toEqual([0, 1, 81, 81]); // no boxes, a height field of 81 × 81
  }, 120_000);

  it('a bad scene name is an error listing the presets; nothing is written', () => {
    const out = join(dir, 'bad-name.npz');
    const r = track(out, 'staircase');
    expect(r.status).toBe(1);
    // after the lines that say how the motion was read, the error as the last line
    expect(r.stderr).toMatch(/\nmocon: error: --scene must be one of stairs, box, slope or a \.obj\/\.glb\/\.gltf file, got 'staircase'\n$/);
    expect(existsSync(out)).toBe(false);
  });

  it('a missing or corrupt mesh file is an error naming the file and field; nothing is written', () => {
    const out = join(dir, 'bad-file.npz');
    const missing = join(dir, 'missing.obj');
    const a = track(out, missing);
    expect(a.status).toBe(1);
    expect(a.stderr).toMatch(new RegExp(`^mocon: error: cannot read ${missing}: ENOENT`, 'm'));

    const noFaces = join(dir, 'no-faces.obj');
    writeFileSync(noFaces, 'v 0 0 0\nv 1 0 0\n');
    const b = track(out, noFaces);
    expect(b.status).toBe(1);
    expect(b.stderr).toContain(`mocon: error: ${noFaces}: faces: expected at least one triangle (the file has no triangle meshes)`);

    const glb = join(dir, 'broken.glb');
    writeFileSync(glb, 'glTF? no');
    const c = track(out, glb);
    expect(c.status).toBe(1);
    expect(c.stderr).toContain(`mocon: error: ${glb}: glTF: expected a glTF 2.0 file with its buffers embedded`);
    expect(existsSync(out)).toBe(false);
  }, 60_000);
});

describe('mocon batch --scene', () => {
  it('tracks every input in the scene, keys the sidecar by it; a bad scene writes nothing', () => {
    const clips = join(dir, 'clips');
    const clip = join(clips, 'toes.bvh');
    // 6 frames at 100 fps of the demo's file: two frames at 30 Hz
    const bvh = readFileSync(resolve(repo, '.cache/motion/Boxing_Toes.bvh'), 'utf8');
    const [head, motion] = bvh.split(/^MOTION\s*$/m);
    const lines = motion.trim().split('\n');
    const data = lines.filter((l) => /^[-\d]/.test(l.trim())).slice(0, 7);
    mkdirSync(clips, { recursive: true });
    writeFileSync(clip, `${head}MOTION\nFrames: ${data.length}\n${lines.find((l) => l.startsWith('Frame Time'))}\n${data.join('\n')}\n`);
    const out = join(dir, 'batch-box');
    const r = mocon('batch', join(clips, '*.bvh'), '--out', out, '--samples', '16', '--saved', '4', '--quiet', '--scene', 'box');
    expect(r.stderr).toContain('scene: box preset (docs/scenes.md)');
    expect(r.status).toBe(0);
    const sc = readSidecar(join(out, 'toes.bvh.meta.json'))!;
    expect(sc.status).toBe('tracked');
    expect((sc.settings.scene as { name: string }).name).toBe('box');
    expect(sc.metrics).toBeNull();
    expect(sc.metricsError).toMatch(/^not measured in a scene \(box\)/);
    expect(simScene(join(out, 'toes.bvh.npz'))).toEqual(Array.from(presetDescription('box')));

    const bad = join(dir, 'batch-bad');
    const b = mocon('batch', join(clips, '*.bvh'), '--out', bad, '--quiet', '--scene', join(dir, 'missing.glb'));
    expect(b.status).toBe(1);
    expect(b.stderr).toMatch(/^mocon: error: cannot read .*missing\.glb: ENOENT/m);
    expect(existsSync(bad)).toBe(false);
  }, 120_000);
});
