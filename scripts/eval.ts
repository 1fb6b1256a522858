// npm run eval: tracking quality over seeds and sample budgets, with the
// shared metrics, written to docs/eval.md and docs/eval.json.
//   npm run eval                       full run: demo clip, 10 s, 10 seeds, N = 1000
//   npm run eval -- --quick            a small run (npm test runs it), into .cache/eval-quick/
//   npm run eval -- --seeds 3 --samples 1000,250 --frames 0:149 --workers 2
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';

import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';
import { successRate } from '../web/src/metrics/index';
import { demoMotion, DEMO_FRAMES } from '../web/src/motion/demo';
import { evaluateTracking } from '../web/src/tracking/evaluate';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { trackMotion } from '../web/src/tracking/session';
import { DEFAULT_SETTINGS, resultHash } from '../web/src/tracking/tracker';

const { values: args } = parseArgs({
  options: {
    quick: { type: 'boolean', default: false },
    seeds: { type: 'string' },
    samples: { type: 'string' },
    frames: { type: 'string' },
    workers: { type: 'string' },
    out: { type: 'string' },
  },
});

const quick = args.quick ?? false;
const seeds = Number(args.seeds ?? (quick ? 2 : 10));
const budgets = (args.samples ?? (quick ? '60' : String(DEFAULT_SETTINGS.samples))).split(',').map(Number);
const [first, last] = (args.frames ?? (quick ? '0:15' : '0:299')).split(':').map(Number);
const workers = Number(args.workers ?? availableParallelism());
const outBase = resolve(repoRoot, args.out ?? (quick ? '.cache/eval-quick/eval' : 'docs/eval'));
for (const [name, v] of Object.entries({ seeds, first, last, workers })) {
  if (!Number.isInteger(v) || v < 0) throw new Error(`--${name}: expected a non-negative integer, got ${v}`);
}
if (budgets.some((b) => !Number.isInteger(b) || b < 1)) throw new Error(`--samples: expected comma-separated positive integers, got ${args.samples}`);

interface Run {
  clip: string;
  method: string;
  samples: number;
  seed: number;
  success: boolean;
  failedFrames: number[];
  frames: number;
  seconds: number;
  samplesPerSecond: number;
  retries: number;
  hash: string;
  mpjpeMm: number;
  paMpjpeMm: number;
  globalMpjpeMm: number;
  accelErrorMmPerFrame2: number | null;
  output: { penetrationMeanMm: number; penetrationMaxMm: number; floatingMeanMm: number | null; skating: number | null; jitter: number | null };
  input: { penetrationMeanMm: number; penetrationMaxMm: number; floatingMeanMm: number | null; skating: number | null; jitter: number | null };
}

