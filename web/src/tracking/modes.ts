// Control modes: the character's gains, the cost weights, the failure test
// and the default number of saved states, chosen together because they were
// measured together (docs/tracking.md, "Control modes").
//
// "paper" is the setting of Neural MoCon (Huang et al., CVPR 2022,
// supplementary): Table 1's gains and 20 saved states (Sec. 1), Table 2's
// two simulator substeps per control step, with our default cost. Gaussian sampling fails within the demo's first 3 s
// in 9 of 10 seeds under it.
// "robust" is the one setting measured to track the demo's first 10 s in 10
// of 10 seeds: 400 saved states (lineages that track a little worse now and
// stay balanced later survive the selection), Table 1's gains × 2 (one-leg
// stance), and a cost that weighs the centre of mass and balance over the
// root's orientation, with one MuJoCo step per 1/240 s control step (the
// engine's default: half the work of a sample, the same successes measured,
// docs/experiments/2026-12-20-cheaper-steps.md), Kd in the joints' mass
// and PGS 5 iterations (one factorisation a step instead of two, the feet
// no deeper than 2.4 mm instead of 14.6, the same successes measured,
// docs/experiments/2026-12-25-kd-in-the-mass.md), and Table 1's force limits × 2 (the
// jumps' take-offs, docs/experiments/2026-12-25-windows-and-force-limits.md). It departs from Table 1, Table 2 and the paper's 20 saved
// states, which the paper allows for (Sec. 2: more samples and saved samples
// improve the success rate); every run says which mode made it.
import type { CharacterOptions, CostWeights } from '../engine/core';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS, type TrackSettings } from './tracker';

export const MODE_NAMES = ['paper', 'robust'] as const;
export type ModeName = (typeof MODE_NAMES)[number];
export const DEFAULT_MODE: ModeName = 'robust';

export interface ControlMode {
  /** saved states K when the run does not set its own */
  saved: number;
  /** frames per sampling window when the run does not set its own (TrackSettings.window) */
  window: number;
  /** a frame fails above this cost (Infinity: only a fall fails a frame) */
  costBound: number;
  /** the tracking character's options (docs/character.md) */
  options: CharacterOptions;
  weights: CostWeights;
}

/** The robust mode's stance-foot weight (cost.cc: the planted feet's squared slip over a frame, m²). */
export const ROBUST_STANCE = 20_000;

export const MODES: Readonly<Record<ModeName, ControlMode>> = {
  // Table 2's two MuJoCo steps of 1/480 s per control step (the engine's default is one of 1/240 s)
  paper: { saved: DEFAULT_SETTINGS.saved, window: DEFAULT_SETTINGS.window, costBound: DEFAULT_SETTINGS.costBound, options: { substeps: 2 }, weights: DEFAULT_WEIGHTS },
  robust: {
    saved: 400,
    window: 1,
    // the weights put costs on a larger scale (the CoM term alone is 25 at 0.35 m), so the bound of 25 would fail
    // frames that stand; off, as measured
    costBound: Infinity,
    // force limits × 2: with Table 1's, the ankles (100 N m) sat at their limit through the take-offs of
    // CMU 01_01's jumps and the jumps fell short (docs/experiments/2026-12-25-windows-and-force-limits.md)
    options: { gainScale: 2, forceScale: 2, dampingInMass: true, solverIterations: 5 },
    // weights B, and the stance-foot term: on the suite's training windows it took foot sliding on the
    // tracked windows from 0.18 to 0.10 without a lost run (docs/experiments/2026-12-20-stance-term.md)
    weights: { ...DEFAULT_WEIGHTS, root: 5, com: 200, balance: 5000, stance: ROBUST_STANCE },
  },
};

/** What a session takes from its mode besides the tracker settings. */
export type ModeControl = Pick<ControlMode, 'options' | 'weights'>;

export const isModeName = (v: string): v is ModeName => (MODE_NAMES as readonly string[]).includes(v);

/** What is wrong with a mode name that is not one (the CLI's, the eval's and the app's message). */
export const unknownMode = (v: string): string => `one of ${MODE_NAMES.join(', ')} expected, got '${v}'`;

/** The mode named `v`; an error naming `field` and the known modes otherwise. */
export function modeNamed(v: string, field = 'mode'): ModeName {
  if (!isModeName(v)) throw new Error(`${field}: ${unknownMode(v)}`);
  return v;
}

/**
 * A run's tracker settings under `mode` (what the run sets itself wins;
 * saved states default to the mode's) and the session's character options
 * and cost weights.
 */
export function underMode(
  mode: ModeName, settings: Partial<TrackSettings>,
): { settings: Partial<TrackSettings> } & ModeControl {
  const m = MODES[mode];
  return { settings: { costBound: m.costBound, ...settings, saved: settings.saved ?? m.saved, window: settings.window ?? m.window }, options: m.options, weights: m.weights };
}

/** How a character with options `o` steps, in words (the engine's defaults where `o` is silent). */
export function steppingSummary(o: CharacterOptions): string {
  const steps = o.substeps ?? 1;
  return `${steps} MuJoCo step${steps === 1 ? '' : 's'} per control step, ${o.dampingInMass ? 'Kd in the joints\' mass' : 'Kd as joint damping'}, ` +
    `PGS ${o.solverIterations ?? 10} iterations${o.selfContacts === false ? ', no self-contacts' : ''}`;
}

/** One line saying what a run under `mode` with `saved` states used (the CLI's summary, the app's title). */
export function modeSummary(mode: ModeName, saved: number): string {
  const m = MODES[mode];
  const w = m.weights;
  const fails = Number.isFinite(m.costBound) ? `a frame fails at a fall or above cost ${m.costBound}` : 'only a fall fails a frame';
  return `${mode} (Table 1 gains × ${m.options.gainScale ?? 1}, force limits × ${m.options.forceScale ?? 1}, ${steppingSummary(m.options)}, ${saved} saved states, ` +
    `cost weights pose ${w.pose} root ${w.root} effector ${w.effector} balance ${w.balance} CoM ${w.com}${w.stance ? ` stance ${w.stance}` : ''}, ${fails})`;
}

/** What a run that fell in `mode` could try next (the CLI's and the app's summary); empty when there is nothing to suggest. */
export function fallHint(mode: ModeName, fellAt: number | null): string {
  if (fellAt === null || mode === 'robust') return '';
  return 'the robust mode (400 saved states, gains and force limits × 2, a balance-weighted cost) tracked the demo\'s first 10 s without a fall in 10 of 10 seeds';
}
