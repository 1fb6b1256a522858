// The suite of npm run eval -- --suite: windows of the real motion the repo
// has (.cache/motion, scripts/fetch-motion-data.sh: 10 s of the BVH files,
// DeepMimic's clips looped or whole, docs/motion.md) and the lift leg,
// each tracked clean and with the synthetic estimator noise of
// web/src/motion/perturb.ts, and its table: window × method × noise level,
// input beside output. Held-out windows are never used to tune the tracker
// or to train the prior (tests/unit/eval-suite.test.ts holds them apart from
// the other windows, the demo's span and scripts/train.sh's spans).
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { repoRoot } from '../web/src/engine/load-node';
import { readMotion } from '../web/src/motion/index';
import { LIFT_LEG, liftLegFromBvh } from '../web/src/motion/lift-leg';
import { perturbMotion, PERTURB_LEVELS, type PerturbLevel } from '../web/src/motion/perturb';
import { loopMotion, resample, trim } from '../web/src/motion/process';
import type { CentreOfMass, ReferenceMotion } from '../web/src/motion/types';
import { fmt, groupRuns, mean, rateText, type Run, type Unavailable } from './eval-report';

/** A window's length: 10 s at the tracker's 30 Hz (the BVH files' windows, the looped DeepMimic walk and run). */
export const WINDOW_FRAMES = 300;
/** The looped DeepMimic walker cycles: 5 s. */
const WALKER_FRAMES = 150;

/** Under .cache/motion; deepmimic/: pybullet 3.2.7's humanoid3d clips (pybullet_data/data/motions/). */
export const SUITE_FILES = [
  '01_01.bvh', '01_03.bvh', 'Boxing_Toes.bvh',
  'deepmimic/humanoid3d_walk.txt', 'deepmimic/humanoid3d_run.txt', 'deepmimic/humanoid3d_jump.txt', 'deepmimic/humanoid3d_kick.txt',
  'deepmimic/humanoid3d_punch.txt', 'deepmimic/humanoid3d_spin.txt', 'deepmimic/humanoid3d_spinkick.txt', 'deepmimic/humanoid3d_dance_a.txt',
  'deepmimic/walker/0walk_forward.txt', 'deepmimic/walker/turn_left0.txt', 'deepmimic/walker/turn_right1.txt',
] as const;
export type SuiteFile = (typeof SUITE_FILES)[number];

export interface SuiteWindow {
  name: string;
  /** the motion file (.cache/motion), or 'lift-leg' for the made motion (web/src/motion/lift-leg.ts) */
  source: SuiteFile | 'lift-leg';
  /** first frame of the file as readMotion reads it (a held T-pose trimmed), resampled to 30 Hz */
  start: number;
  frames: number;
  /** a DeepMimic "wrap" clip repeated (process.ts loopMotion) to start + frames, then resampled */
  loop?: true;
  kind: string;
  /** never used to tune the tracker or to train the prior */
  heldOut: boolean;
  /** seed of the window's noise (perturb), fixed so that every run of the suite tracks the same noisy input */
  perturbSeed: number;
  what: string;
}

/**
 * The windows, fixed. The repo's files have jumping (01_01), walking
 * (01_03's spans on the ground: it climbs equipment the scene lacks at
 * 4–11 s and 21–26 s) and boxing (Boxing_Toes until its fall at 23 s); the
 * lift leg stands on one leg. 01_01 and most of 01_03 and Boxing_Toes train
 * the prior (scripts/train.sh), and the tracker was tuned on the demo
 * (Boxing_Toes 30 Hz frames 60–510) and the lift leg; what is left is 01_03
 * after its second climb, held out. DeepMimic's upright clips (those that need
 * no hands or back on the floor: not backflip, cartwheel, crawl, roll, the
 * getups) add walking and running cycles looped to 10 s, the walker's turning
 * cycles looped to 5 s, and jumps, kicks, punches, a spin and a dance at their
 * own length; the run, a right turn and the kick are held out (no clip trains
 * the prior, and none of the others is their mirror image).
 */
