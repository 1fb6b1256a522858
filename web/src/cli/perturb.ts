// `mocon perturb IN OUT --level 1|2|3 --seed S`: a motion with synthetic
// estimator-like noise (motion/perturb.ts, docs/metrics.md "Perturbed inputs"),
// and what it measured on the result.
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';

import type { Command } from 'commander';

import { intIn } from '../fields';
import { jitter } from '../metrics/plausibility';
import { demoMotion } from '../motion/demo';
import { fkAll } from '../motion/fk';
import { formatOf, writeMotion } from '../motion/index';
import { PERTURB_LEVELS, perturbationStats, perturbMotion, type PerturbLevel, type PerturbationStats } from '../motion/perturb';
import { motionOptions, readInput, readReport, type MotionCliOptions } from './motion-options';
import { DEMO, demoBvhPath } from './track';

interface PerturbCliOptions extends MotionCliOptions {
  level: string;
  seed: string;
  json?: boolean;
}

/** The level and seed of the CLI strings, checked; the error names the option. */
export function perturbArgs(o: { level: string; seed: string }): { level: PerturbLevel; seed: number } {
  const level = Number(o.level);
  if (!(PERTURB_LEVELS as readonly number[]).includes(level) || !/^\d$/.test(o.level)) {
    throw new Error(`--level must be one of ${PERTURB_LEVELS.join(', ')}, got '${o.level}'`);
  }
  return { level: level as PerturbLevel, seed: intIn('--seed', o.seed, 0, 0xffffffff) };
}

export interface PerturbResult {
  input: string;
  output: string;
  level: PerturbLevel;
  seed: number;
  frames: number;
  fps: number;
  spikes: number[];
  spikeFrames: number[];
  stats: PerturbationStats;
  /** joint jitter (metrics jitter, mm/frame² at the motion's own rate) of the input and of the output; null under 3 frames */
  jitter: { input: number; output: number } | null;
  /** how the input was read and what looks wrong in it (CLI read notes) */
  read: string;
}

/** Reads IN, perturbs it, writes OUT; nothing is written when any step fails. */
export function perturbFile(input: string, output: string, o: PerturbCliOptions): PerturbResult {
  const outFormat = formatOf(output);
  const { level, seed } = perturbArgs(o);
  let bytes = new Uint8Array(0);
  // 'demo': the app's demo, which its "test with noise" control perturbs as this does (seed APP_NOISE_SEED)
  const demo = input === DEMO ? () => demoMotion(readFileSync(demoBvhPath(), 'utf8')) : null;
  try {
    if (!demo) bytes = readFileSync(input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  const clean = readInput(bytes, basename(input), o, demo);
  const p = perturbMotion(clean, { level, seed });
  const stats = perturbationStats(clean, p.motion, p.spikeFrames);
  const jitterOf = (m: typeof clean): number => jitter({ fps: m.fps, frames: m.frames, joints: fkAll(m) });
  const jit = clean.frames >= 3 ? { input: jitterOf(clean), output: jitterOf(p.motion) } : null;
  writeFileSync(output, writeMotion(p.motion, outFormat));
  return { input, output, level, seed, frames: clean.frames, fps: clean.fps, spikes: p.spikes, spikeFrames: p.spikeFrames, stats, jitter: jit, read: readReport(clean) };
}

const f = (x: number, d = 2): string => x.toFixed(d);

export function perturbText(r: PerturbResult): string {
  const s = r.stats;
  return [
    `${r.input} → ${r.output}: level ${r.level}, seed ${r.seed}, ${r.frames} frames at ${+r.fps.toFixed(3)} Hz`,
    `  joint rotation error ${f(s.jointRmsDeg)}° RMS (spike frames excluded); autocorrelation ${f(s.correlation.lag01)} at 0.1 s, ${f(s.correlation.lag05)} at 0.5 s`,
    `  root jitter σ ${s.rootJitter.map((v) => f(100 * v)).join(' / ')} cm (x / y / z); height offset ${s.heightOffset >= 0 ? '+' : ''}${f(100 * s.heightOffset)} cm`,
    `  spikes: ${r.spikes.length} (${f((r.spikes.length * r.fps) / r.frames)}/s) over ${r.spikeFrames.length} frame(s)${s.spikeJointRmsDeg === null ? '' : `, joint error ${f(s.spikeJointRmsDeg, 1)}° RMS there`}; they begin at frames ${r.spikes.join(' ') || '(none)'}`,
    ...(r.jitter ? [`  joint jitter ${f(r.jitter.input)} → ${f(r.jitter.output)} mm/frame² (at ${+r.fps.toFixed(3)} Hz)`] : []),
    ...(r.read ? [r.read] : []),
  ].join('\n');
}

export function registerPerturb(program: Command): void {
  motionOptions(program
    .command('perturb')
    .description('add synthetic estimator-like noise to a motion (ours, not a real estimator\'s; docs/metrics.md "Perturbed inputs"); prints the figures it measured')
    .argument('<in>', "input motion (.npz, .json, .bvh), or 'demo' for the app's demo motion")
    .argument('<out>', 'output motion (.npz, .json, .bvh)')
    .requiredOption('--level <n>', `noise level: ${PERTURB_LEVELS.join(', ')} (2: about 2 cm root jitter and 5° per joint; 1 half, 3 double)`)
    .option('--seed <n>', 'noise seed (an integer; the same seed gives the same file)', '1')
    .option('--json', 'print the result as JSON'))
    .action((input: string, output: string, options: PerturbCliOptions) => {
      const r = perturbFile(input, output, options);
      console.log(options.json ? JSON.stringify(r, null, 2) : perturbText(r));
    });
}
