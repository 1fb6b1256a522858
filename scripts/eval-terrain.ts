// Terrain evaluation: on the stairs and box presets with the
// motions made for them from CMU 01_03's walk (web/src/scene/terrain-motions.ts,
// docs/scenes.md), floating and penetration of the input (as the tracker
// lifts it onto the scene), the refined input (docs/scenes.md, "Refinement"),
// and the simulated results of tracking each in each control mode. Writes the
// "Terrain" section of docs/eval.md (between its markers, the rest of the
// file untouched) and docs/eval-terrain.json.
//   npx tsx scripts/eval-terrain.ts [--samples 1000] [--seeds 1,2] [--modes paper,robust] [--workers 2]
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { resolve } from 'node:path';

import { Scene, type Core } from '../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';
import { fkAll } from '../web/src/motion/fk';
import type { ReferenceMotion } from '../web/src/motion/types';
import { footContacts, max, mean } from '../web/src/metrics/index';
import { groundOnScene, refineMotion } from '../web/src/refine/index';
import { clearances } from '../web/src/tracking/reference';
import { presetDescription, sceneSdf, type PresetName, type SceneInput } from '../web/src/scene/index';
import { walkOntoBox, walkUpStairs } from '../web/src/scene/terrain-motions';
import { modeNamed, underMode, type ModeName } from '../web/src/tracking/modes';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { trackMotion } from '../web/src/tracking/session';
import { parseScriptArgs, scriptCommand } from './args';

const args = parseScriptArgs<{ samples: string; seeds: string; modes: string; workers?: string }>(
  scriptCommand('npx tsx scripts/eval-terrain.ts', 'tracking on the stairs and box presets, into docs/eval.md and docs/eval-terrain.json')
    .option('--samples <n>', 'samples per frame (>= 20)', '1000')
    .option('--seeds <list>', 'seeds, e.g. 1,2', '1')
    .option('--modes <list>', 'control modes', 'paper,robust')
    .option('--workers <n>', 'sampler workers (default: one per core)'),
  process.argv.slice(2),
);
const samples = Number(args.samples);
const seeds = String(args.seeds).split(',').map(Number);
const modes = String(args.modes).split(',').map((m) => modeNamed(m, '--modes'));
const workers = Number(args.workers ?? availableParallelism());
if (!(Number.isInteger(samples) && samples >= 20) || seeds.some((s) => !Number.isInteger(s)) || !(workers >= 1)) {
  throw new Error('--samples N (>= 20), --seeds a,b,…, --modes paper,robust, --workers N expected');
}

/** The scenes and their motions (docs/scenes.md, "Motions onto the presets"). */
const CASES: { scene: PresetName; title: string; name: string; what: string; make: (bvh: string) => ReferenceMotion; bounds: [number, number, number, number] }[] = [
  { scene: 'stairs', title: 'Stairs preset', name: 'walkUpStairs', what: 'CMU 01_03\'s walk, slanting up from step 1 to the landing: footfalls on steps 1, 2, 3 and the landing', make: walkUpStairs, bounds: [-0.5, -1.5, 4.5, 1.5] },
  { scene: 'box', title: 'Box preset', name: 'walkOntoBox', what: 'CMU 01_03\'s walk, two footfalls on the ground, then three on the box', make: walkOntoBox, bounds: [-0.5, -1.5, 3.5, 1.5] },
];

interface Row {
  motion: string;
  mode: ModeName | null;
  seed: number | null;
  penetrationMeanMm: number;
  penetrationMaxMm: number;
  floatingMeanMm: number;
  floatingMaxMm: number;
  failedFrames: number[];
  frames: number;
  /** horizontal distance (m) of the simulated pelvis from the reference's at the last frame */
  pelvisOffEnd: number | null;
}

