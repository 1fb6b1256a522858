// How much the input cleaning (web/src/motion/smooth.ts) takes out of the
// synthetic estimator noise, and how much it changes a clean motion: no
// tracking, only the motions. For each suite window (scripts/eval-suite.ts)
// and noise level, perturbed with several seeds, each setting of the grid
// cleans the noisy window; the table gives the global MPJPE of the SMPL
// joints against the clean window, and their jitter. The setting is chosen
// on the windows that are not held out; the held-out rows only report.
//   npx tsx scripts/smooth-sweep.ts [--seeds 3] [--levels 0,1,2,3]
import { loadCoreNode } from '../web/src/engine/load-node';
import { intIn } from '../web/src/fields';
import { globalMpjpe } from '../web/src/metrics/index';
import { fkAll } from '../web/src/motion/fk';
import { perturbMotion, type PerturbLevel } from '../web/src/motion/perturb';
import { jointJitter, smoothMotion, SMOOTH_DEFAULT, type SmoothOptions } from '../web/src/motion/smooth';
import type { ReferenceMotion } from '../web/src/motion/types';
import { centreOfMassOf } from '../web/src/tracking/reference';
import { parseScriptArgs, scriptCommand } from './args';
import { parseNoiseLevels, SUITE_WINDOWS, windowMotion } from './eval-suite';

const GRID: SmoothOptions[] = [
  { sigmaSeconds: 0, medianSeconds: 0 },
  ...[0, 1 / 30, 0.05].flatMap((medianSeconds) => [1 / 30, 0.05, 0.067, 0.1].map((sigmaSeconds) => ({ sigmaSeconds, medianSeconds }))),
  { sigmaSeconds: 0, medianSeconds: 0.05 },
];

/** Global MPJPE (mm) of the SMPL joints of two motions of the same length (the metrics' definition). */
const mpjpe = (a: ReferenceMotion, b: ReferenceMotion): number =>
  globalMpjpe({ fps: a.fps, frames: a.frames, joints: fkAll(a) }, { fps: b.fps, frames: b.frames, joints: fkAll(b) });

const name = (o: SmoothOptions): string => (o.sigmaSeconds === 0 && o.medianSeconds === 0 ? 'none' : `σ ${(o.sigmaSeconds * 1000).toFixed(0)} ms, median ±${(o.medianSeconds * 1000).toFixed(0)} ms`);

async function main(): Promise<void> {
  const a = parseScriptArgs<{ seeds: string; levels: string }>(
    scriptCommand('npx tsx scripts/smooth-sweep.ts', 'the input cleaning against the synthetic noise, on the suite windows (no tracking)')
      .option('--seeds <n>', 'perturb seeds per window and noise level', '3')
      .option('--levels <list>', 'noise levels (0: clean)', '0,1,2,3'),
    process.argv.slice(2));
  const seeds = intIn('--seeds', a.seeds, 1, 100);
  const levels = parseNoiseLevels(a.levels);
  const core = await loadCoreNode();
  const character = core.buildCharacter();
  const com = centreOfMassOf(character, character.simulate());
  // [setting][level] -> sums over the training windows, and over the held-out ones
  const rows = GRID.map(() => levels.map(() => ({ train: { err: 0, jit: 0, n: 0 }, held: { err: 0, jit: 0, n: 0 } })));
  for (const w of SUITE_WINDOWS) {
    const clean = windowMotion(w, com);
    levels.forEach((level, li) => {
      for (let s = 0; s < (level === 0 ? 1 : seeds); s++) {
        const noisy = level === 0 ? clean : perturbMotion(clean, { level: level as PerturbLevel, seed: w.perturbSeed + 1000 * s }).motion;
        GRID.forEach((o, gi) => {
          const m = o.sigmaSeconds === 0 && o.medianSeconds === 0 ? noisy : smoothMotion(noisy, o);
          const cell = rows[gi][li][w.heldOut ? 'held' : 'train'];
          cell.err += mpjpe(m, clean);
          cell.jit += jointJitter(m);
          cell.n++;
        });
      }
    });
    process.stderr.write(`${w.name} done\n`);
  }
  const cleanJitter = SUITE_WINDOWS.map((w) => jointJitter(windowMotion(w, com)));
  console.log(`clean windows' jitter, mm/frame²: ${SUITE_WINDOWS.map((w, i) => `${w.name} ${cleanJitter[i].toFixed(1)}`).join(', ')}`);
  console.log(`the setting of mocon track --smooth on: ${name(SMOOTH_DEFAULT)}\n`);
  const head = levels.map((l) => `level ${l}: MPJPE mm / jitter (train; held out)`);
  console.log(`| cleaning | ${head.join(' | ')} |`);
  console.log(`|---|${levels.map(() => '---').join('|')}|`);
  GRID.forEach((o, gi) => {
    const cells = rows[gi].map(({ train, held }) => `${(train.err / train.n).toFixed(1)} / ${(train.jit / train.n).toFixed(1)}; ${(held.err / held.n).toFixed(1)} / ${(held.jit / held.n).toFixed(1)}`);
    console.log(`| ${name(o)} | ${cells.join(' | ')} |`);
  });
}

main().catch((e: unknown) => {
  console.error(e instanceof Error ? e.message : e);
  process.exit(1);
});