const dm = (name: string, file: string, frames: number, kind: string, heldOut: boolean, perturbSeed: number, what: string, loop = false): SuiteWindow => ({
  name, source: `deepmimic/${file}` as SuiteFile, start: 0, frames, kind, heldOut, perturbSeed, what, ...(loop ? { loop: true as const } : {}),
});
export const SUITE_WINDOWS: readonly SuiteWindow[] = [
  { name: '01_01-a', source: '01_01.bvh', start: 0, frames: WINDOW_FRAMES, kind: 'jumping', heldOut: false, perturbSeed: 1, what: 'CMU 01_01 0–10 s: stands, jumps forward, turns' },
  { name: '01_01-b', source: '01_01.bvh', start: 330, frames: WINDOW_FRAMES, kind: 'jumping', heldOut: false, perturbSeed: 2, what: 'CMU 01_01 11–21 s: jumps forward, turns' },
  { name: '01_03-walk', source: '01_03.bvh', start: 810, frames: WINDOW_FRAMES, kind: 'walking', heldOut: true, perturbSeed: 3, what: 'CMU 01_03 27–37 s: walks about on the ground' },
  { name: 'boxing-a', source: 'Boxing_Toes.bvh', start: 60, frames: WINDOW_FRAMES, kind: 'boxing', heldOut: false, perturbSeed: 4, what: "Boxing_Toes 2–12 s: the demo's first 10 s" },
  { name: 'boxing-b', source: 'Boxing_Toes.bvh', start: 390, frames: WINDOW_FRAMES, kind: 'boxing', heldOut: false, perturbSeed: 5, what: 'Boxing_Toes 13–23 s: boxing, up to the fall' },
  { name: 'lift-leg', source: 'lift-leg', start: 0, frames: Math.round(LIFT_LEG.keyframes[LIFT_LEG.keyframes.length - 1].t * LIFT_LEG.fps) + 1, kind: 'one-leg stance', heldOut: false, perturbSeed: 6, what: `weight onto the left foot, right leg raised and lowered (${LIFT_LEG.keyframes[LIFT_LEG.keyframes.length - 1].t} s, web/src/motion/lift-leg.ts)` },
  dm('deepmimic-walk', 'humanoid3d_walk.txt', WINDOW_FRAMES, 'walking', false, 7, 'DeepMimic walk: its 1.27 s cycle (1.24 m, 7° left a cycle) looped to 10 s', true),
  dm('deepmimic-run', 'humanoid3d_run.txt', WINDOW_FRAMES, 'running', true, 8, 'DeepMimic run: its 0.80 s cycle (2.85 m, 5° right a cycle) looped to 10 s', true),
  dm('walker-0walk_forward', 'walker/0walk_forward.txt', WALKER_FRAMES, 'walking', false, 9, 'DeepMimic walker, walking forward: its 1.23 s cycle looped to 5 s', true),
  dm('walker-turn_left0', 'walker/turn_left0.txt', WALKER_FRAMES, 'turning', false, 10, 'DeepMimic walker, walking in a left turn (30° a 1.23 s cycle) looped to 5 s', true),
  dm('walker-turn_right1', 'walker/turn_right1.txt', WALKER_FRAMES, 'turning', true, 11, 'DeepMimic walker, walking in a right turn (53° a 1.23 s cycle) looped to 5 s', true),
  dm('deepmimic-jump', 'humanoid3d_jump.txt', 54, 'jumping', false, 12, 'DeepMimic jump: a standing jump 1.1 m forward, the whole 1.77 s clip'),
  dm('deepmimic-kick', 'humanoid3d_kick.txt', 47, 'kicking', true, 13, 'DeepMimic kick: a kick with the right leg, the whole 1.53 s clip'),
  dm('deepmimic-punch', 'humanoid3d_punch.txt', 65, 'boxing', false, 14, 'DeepMimic punch: steps and punches, the whole 2.13 s clip'),
  dm('deepmimic-spin', 'humanoid3d_spin.txt', 133, 'turning', false, 15, 'DeepMimic spin: turns on the spot, the whole 4.42 s clip'),
  dm('deepmimic-spinkick', 'humanoid3d_spinkick.txt', 39, 'kicking', false, 16, 'DeepMimic spinkick: a turning kick, the whole 1.28 s clip'),
  dm('deepmimic-dance_a', 'humanoid3d_dance_a.txt', 49, 'dance', false, 17, 'DeepMimic dance_a: dance steps, the whole 1.62 s clip'),
];

