// `mocon track IN --out OUT`: physics-based tracking of a motion file in
// Node, on worker_threads (the same engine and tracker as the browser).
import { readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { basename, resolve } from 'node:path';

import { SingleBar } from 'cli-progress';
import type { Command } from 'commander';

import { frameRange, intIn, numberIn } from '../fields';
import { withGracefulStop } from './interrupt';
import { loadCoreNode, repoRoot } from '../engine/load-node';
import { DEMO_FILE, demoMotion } from '../motion/demo';
import { formatOf } from '../motion/index';
import { motionOptions, readReport, smoothOption, trackInput, type MotionCliOptions } from './motion-options';
import { encodeResult } from '../tracking/export';
import { evaluateTracking, fallNote, firstFall, inputBalance, inputBalanceNote, lowestPoints } from '../tracking/evaluate';
import { spawnNodeWorker } from '../tracking/pool-node';
import { trackMotion, type SessionResult } from '../tracking/session';
import { nodePrior } from '../prior/load-node';
import { DEFAULT_MODE, fallHint, MODE_NAMES, MODES, modeNamed, modeSummary, underMode, type ModeControl, type ModeName } from '../tracking/modes';
import { DEFAULT_LINEAGE, DEFAULT_SETTINGS, MAX_LINEAGE, floatsHash, resultHash, type Distribution, type PhysicalMotion, type TrackSettings } from '../tracking/tracker';
import { DEFAULT_FLOOR, FLOOR_RULES, floorRuleNamed, type FloorRule } from '../tracking/reference';
import { runSummary, summaryTable, verdictText } from '../tracking/summary';
import type { TrackingReport } from '../metrics/index';

const FLOOR_TEXT: Record<FloorRule, string> = {
  contact: 'where its feet rest: the median lowest point over its contact frames',
  lowest: 'at its single lowest point over the clip',
};
import { refineChange } from './refine';
import { PRESET_NAMES, sceneFromArg, sceneSummary, type SceneInput } from '../scene/index';
import type { Core } from '../engine/core';
import type { ReferenceMotion } from '../motion/types';

/** `mocon track demo …` tracks the app's built-in demo motion. */
export const DEMO = 'demo';
export const demoBvhPath = (): string => resolve(repoRoot, '.cache/motion', DEMO_FILE);

export interface TrackOptions extends MotionCliOptions {
  out: string; samples: string; seed: string; workers?: string; frames?: string; quiet?: boolean;
  /** --saved; absent: the mode's (paper 20, robust 400) */
  saved?: string;
  /** --mode paper|robust (docs/tracking.md, "Control modes"); absent: the default, robust */
  mode?: string;
  /** --prior [FILE] (true: models/prior.onnx), --no-prior (false), or neither (Gaussian sampling, the default) */
  prior?: string | boolean;
  /** --floor contact|lowest: where the reference stands (reference.ts); absent: contact */
  floor?: string;
  /** --json: the summary as one JSON object on stdout */
  json?: boolean;
  /** --scene stairs|box|slope|FILE.obj|.glb|.gltf; absent: the flat ground */
  scene?: string;
  /** --refine: refine the tracked frames kinematically first (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.5) */
  refine?: boolean;
  /** --lineage RHO: offsets that follow their lineage (Gaussian sampling only); absent: DEFAULT_LINEAGE with Gaussian sampling, else 0 */
  lineage?: string;
  /** --stance W: the weight of the stance-foot cost term (docs/tracking.md, "Cost terms and weights"); absent: the mode's */
  stance?: string;
}

/** --lineage: ρ in [0, MAX_LINEAGE]; absent: `absent`. */
export const parseLineage = (v: string | undefined, absent = 0): number => (v === undefined ? absent : numberIn('--lineage', v, 0, MAX_LINEAGE));

/** --frames "A:B" → [A, B] (inclusive; either side may be empty); absent: every frame. */
export const parseFrames = (v: string | undefined): [number, number] => (v === undefined ? [0, Infinity] : frameRange('--frames', v, { openEnds: true }));

const int = (name: string, v: string, min: number, max: number): number => intIn(`--${name}`, v, min, max);

/**
 * The tracker settings, control mode and worker count of track options,
 * checked (shared with `mocon batch`); `settings` is under the mode already.
 */
export function trackSettings(
  o: Pick<TrackOptions, 'samples' | 'saved' | 'seed' | 'workers' | 'frames' | 'mode' | 'lineage' | 'floor' | 'stance'>, defaultWorkers = availableParallelism(),
  /** the run samples the tracker's Gaussian (its lineage then defaults to DEFAULT_LINEAGE), not a prior */
  gaussian = true,
): { settings: Partial<TrackSettings> & Pick<TrackSettings, 'samples' | 'saved' | 'seed' | 'first' | 'last' | 'floor'>; mode: ModeName; control: ModeControl; workers: number } {
  const mode = modeNamed(o.mode ?? DEFAULT_MODE, '--mode');
  const samples = int('samples', o.samples, 1, 1_000_000);
  const saved = int('saved', o.saved ?? String(MODES[mode].saved), 1, 4096);
  if (saved > samples) throw new Error(`--saved (${saved}) cannot exceed --samples (${samples})`);
  const seed = int('seed', o.seed, 0, 2 ** 31 - 1);
  const workers = int('workers', o.workers ?? String(defaultWorkers), 1, 64);
  const [first, last] = parseFrames(o.frames);
  const lineage = parseLineage(o.lineage, gaussian ? DEFAULT_LINEAGE : 0);
  const floor = floorRuleNamed(o.floor ?? DEFAULT_FLOOR, '--floor');
  const run = underMode(mode, { samples, saved, seed, first, last, lineage, floor });
  const weights = o.stance === undefined ? run.weights : { ...run.weights, stance: numberIn('--stance', o.stance, 0, 1e9) };
  return { settings: { ...run.settings, samples, saved, seed, first, last, lineage, floor }, mode, control: { options: run.options, weights }, workers };
}

/** One tracking session on Node worker threads, with the CLI's progress bar (none when quiet). */
export async function trackWithProgress(
  core: Core, motion: ReferenceMotion, settings: Partial<TrackSettings>, workers: number,
  o: {
    quiet?: boolean; signal?: AbortSignal; label?: string; distribution?: Distribution; scene?: SceneInput | null; refine?: boolean;
    /** the control mode's character options and cost weights (trackSettings) */
    control?: ModeControl;
  } = {},
): Promise<SessionResult> {
  const bar = o.quiet ? null : new SingleBar({
    format: `${o.label ?? 'tracking'} [{bar}] {value}/{total} frames | {fps} frames/s | ETA {eta_formatted} | best cost {cost} | retries {retries}`,
    stream: process.stderr, hideCursor: true,
    // a log file or a pipe gets a plain line every 10 s instead of nothing
    noTTYOutput: true, notTTYSchedule: 10_000,
  });
  let started = false;
  try {
    return await trackMotion(core, motion, spawnNodeWorker, workers, { ...DEFAULT_SETTINGS, ...settings }, {
      signal: o.signal,
      distribution: o.distribution,
      scene: o.scene,
      refine: o.refine,
      options: o.control?.options,
      weights: o.control?.weights,
      onProgress: (p) => {
        if (!started) bar?.start(p.total, 0, { fps: '0.00', cost: '-', retries: 0 });
        started = true;
        bar?.update(p.done, { fps: p.framesPerSecond.toFixed(2), cost: p.bestCost.toFixed(2), retries: p.retries });
      },
    });
  } finally {
    bar?.stop();
  }
}

export async function runTrack(input: string, o: TrackOptions, log: (s: string) => void = (s) => process.stderr.write(s + '\n')): Promise<{ result: PhysicalMotion; hash: string }> {
  const outFormat = formatOf(o.out);
  const { settings, mode, control, workers } = trackSettings(o, availableParallelism(), !o.prior);
  let bytes = new Uint8Array();
  try {
    if (input !== DEMO) bytes = readFileSync(input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  const motion = trackInput(bytes, basename(input), o, input === DEMO ? () => demoMotion(readFileSync(demoBvhPath(), 'utf8')) : null);
  const readLines = readReport(motion);
  if (readLines) log(readLines);

  const core = await loadCoreNode();
  // Before the prior and the pool start: a bad scene stops the run at once, nothing written.
  const scene = o.scene === undefined ? null : await sceneFromArg(core, o.scene, (p) => readFileSync(p));
  const prior = await nodePrior(o.prior);
  if (settings.lineage && prior.distribution) {
    await prior.release();
    throw new Error(`--lineage ${settings.lineage}: applies to Gaussian sampling, not to the prior (${prior.label}), which was trained on offsets drawn afresh each frame: add --no-prior (docs/tracking.md)`);
  }
  const session = await withGracefulStop('stopping after this frame', log, (signal) =>
    trackWithProgress(core, motion, settings, workers, { quiet: o.quiet, signal, distribution: prior.distribution, scene, refine: o.refine, control }))
    .finally(() => prior.release());
  const { result, reference: ref } = session;
  writeFileSync(o.out, encodeResult(session.result, session.reference, outFormat, scene));
  const hash = await resultHash(result);
  const referenceHash = await floatsHash(ref.qpos);
  const fellAt = firstFall(result, ref);
  const hint = result.success || result.cancelled ? '' : fallHint(mode, fellAt);
  // the same character and report as the app's metrics table
  const character = core.buildCharacter(undefined, control.options);
  const sim = character.simulate();
  let report: TrackingReport | null = null;
  let balanceLine = '';
  try {
    const lowest = lowestPoints(result, ref, sim);
    const balance = inputBalance(result, ref, sim);
    if (result.frames >= 3) report = evaluateTracking(result, ref, sim, lowest, balance);
    // the balance test measures against the flat floor z = 0
    if (!scene) balanceLine = `\ninput balance: ${inputBalanceNote(balance)}`;
  } finally {
    sim.free();
    character.free();
  }
  const summary = runSummary(result, report);
  const sampling = `${prior.label}${settings.lineage ? `, offsets following their lineage (ρ ${settings.lineage})` : ''}`;
  log(
    `${verdictText(result)}: ${result.frames} frames` +
      (result.failedFrames.length ? ` | frames given up: ${result.failedFrames.slice(0, 10).join(', ')}${result.failedFrames.length > 10 ? ', …' : ''}${fallNote(fellAt)}` : '') +
      ` | ${summary.seconds.toFixed(1)} s | ${summary.samplesPerSecond.toFixed(0)} samples/s on ${summary.workers} workers | ${summary.retries} retries` +
      ` | ${o.out}\n${summaryTable(summary).join('\n')}\nmode: ${modeSummary(mode, settings.saved)}` +
      (hint ? `\nhint: ${hint}: --mode robust` : '') +
      `\nsampling: ${sampling}\nfloor: ${settings.floor} (${FLOOR_TEXT[settings.floor]})\nscene: ${sceneSummary(scene)}${balanceLine}` +
      (session.refinement ? `\nrefined first (${session.refinement.seconds.toFixed(1)} s): ${refineChange(session.refinement)}` : '') +
      `\nresult hash ${hash}\nreference hash ${referenceHash}`,
  );
  if (o.json) {
    process.stdout.write(JSON.stringify({
      ...summary, fellAt, mode, sampling,
      settings: { ...settings, last: Number.isFinite(settings.last) ? settings.last : null, costBound: Number.isFinite(settings.costBound ?? 0) ? settings.costBound : null },
      scene: scene?.name ?? null, out: o.out, resultHash: hash, referenceHash,
    }) + '\n');
  }
  return { result, hash };
}

/** The tracker options `track` and `batch` share (checked by trackSettings). */
export function trackerOptions(cmd: Command): Command {
  return smoothOption(motionOptions(cmd))
    .option('--samples <n>', 'samples per frame', String(DEFAULT_SETTINGS.samples))
    .option('--saved <k>', `saved start states per frame (default: ${MODE_NAMES.map((m) => `${MODES[m].saved} in ${m} mode`).join(', ')})`)
    .option('--seed <n>', 'random seed', String(DEFAULT_SETTINGS.seed))
    .option('--mode <mode>', `control mode: ${MODE_NAMES.join(' or ')} (docs/tracking.md, "Control modes")`, DEFAULT_MODE)
    .option('--lineage <rho>', `Gaussian sampling: keep this share of the offset that made each start state (0 to ${MAX_LINEAGE}; 0: drawn afresh, the paper's SAMCON; default ${DEFAULT_LINEAGE}, 0 with the prior; docs/tracking.md)`)
    .option('--stance <weight>', `weight of the stance-foot term: the slip of each foot the reference has planted (default: the mode's, ${MODE_NAMES.map((m) => `${MODES[m].weights.stance} in ${m} mode`).join(', ')}; docs/tracking.md)`)
    .option('--floor <rule>', `where the reference stands: ${FLOOR_RULES.map((r) => `${r} (${FLOOR_TEXT[r]})`).join(' or ')}`, DEFAULT_FLOOR);
}

export function registerTrack(program: Command): void {
  trackerOptions(program
    .command('track')
    .description('track a motion (.npz, .json, .bvh) with the physical character; writes the simulated motion')
    .argument('<input>', "motion file, or 'demo' for the app's built-in demo motion")
    .requiredOption('--out <file>', 'output (.npz, .json or .bvh; .npz also holds qpos, costs, contacts, torques)'))
    .option('--workers <n>', 'worker threads (default: one per core)')
    .option('--frames <A:B>', 'frame range at 30 Hz, inclusive (default: all)')
    .option('--quiet', 'no progress bar')
    .option('--prior [file]', 'sample around the learned prior (.onnx, its .json beside it; no file: models/prior.onnx); default: off, a Gaussian around the reference (docs/prior.md)')
    .option('--no-prior', 'a Gaussian around the reference (the default)')
    .option('--json', 'also print the summary as one JSON object on stdout')
    .option('--refine', 'refine the tracked frames kinematically before tracking (paper Sec. 1.5, Table 4; docs/scenes.md)')
    .option('--scene <scene>', `scene to track in: ${PRESET_NAMES.join(', ')} (docs/scenes.md) or a terrain mesh (.obj, .glb, .gltf, y-up); default the flat ground`)
    .action(async (input: string, o: TrackOptions) => {
      const { result } = await runTrack(input, o);
      if (!result.success && !result.cancelled) process.exitCode = 3;
    });
}