async function evaluateCase(core: Core, c: (typeof CASES)[number], bvh: string) {
  const scene: SceneInput = { name: c.scene, description: presetDescription(c.scene) };
  const input = groundOnScene(core, c.make(bvh), { scene });
  const refined = refineMotion(core, input, { scene });

  // clearance above the scene of the character's shapes, one SDF for every motion
  const sc = Scene.create(core, scene.description);
  const ch = core.buildCharacter(undefined, {}, sc);
  const sim = ch.simulate();
  const sdf = sceneSdf(core, sc, c.bounds);
  const nq = ch.description.nq;
  // frames in which a foot should be in contact: the input's slow feet (WHAM-style, docs/metrics.md)
  const contact = footContacts({ fps: 30, frames: input.frames, joints: fkAll(input) });
  const measure = (name: string, mode: ModeName | null, seed: number | null, qpos: Float64Array, first: number, failedFrames: number[] = [], pelvisOffEnd: number | null = null): Row => {
    const h = clearances(sim, qpos, nq, sdf);
    const pen = Array.from(h, (v) => 1000 * Math.max(0, -v));
    const gaps = Array.from(h, (v, f) => (contact[first + f] ? 1000 * Math.max(0, v) : NaN)).filter((g) => !Number.isNaN(g));
    return {
      motion: name, mode, seed, penetrationMeanMm: mean(pen), penetrationMaxMm: max(pen),
      floatingMeanMm: mean(gaps), floatingMaxMm: max(gaps), failedFrames, frames: h.length, pelvisOffEnd,
    };
  };

  const rows: Row[] = [];
  const runs: { mode: ModeName; seed: number; from: string; seconds: number; success: boolean }[] = [];
  // the reference each tracking run made (the motion lifted onto the scene): the kinematic rows
  const refQpos = new Map<string, Float64Array>();
  for (const mode of modes) {
    for (const seed of seeds) {
      for (const [from, m] of [['input', input], ['refined', refined.motion]] as const) {
        process.stderr.write(`${c.scene}: tracking the ${from} motion, ${mode} mode, seed ${seed}, N = ${samples} …\n`);
        const run = underMode(mode, { samples, seed });
        const { result, reference } = await trackMotion(core, m, spawnNodeWorker, workers, run.settings, { scene, options: run.options, weights: run.weights });
        refQpos.set(from, reference.qpos);
        const last = result.frames - 1;
        const [q, r] = [result.qpos.subarray(last * nq), reference.qpos.subarray((result.first + last) * nq)];
        rows.push(measure(`tracked from ${from}`, mode, seed, result.qpos, result.first, result.failedFrames, Math.hypot(q[0] - r[0], q[1] - r[1])));
        // the same before the first failure: after it the character is down or rolled back, not tracking
        const ok = result.failedFrames.length ? result.failedFrames[0] : result.frames;
        if (ok < result.frames && ok > 0) {
          rows.push(measure(`tracked from ${from}, frames ${result.first}–${result.first + ok - 1} (before the first failure)`, mode, seed, result.qpos.subarray(0, ok * nq), result.first));
        }
        runs.push({ mode, seed, from, seconds: result.stats.seconds, success: result.success });
      }
    }
  }
  rows.unshift(measure('input (lifted onto the scene as the tracker does)', null, null, refQpos.get('input')!, 0), measure('refined (4 stages, Table 4)', null, null, refQpos.get('refined')!, 0));
  sdf.free();
  sim.free();
  ch.free();
  sc.free();
  const refine = { seconds: refined.seconds, stages: refined.stages, meanJointShift: refined.meanJointShift };
  return { scene: c.scene, motion: c.name, frames: input.frames, contactFrames: contact.reduce((a, b) => a + b, 0), refine, runs, rows };
}

const f1 = (v: number): string => (Number.isFinite(v) ? v.toFixed(1) : '–');