/** Noise levels of the suite: clean, and level 2 (about 2 cm and 5°). */
export const SUITE_NOISE: readonly number[] = [0, 2];

const motionPath = (file: string): string => resolve(repoRoot, '.cache/motion', file);

/**
 * A motion file as the suite reads it: as the CLI and the app read it (the
 * T-pose a take starts with trimmed: CMU's 01_01 and 01_03 hold it for one
 * frame, and a run that starts on it falls within a second), at 30 Hz;
 * DeepMimic's clips with their foot contacts kept (--contacts: copied onto
 * SMPL's legs their planted feet slide 63–274 mm/s, kept 13–134, on the
 * DeepMimic skeleton 20–195; docs/motion.md). `loopTo`: a looping clip
 * repeated at its own rate to cover that many 30 Hz frames.
 */
export function suiteFileMotion(file: SuiteFile, loopTo?: number): ReferenceMotion {
  const m = readMotion(readFileSync(motionPath(file)), file, { keepCalibration: false, ...(file.startsWith('deepmimic/') ? { bvh: { contacts: true } } : {}) });
  return resample(loopTo === undefined ? m : loopMotion(m, Math.ceil(((loopTo - 1) * m.fps) / 30) + 1), 30);
}

/** The window's clean motion (`com`: the character's centre of mass, which the lift leg is made to balance). */
export function windowMotion(w: SuiteWindow, com: CentreOfMass): ReferenceMotion {
  const m = w.source === 'lift-leg' ? liftLegFromBvh(readFileSync(motionPath('Boxing_Toes.bvh'), 'utf8'), com) : suiteFileMotion(w.source, w.loop ? w.start + w.frames : undefined);
  if (w.start + w.frames > m.frames) throw new Error(`suite window ${w.name}: frames ${w.start}–${w.start + w.frames - 1} are past the end of ${w.source} (${m.frames} frames at 30 Hz)`);
  return trim(m, w.start, w.start + w.frames);
}

/** A window at a noise level, as npm run eval tracks it (a clip: name, description, frames, load). */
export interface SuiteClip {
  name: string;
  description: string;
  frames: [number, number];
  load: (com: CentreOfMass) => ReferenceMotion;
  /** the clean window a noisy clip was made from; null for the clean clip */
  truth: ((com: CentreOfMass) => ReferenceMotion) | null;
  window: SuiteWindow;
  noise: number;
}

export const suiteClipName = (w: SuiteWindow, noise: number): string => (noise === 0 ? w.name : `${w.name}+noise${noise}`);

/** The --noise list: levels 0 (clean) and those of perturb. */
export function parseNoiseLevels(v: string): number[] {
  const levels = v.split(',').map((s) => s.trim());
  const allowed = ['0', ...PERTURB_LEVELS.map(String)];
  for (const l of levels) if (!allowed.includes(l)) throw new Error(`--noise: expected levels from ${allowed.join(', ')}, e.g. 0,2, got '${v}'`);
  if (new Set(levels).size !== levels.length) throw new Error(`--noise: a level is named twice in '${v}'`);
  return levels.map(Number);
}

/** The suite's clips: windows (all, or those named) × noise levels, windows outermost. */
export function suiteClips(names: readonly string[] | null, noise: readonly number[]): SuiteClip[] {
  const windows = names === null ? SUITE_WINDOWS : names.map((n) => {
    const w = SUITE_WINDOWS.find((x) => x.name === n);
    if (!w) throw new Error(`--clips: unknown suite window '${n}' (expected ${SUITE_WINDOWS.map((x) => x.name).join(', ')})`);
    return w;
  });
  return windows.flatMap((w) => noise.map((level) => ({
    name: suiteClipName(w, level),
    description: `${w.kind}${w.heldOut ? ', **held out**' : ''}: ${w.what}; ${w.source === 'lift-leg' ? 'the made motion' : `${w.source}${w.loop ? ' looped' : ''} 30 Hz frames ${w.start}–${w.start + w.frames - 1}`}` +
      (level === 0 ? ', clean' : `, perturb level ${level}, seed ${w.perturbSeed}`),
    frames: [0, w.frames - 1] as [number, number],
    load: (com: CentreOfMass) => {
      const clean = windowMotion(w, com);
      return level === 0 ? clean : perturbMotion(clean, { level: level as PerturbLevel, seed: w.perturbSeed }).motion;
    },
    truth: level === 0 ? null : (com: CentreOfMass) => windowMotion(w, com),
    window: w,
    noise: level,
  })));
}

