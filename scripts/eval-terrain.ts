// Terrain evaluation (issue 9): on the stairs preset with the motion that
// jumps up it (web/src/scene/terrain-motions.ts, CMU 01_01), floating and
// penetration of the input (as the tracker lifts it onto the scene), the
// refined input (docs/scenes.md, "Refinement"), and the simulated results of
// tracking each. Writes the "Terrain" section of docs/eval.md (between its
// markers, the rest of the file untouched) and docs/eval-terrain.json.
//   npx tsx scripts/eval-terrain.ts [--samples 300] [--seeds 1,2] [--workers 2]
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';

import { Scene } from '../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';
import { fkAll } from '../web/src/motion/fk';
import { footContacts, max, mean } from '../web/src/metrics/index';
import { groundOnScene, refineMotion } from '../web/src/refine/index';
import { clearances } from '../web/src/tracking/reference';
import { presetDescription, sceneSdf, STAIRS, type SceneInput } from '../web/src/scene/index';
import { jumpsUpStairs } from '../web/src/scene/terrain-motions';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { trackMotion } from '../web/src/tracking/session';

const { values: args } = parseArgs({
  options: { samples: { type: 'string', default: '300' }, seeds: { type: 'string', default: '1' }, workers: { type: 'string' } },
});
const samples = Number(args.samples);
const seeds = String(args.seeds).split(',').map(Number);
const workers = Number(args.workers ?? availableParallelism());
if (!(Number.isInteger(samples) && samples >= 20) || seeds.some((s) => !Number.isInteger(s)) || !(workers >= 1)) {
  throw new Error('--samples N (>= 20), --seeds a,b,…, --workers N expected');
}

const BEGIN = '<!-- terrain:begin (scripts/eval-terrain.ts) -->';
const END = '<!-- terrain:end -->';

interface Row {
  motion: string;
  seed: number | null;
  penetrationMeanMm: number;
  penetrationMaxMm: number;
  floatingMeanMm: number;
  floatingMaxMm: number;
  failedFrames: number[];
  frames: number;
}