function caseSection(c: (typeof CASES)[number], e: Awaited<ReturnType<typeof evaluateCase>>): string[] {
  return [
    `### ${c.title}: \`${c.name}\``,
    '',
    `Motion: ${c.what} ([scenes.md](scenes.md#motions-onto-the-presets)), ${e.frames} frames at 30 Hz; the input has a slow foot in ${e.contactFrames} of them.`,
    `Refinement: ${e.refine.seconds.toFixed(1)} s, sweeps ${e.refine.stages.map((s) => s.sweeps).join(' / ')}, mean joint shift ${(1000 * e.refine.meanJointShift).toFixed(1)} mm.`,
    '',
    '| motion | mode | seed | penetration mean / max mm | floating mean / max mm | failed frames | pelvis off the reference at the end |',
    '|---|---|---:|---|---|---|---|',
    ...e.rows.map((r) => `| ${r.motion} | ${r.mode ?? '–'} | ${r.seed ?? '–'} | ${f1(r.penetrationMeanMm)} / ${f1(r.penetrationMaxMm)} | ${f1(r.floatingMeanMm)} / ${f1(r.floatingMaxMm)} | ${r.seed === null ? '–' : r.failedFrames.length ? `${r.failedFrames.length} (from ${r.failedFrames[0]})` : 'none'} | ${r.pelvisOffEnd === null ? '–' : `${r.pelvisOffEnd.toFixed(2)} m`} |`),
    '',
  ];
}

const BEGIN = '<!-- terrain:begin (scripts/eval-terrain.ts) -->';
const END = '<!-- terrain:end -->';

async function main(): Promise<void> {
  const t0 = Date.now();
  const core = await loadCoreNode();
  const bvh = readFileSync(resolve(repoRoot, '.cache/motion/01_03.bvh'), 'utf8');
  const results: Awaited<ReturnType<typeof evaluateCase>>[] = [];
  for (const c of CASES) results.push(await evaluateCase(core, c, bvh));
  const seconds = (Date.now() - t0) / 1000;
  const lines = [
    BEGIN,
    '## Terrain: stairs and box presets',
    '',
    `Made by \`npx tsx scripts/eval-terrain.ts --samples ${samples} --seeds ${seeds.join(',')} --modes ${modes.join(',')} --workers ${workers}\` on ${new Date().toISOString().slice(0, 10)} (${cpus().length} × ${cpus()[0]?.model ?? 'CPU'}), ${seconds.toFixed(0)} s in all.`,
    'Clearance: how far the character\'s collision shapes are above the scene (scene SDF, 256 samples on the longest axis), per frame.',
    'Penetration: max(0, −clearance) over all frames. Floating: max(0, clearance) over the frames in which the input has a slow foot (WHAM-style contact, [metrics.md](metrics.md)).',
    `Tracking: N = ${samples}, Gaussian sampling around the reference (no learned prior), in each control mode ([tracking.md](tracking.md#control-modes)): paper = K = 20, Table 1 gains; robust = K = 400, gains × 2, weights B.`,
    'The tracked rows are the simulated motion, failed frames included; the "before the first failure" rows measure only what was tracked.',
    '',
    ...CASES.flatMap((c, i) => caseSection(c, results[i])),
    END,
  ];
  const mdPath = resolve(repoRoot, 'docs/eval.md');
  const md = existsSync(mdPath) ? readFileSync(mdPath, 'utf8') : '# Evaluation\n';
  const a = md.indexOf(BEGIN);
  const b = md.indexOf(END);
  const section = lines.join('\n');
  const next = a >= 0 && b > a ? md.slice(0, a) + section + md.slice(b + END.length) : md.trimEnd() + '\n\n' + section + '\n';
  writeFileSync(mdPath, next);
  writeFileSync(resolve(repoRoot, 'docs/eval-terrain.json'), JSON.stringify({ samples, seeds, modes, workers, seconds, cases: results }, null, 1) + '\n');
  process.stderr.write(section + '\n');
}

main().catch((e) => {
  process.stderr.write(`eval-terrain: ${(e as Error).stack ?? e}\n`);
  process.exit(1);
});