const pair = (rs: readonly Run[], value: (p: Run['input']) => number | null, digits: number, max = false): string => {
  const side = (which: 'input' | 'output'): string => {
    const v = rs.map((r) => value(r[which])).filter((x): x is number => x !== null && Number.isFinite(x));
    return v.length ? fmt(max ? Math.max(...v) : mean(v), digits) : '–';
  };
  return `${side('input')} → ${side('output')}`;
};

/**
 * The suite's tables: success per noise level (all windows and the held-out
 * ones), then one row per window × method × budget × noise level with the
 * one success rule (result.success), accuracy, and plausibility as input →
 * output (the input is the motion tracked: the noisy one at a noise level).
 */
export function suiteTables(runs: readonly Run[], clips: readonly SuiteClip[], unavailable: readonly Unavailable[]): string[] {
  const clipOf = (name: string): SuiteClip => {
    const c = clips.find((x) => x.name === name);
    if (!c) throw new Error(`suite table: run of unknown clip '${name}'`);
    return c;
  };
  const lines: string[] = unavailable.map((u) => `**${u.method} was not run: ${u.reason}.**`);
  if (unavailable.length) lines.push('');
  lines.push('### Success per noise level', '', '| noise level | windows | success rate (95 % CI) | held out: success rate (95 % CI) |', '|---:|---:|---|---|');
  for (const level of [...new Set(clips.map((c) => c.noise))]) {
    const rs = runs.filter((r) => clipOf(r.clip).noise === level);
    const held = rs.filter((r) => clipOf(r.clip).window.heldOut);
    const windows = new Set(rs.map((r) => clipOf(r.clip).window.name)).size;
    lines.push(`| ${level} | ${windows} | ${rs.length ? rateText(rs.map((r) => r.success)) : '–'} | ${held.length ? rateText(held.map((r) => r.success)) : '–'} |`);
  }
  lines.push(
    '',
    '### Per window, method and noise level',
    '',
    'MPJPE (root-relative) and joint-angle error against the input tracked, and at a noise level the MPJPE against the clean window the noisy input was made from; ' +
      'max penetration is the max over runs, the rest means over runs; input → output.',
    '',
    '| window | kind | held out | method | samples | noise | success (95 % CI) | MPJPE mm | MPJPE to clean mm | joint angle ° | max penetration mm | foot sliding | jitter mm/frame² |',
    '|---|---|---|---|---:|---:|---|---:|---:|---:|---|---|---|',
  );
  for (const g of groupRuns(runs)) {
    const c = clipOf(g.clip);
    const rs = g.runs;
    const angles = rs.map((r) => r.jointAngleDeg).filter((x): x is number => x !== null);
    const truth = rs.map((r) => r.truthMpjpeMm).filter((x): x is number => x !== null);
    lines.push(
      `| ${c.window.name} | ${c.window.kind} | ${c.window.heldOut ? 'yes' : 'no'} | ${g.method} | ${g.samples} | ${c.noise} | ${rateText(rs.map((r) => r.success))} | ` +
        `${fmt(mean(rs.map((r) => r.mpjpeMm)))} | ${truth.length ? fmt(mean(truth)) : '–'} | ${angles.length ? fmt(mean(angles)) : '–'} | ${pair(rs, (p) => p.penetrationMaxMm, 1, true)} | ` +
        `${pair(rs, (p) => p.skating, 3)} | ${pair(rs, (p) => p.jitter, 2)} |`,
    );
  }
  return lines;
}