async function main(): Promise<void> {
  const t0 = Date.now();
  const core = await loadCoreNode();
  const scene: SceneInput = { name: 'stairs', description: presetDescription('stairs') };
  const motion = jumpsUpStairs(readFileSync(resolve(repoRoot, '.cache/motion/01_01.bvh'), 'utf8'));
  const input = groundOnScene(core, motion, { scene });
  const refined = refineMotion(core, input, { scene });

  // clearance above the stairs of the character's shapes, one SDF for every motion
  const sc = Scene.create(core, scene.description);
  const ch = core.buildCharacter(undefined, {}, sc);
  const sim = ch.simulate();
  const sdf = sceneSdf(core, sc, [-0.5, -1, STAIRS.start + STAIRS.steps * STAIRS.tread + STAIRS.landing, 1]);
  const nq = ch.description.nq;
  // frames in which a foot should be in contact: the input's slow feet (WHAM-style, docs/metrics.md)
  const contact = footContacts({ fps: 30, frames: input.frames, joints: fkAll(input) });
  const measure = (name: string, seed: number | null, qpos: Float64Array, first: number, failedFrames: number[] = []): Row => {
    const c = clearances(sim, qpos, nq, sdf);
    const pen = Array.from(c, (h) => 1000 * Math.max(0, -h));
    const gaps = Array.from(c, (h, f) => (contact[first + f] ? 1000 * Math.max(0, h) : NaN)).filter((g) => !Number.isNaN(g));
    return {
      motion: name, seed, penetrationMeanMm: mean(pen), penetrationMaxMm: max(pen),
      floatingMeanMm: mean(gaps), floatingMaxMm: max(gaps), failedFrames, frames: c.length,
    };
  };

  const rows: Row[] = [];
  const runs: { seed: number; from: string; seconds: number; hash?: string }[] = [];
  // the reference each tracking run made (the motion lifted onto the stairs): the kinematic rows
  const refQpos = new Map<string, Float64Array>();
  for (const seed of seeds) {
    for (const [from, m] of [['input', input], ['refined', refined.motion]] as const) {
      process.stderr.write(`tracking the ${from} motion, seed ${seed}, N = ${samples} …\n`);
      const { result, reference } = await trackMotion(core, m, spawnNodeWorker, workers, { samples, seed }, { scene });
      refQpos.set(from, reference.qpos);
      rows.push(measure(`tracked from ${from}`, seed, result.qpos, result.first, result.failedFrames));
      // the same before the first failure: after it the character is down or rolled back, not tracking
      const ok = result.failedFrames.length ? result.failedFrames[0] : result.frames;
      if (ok < result.frames && ok > 0) {
        rows.push(measure(`tracked from ${from}, frames ${result.first}–${result.first + ok - 1} (before the first failure)`, seed, result.qpos.subarray(0, ok * result.nq), result.first));
      }
      runs.push({ seed, from, seconds: result.stats.seconds });
    }
  }
  rows.unshift(measure('input (lifted onto the stairs as the tracker does)', null, refQpos.get('input')!, 0), measure('refined (4 stages, Table 4)', null, refQpos.get('refined')!, 0));
  sdf.free();
  sim.free();
  ch.free();
  sc.free();

  const f1 = (v: number): string => (Number.isFinite(v) ? v.toFixed(1) : '–');
  const seconds = (Date.now() - t0) / 1000;
  const contactFrames = contact.reduce((a, b) => a + b, 0);
  const lines = [
    BEGIN,
    '## Terrain: stairs preset',
    '',
    `Made by \`npx tsx scripts/eval-terrain.ts --samples ${samples} --seeds ${seeds.join(',')} --workers ${workers}\` on ${new Date().toISOString().slice(0, 10)} (${cpus().length} × ${cpus()[0]?.model ?? 'CPU'}), ${seconds.toFixed(0)} s in all.`,
    `Motion: \`jumpsUpStairs\` (CMU 01_01, two forward jumps, the first onto step 3, the second onto the landing; [scenes.md](scenes.md)), ${input.frames} frames at 30 Hz.`,
    'Clearance: how far the character\'s collision shapes are above the stairs (scene SDF, 256 samples on the longest axis), per frame.',
    `Penetration: max(0, −clearance) over all frames. Floating: max(0, clearance) over the ${contactFrames} frames in which the input has a slow foot (WHAM-style contact, [metrics.md](metrics.md)).`,
    `Refinement: ${refined.seconds.toFixed(1)} s, sweeps ${refined.stages.map((s) => s.sweeps).join(' / ')}, mean joint shift ${(1000 * refined.meanJointShift).toFixed(1)} mm. Tracking: N = ${samples}, K = 20, Gaussian sampling around the reference (no learned prior).`,
    '',
    '| motion | seed | penetration mean / max mm | floating mean / max mm | failed frames |',
    '|---|---:|---|---|---|',
    ...rows.map((r) => `| ${r.motion} | ${r.seed ?? '–'} | ${f1(r.penetrationMeanMm)} / ${f1(r.penetrationMaxMm)} | ${f1(r.floatingMeanMm)} / ${f1(r.floatingMaxMm)} | ${r.seed === null ? '–' : r.failedFrames.length ? `${r.failedFrames.length} (from ${r.failedFrames[0]})` : 'none'} |`),
    '',
    'The tracked rows are the simulated motion, failed frames included: with N = 300 Gaussian samples the character does not make the first jump (frames ≈ 30–40) and the tracker marks the rest of the clip failed; the "before the first failure" rows measure only what it tracked.',
    END,
  ];
  const mdPath = resolve(repoRoot, 'docs/eval.md');
  const md = existsSync(mdPath) ? readFileSync(mdPath, 'utf8') : '# Evaluation\n';
  const a = md.indexOf(BEGIN);
  const b = md.indexOf(END);
  const section = lines.join('\n');
  const next = a >= 0 && b > a ? md.slice(0, a) + section + md.slice(b + END.length) : md.trimEnd() + '\n\n' + section + '\n';
  writeFileSync(mdPath, next);
  writeFileSync(resolve(repoRoot, 'docs/eval-terrain.json'), JSON.stringify({ samples, seeds, workers, seconds, refine: { seconds: refined.seconds, stages: refined.stages, meanJointShift: refined.meanJointShift }, runs, rows }, null, 1) + '\n');
  process.stderr.write(section + '\n');
}

main().catch((e) => {
  process.stderr.write(`eval-terrain: ${(e as Error).stack ?? e}\n`);
  process.exit(1);
});