async function main(): Promise<void> {
  const core = await loadCoreNode();
  const clip = 'demo (Boxing_Toes.bvh, source frames ' + `${DEMO_FRAMES.start}–${DEMO_FRAMES.end})`;
  const motion = demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8'));
  const character = core.buildCharacter();
  const sim = character.simulate();
  const runs: Run[] = [];
  const t0 = performance.now();
  for (const samples of budgets) {
    for (let seed = 1; seed <= seeds; seed++) {
      const { result, reference } = await trackMotion(core, motion, spawnNodeWorker, workers, { samples, seed, first, last });
      const r = evaluateTracking(result, reference, sim);
      const plaus = (p: typeof r.output) => ({
        penetrationMeanMm: p.penetration.meanMm, penetrationMaxMm: p.penetration.maxMm, floatingMeanMm: p.floating.meanMm,
        skating: p.footSkating?.ratio ?? null, jitter: p.jitterMmPerFrame2,
      });
      const run: Run = {
        clip, method: 'Gaussian sampling (SAMCON)', samples, seed, success: result.success, failedFrames: result.failedFrames,
        frames: result.frames, seconds: result.stats.seconds, samplesPerSecond: result.stats.samplesEvaluated / result.stats.seconds,
        retries: result.stats.retries, hash: await resultHash(result),
        mpjpeMm: r.accuracy.mpjpeMm, paMpjpeMm: r.accuracy.paMpjpeMm, globalMpjpeMm: r.accuracy.globalMpjpeMm,
        accelErrorMmPerFrame2: r.accuracy.accelErrorMmPerFrame2, output: plaus(r.output), input: plaus(r.reference),
      };
      runs.push(run);
      process.stderr.write(
        `N=${samples} seed ${seed}: ${run.success ? 'success' : `failed at ${run.failedFrames.slice(0, 5).join(', ')}`}, ` +
          `MPJPE ${run.mpjpeMm.toFixed(1)} mm, max penetration ${run.output.penetrationMaxMm.toFixed(1)} mm, ${run.seconds.toFixed(0)} s\n`,
      );
    }
  }
  const seconds = (performance.now() - t0) / 1000;
  sim.free();
  character.free();

  const mean = (xs: number[]): number => xs.reduce((a, b) => a + b, 0) / Math.max(1, xs.length);
  const fmt = (x: number | null | undefined, d = 1): string => (x === null || x === undefined || !Number.isFinite(x) ? '–' : x.toFixed(d));
  const command = `npm run eval --${quick ? ' --quick' : ''} --seeds ${seeds} --samples ${budgets.join(',')} --frames ${first}:${last} --workers ${workers}`;
  const lines = [
    '# Evaluation',
    '',
    `Made by \`${command}\` on ${new Date().toISOString().slice(0, 10)} (${cpus().length} × ${cpus()[0]?.model ?? 'CPU'}), ${seconds.toFixed(0)} s in all.`,
    `Clip: ${clip}, frames ${first}–${last} at 30 Hz (${((last - first) / 30).toFixed(1)} s). Metrics: [metrics.md](metrics.md); a run succeeds when no frame failed (fall or cost bound, after retries: [tracking.md](tracking.md)).`,
    '',
    '## Success and accuracy',
    '',
    '| method | samples | success rate (95 % CI) | MPJPE mm | PA-MPJPE mm | global MPJPE mm | accel error mm/frame² | samples/s | s per run |',
    '|---|---:|---|---:|---:|---:|---:|---:|---:|',
  ];
  for (const samples of budgets) {
    const rs = runs.filter((r) => r.samples === samples);
    const sr = successRate(rs.map((r) => r.success));
    lines.push(
      `| ${rs[0].method} | ${samples} | ${sr.successes}/${sr.trials} = ${(100 * sr.rate).toFixed(0)} % (${(100 * sr.ci95.low).toFixed(0)}–${(100 * sr.ci95.high).toFixed(0)} %) | ` +
        `${fmt(mean(rs.map((r) => r.mpjpeMm)))} | ${fmt(mean(rs.map((r) => r.paMpjpeMm)))} | ${fmt(mean(rs.map((r) => r.globalMpjpeMm)))} | ` +
        `${fmt(mean(rs.map((r) => r.accelErrorMmPerFrame2 ?? NaN)), 2)} | ${fmt(mean(rs.map((r) => r.samplesPerSecond)), 0)} | ${fmt(mean(rs.map((r) => r.seconds)), 0)} |`,
    );
  }
  lines.push(
    '',
    '## Physical plausibility, input vs output',
    '',
    'Lowest point of the character\'s geometry per frame (the input posed kinematically on the same body); means over runs.',
    '',
    '| samples | motion | penetration mean / max mm | floating mean mm | foot skating | jitter mm/frame² |',
    '|---:|---|---|---:|---:|---:|',
  );
  for (const samples of budgets) {
    const rs = runs.filter((r) => r.samples === samples);
    for (const which of ['input', 'output'] as const) {
      const p = rs.map((r) => r[which]);
      lines.push(
        `| ${samples} | ${which} | ${fmt(mean(p.map((x) => x.penetrationMeanMm)))} / ${fmt(Math.max(...p.map((x) => x.penetrationMaxMm)))} | ` +
          `${fmt(mean(p.map((x) => x.floatingMeanMm ?? NaN)))} | ${fmt(mean(p.map((x) => x.skating ?? NaN)), 3)} | ${fmt(mean(p.map((x) => x.jitter ?? NaN)), 2)} |`,
      );
    }
  }
  lines.push('', '## Runs', '', '| samples | seed | result | MPJPE mm | max penetration mm | retries | result hash |', '|---:|---:|---|---:|---:|---:|---|');
  for (const r of runs) {
    lines.push(
      `| ${r.samples} | ${r.seed} | ${r.success ? 'success' : `failed at ${r.failedFrames.slice(0, 4).join(', ')}${r.failedFrames.length > 4 ? ', …' : ''}`} | ` +
        `${fmt(r.mpjpeMm)} | ${fmt(r.output.penetrationMaxMm)} | ${r.retries} | \`${r.hash.slice(0, 16)}\` |`,
    );
  }
  mkdirSync(resolve(outBase, '..'), { recursive: true });
  writeFileSync(`${outBase}.md`, lines.join('\n') + '\n');
  writeFileSync(`${outBase}.json`, JSON.stringify({ command, clip, first, last, seeds, budgets, workers, seconds, runs }, null, 1));
  process.stdout.write(lines.join('\n') + `\n\nwritten to ${outBase}.md and .json\n`);
}

main().catch((e) => {
  process.stderr.write(`eval: ${e instanceof Error ? e.message : String(e)}\n`);
  process.exit(1);
});
