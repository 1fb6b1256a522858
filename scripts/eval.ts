// npm run eval: tracking quality per clip × method × sample budget over seeds,
// with the shared metrics, into its sections of docs/eval.md (the rest of the
// file is left as it is) and docs/eval-MODE.json; with --lift-leg the
// paper's Table 5 protocol into docs/eval-lift-leg-MODE.json and its section
// (each --mode has its own section and JSON: reportPlace).
//   npm run eval                        the default (robust) mode: clips demo,01_01; gaussian=1000, cmaes=1000, prior=1000/400; 10 seeds
//   npm run eval -- --quick             every method once on a few frames (npm test), into .cache/eval-quick/
//   npm run eval -- --lift-leg          lift leg, every method at N = 1000, 100 seeds
//   npm run eval -- --clips demo --methods gaussian,cmaes --samples 1000,250 --seeds 3 --frames 0:149 --workers 2
//   npm run eval -- --clips demo --methods gaussian --frames 0:299 --mode robust --out .cache/eval-robust/eval   (a control mode, web/src/tracking/modes.ts)
//   npm run eval -- --lift-leg --gain-scale 2 --weights root=5,com=200,balance=5000   (experiments: docs/tracking.md; each flag overrides the mode's)
//   npm run eval -- --clips demo --methods gaussian --seeds 5 --cost-bound off   (only falls fail a frame)
//   npm run eval -- --clips demo --methods gaussian --saved 200   (K saved states per frame instead of 20)
//   npm run eval -- --clips demo --methods gaussian --no-target-velocity   (PD damps the velocity, not its error)
//   npm run eval -- --clips demo --methods gaussian --mode robust --lineage 0.9 --substeps 1   (offsets along their lineage; MuJoCo steps per control step)
//   npm run eval -- --clips demo --methods gaussian --solver-iterations 10 --no-damping-in-mass --no-self-contacts   (cheaper steps: docs/benchmarks.md, "Profile of real tracking")
//   npm run eval -- --suite --rollback 10 --retries 3   (how a failed frame is retried; web/src/tracking/tracker.ts)
//   npm run eval -- --lift-leg --runs .cache/eval-runs   (keeps each finished run there and takes the ones it has: Ctrl-C and rerun to continue; scripts/eval-runs.ts)
//   npm run eval -- --lift-leg --runs .cache/eval-runs --workers 1 --shard 0/2   (and 1/2 beside it: one process per core; then without --shard for the report)
//   npm run eval -- --lift-leg --runs .cache/eval-runs --cached   (tracks nothing: reports the seeds 1 … k whose every run is in the cache)
//   npm run eval -- --suite --runs .cache/eval-runs   (10 s windows of real motion and the lift leg, clean and at perturb level 2, 5 seeds; --noise 0,2,3; scripts/eval-suite.ts)
// Methods: web/src/tracking/methods.ts; a method whose model is missing is
// reported as not run, with the reason.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus } from 'node:os';
import { basename, dirname, resolve } from 'node:path';

import { parseShard, type Shard } from '../web/src/batch/manifest';
import type { RunKey } from '../web/src/batch/sidecar';
import { runKey } from '../web/src/batch/run-key';
import type { CharacterOptions, Core, CostWeights } from '../web/src/engine/core';
import { loadCoreNode, repoRoot, wasmPath } from '../web/src/engine/load-node';
import { demoMotion, DEMO_FRAMES } from '../web/src/motion/demo';
import { readMotion } from '../web/src/motion/index';
import { DEFAULT_SMOOTH, isSmoothMode, SHAKY_JITTER, SMOOTH_DEFAULT, SMOOTH_MODES, smoothIf, type SmoothMode } from '../web/src/motion/smooth';
import { LIFT_LEG, liftLegFromBvh } from '../web/src/motion/lift-leg';
import { resample, trim } from '../web/src/motion/process';
import type { CentreOfMass, ReferenceMotion } from '../web/src/motion/types';
import { DEFAULT_PRIOR } from '../web/src/prior/load-node';
import { evaluateTracking, fallNote, firstFall, mpjpeAgainst } from '../web/src/tracking/evaluate';
import { parseMethods, METHOD_LABELS, type MethodHooks, type MethodSpec } from '../web/src/tracking/methods';
import { loadMethodNode, type LoadedMethod } from '../web/src/tracking/methods-node';
import { DEFAULT_MODE, MODES, modeNamed, type ModeName } from '../web/src/tracking/modes';
import { DEFAULT_FLOOR, floorRuleNamed, makeReference, type FloorRule } from '../web/src/tracking/reference';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { centreOfMassOf } from '../web/src/tracking/reference';
import { trackMotion } from '../web/src/tracking/session';
import { DEFAULT_LINEAGE, DEFAULT_SETTINGS, DEFAULT_WEIGHTS, MAX_LINEAGE, MAX_WINDOW, resultHash } from '../web/src/tracking/tracker';
import { frameRange, intIn, numberIn } from '../web/src/fields';
import { parseScriptArgs, scriptCommand } from './args';
import { cachedRun, keepRun, NOT_CACHED, priorSha256, referenceSha256, runsDirArg, shownPath, sourcesSha256, RUN_FORMAT, type RunCacheKey } from './eval-runs';
import { parseNoiseLevels, SUITE_NOISE, suiteClips, suiteTables, type SuiteClip } from './eval-suite';
import { BENCH_TRACKING, benchTrackingSection, DEFAULT_EVAL_JSON, liftLegTable, replaceSection, trackingTables, type Plausibility, type Run, type Unavailable } from './eval-report';

interface ClipDef {
  name: string;
  description: string;
  /** default 30 Hz frame range [first, last] */
  frames: [number, number];
  /** `com`: the tracking character's centre of mass, for motions made to balance it */
  load: (com: CentreOfMass) => ReferenceMotion;
  /** the motion `load`'s was made from by noise (a suite window at a noise level), which the output is also measured against; absent: none */
  truth?: ((com: CentreOfMass) => ReferenceMotion) | null;
}

const motionFile = (name: string): string => resolve(repoRoot, '.cache/motion', name);
const CLIPS: Record<string, ClipDef> = {
  demo: {
    name: 'demo',
    description: `Boxing_Toes.bvh source frames ${DEMO_FRAMES.start}–${DEMO_FRAMES.end} (the app's demo), held out from training (scripts/train.sh)`,
    frames: [0, 299],
    load: () => demoMotion(readFileSync(motionFile('Boxing_Toes.bvh'), 'utf8')),
  },
  '01_01': {
    name: '01_01',
    description: 'CMU 01_01.bvh from source frame 4 (its frame 0 is a T-pose): standing, forward jumps, turns; a training clip of the prior (scripts/train.sh: the whole clip)',
    frames: [0, 299],
    load: () => {
      const m = readMotion(readFileSync(motionFile('01_01.bvh')), '01_01.bvh');
      return resample(trim(m, 4, m.frames));
    },
  },
};
const LIFT_LEG_CLIP: ClipDef = {
  name: 'lift-leg',
  description: `lift leg made from demo frame ${LIFT_LEG.demoFrame} and keyframes (web/src/motion/lift-leg.ts)`,
  frames: [0, Math.round(LIFT_LEG.keyframes[LIFT_LEG.keyframes.length - 1].t * LIFT_LEG.fps)],
  load: (com) => liftLegFromBvh(readFileSync(motionFile('Boxing_Toes.bvh'), 'utf8'), com),
};

/**
 * Where a report goes: its section of BASE.md (between its markers) and its
 * JSON beside it. The main tables and the lift leg each have one per control
 * mode, named by it, so that a report of one mode into docs/ stands beside
 * the other's instead of replacing it (and a change of the default mode
 * moves no table).
 */
export function reportPlace(o: Pick<Options, 'liftLeg' | 'mode' | 'outBase'> & { suite?: Options['suite'] }): { title: string; begin: string; end: string; json: string } {
  const kind = o.suite ? 'suite' : o.liftLeg ? 'lift-leg' : null;
  const name = `${kind ?? 'eval'}-${o.mode}`;
  const flags = [kind ? `--${kind}` : '', `--mode ${o.mode}`].filter(Boolean).join(' ');
  const what = o.suite ? 'Suite: window × method × noise level' : o.liftLeg ? "Lift leg (the paper's Table 5)" : 'Tracking per clip, method and sample budget';
  return {
    title: `${what}, ${o.mode} mode`,
    begin: `<!-- ${name}:begin (scripts/eval.ts ${flags}) -->`,
    end: `<!-- ${name}:end -->`,
    json: `${o.outBase}${kind ? `-${kind}` : ''}-${o.mode}.json`,
  };
}

interface Options {
  quick: boolean;
  liftLeg: boolean;
  /** --suite: the suite's windows × noise levels (scripts/eval-suite.ts), which are then the clips; null otherwise */
  suite: SuiteClip[] | null;
  seeds: number;
  methods: MethodSpec[];
  clips: ClipDef[];
  frames: [number, number] | null;
  workers: number;
  outBase: string;
  prior: string;
  /** the control mode the next four default to (web/src/tracking/modes.ts) */
  mode: ModeName;
  /** the tracking character's options and the cost weights (defaults: the mode's) */
  character: CharacterOptions;
  weights: CostWeights;
  /** a frame whose best cost is above this fails (Infinity: only falls fail) */
  costBound: number;
  /** K: start states saved per frame */
  saved: number;
  /** frames a failed frame goes back, and retries per failure (each with twice the samples) */
  rollback: number;
  retries: number;
  /** ρ of offsets that follow their lineage (Gaussian sampling only; 0: drawn afresh, the paper's SAMCON baseline) */
  lineage: number;
  /** frames per sampling window (Gaussian sampling only; 1: the K best chosen every frame) */
  window: number;
  /** the prior's defensive share: drawn from the Gaussian around the reference (methods.ts; 0: none) */
  defensive: number;
  /** where the reference stands (web/src/tracking/reference.ts) */
  floor: FloorRule;
  /** whether each clip is cleaned before it is tracked (web/src/motion/smooth.ts; mocon track --smooth) */
  smooth: SmoothMode;
  /** the run cache (--runs; scripts/eval-runs.ts), null: every run is tracked */
  runsDir: string | null;
  /** --shard i/n: track only seeds s with (s - 1) mod n = i into the run cache, and report nothing */
  shard: Shard | null;
  /** --cached: track nothing; report the first seeds whose every run is in the run cache */
  cachedOnly: boolean;
  command: string;
}

// counts the evaluation takes: seeds, workers, saved states
const intArg = (name: string, v: string, max: number): number => intIn(`--${name}`, v, 1, max);

function characterArgs(gainScale: string | undefined, forceScale: string | undefined, noTargetVelocity: boolean, base: CharacterOptions): CharacterOptions {
  const o: CharacterOptions = noTargetVelocity ? { ...base, targetVelocity: false } : { ...base };
  if (gainScale !== undefined) o.gainScale = numberIn('--gain-scale', gainScale, 0, 10, true);
  if (forceScale !== undefined) o.forceScale = numberIn('--force-scale', forceScale, 0, 10, true);
  return o;
}

// MuJoCo steps per 1/240 s control step (docs/character.md); absent: the character's default
function substepsArg(v: string | undefined, base: CharacterOptions): CharacterOptions {
  if (v === undefined) return base;
  return { ...base, substeps: intIn('--substeps', v, 1, 16) };
}

// PGS iterations, self-contacts and Kd in the mass (docs/benchmarks.md, the profile's cheaper steps); absent: the mode's
function stepArgs(iterations: string | undefined, selfContacts: boolean, dampingInMass: boolean | undefined, base: CharacterOptions): CharacterOptions {
  const o: CharacterOptions = { ...base, ...(selfContacts ? {} : { selfContacts: false }), ...(dampingInMass === undefined ? {} : { dampingInMass }) };
  if (iterations === undefined) return o;
  return { ...o, solverIterations: intIn('--solver-iterations', iterations, 1, 1000) };
}

// "off": only a fall fails a frame (for telling falls from drift, docs/tracking.md)
function costBoundArg(v: string | undefined, base: number): number {
  if (v === undefined) return base;
  if (v === 'off') return Infinity;
  const b = Number(v);
  if (!(b > 0 && Number.isFinite(b))) throw new Error(`--cost-bound: expected a number > 0 or 'off', got '${v}'`);
  return b;
}

// "root=5,com=200": the named weights replace the mode's
function weightsArg(v: string | undefined, base: CostWeights): CostWeights {
  const w = { ...base };
  if (v === undefined) return w;
  for (const part of v.split(',')) {
    const m = /^\s*(\w+)\s*=\s*(\S+)\s*$/.exec(part);
    if (!m || !(m[1] in w)) throw new Error(`--weights: expected NAME=VALUE,… with NAME one of ${Object.keys(w).join(', ')}, got '${part}'`);
    const x = Number(m[2]);
    if (!(x >= 0 && Number.isFinite(x))) throw new Error(`--weights: ${m[1]} must be a finite number >= 0, got '${m[2]}'`);
    w[m[1] as keyof CostWeights] = x;
  }
  return w;
}

/** The command line as given; parseOptions turns it into Options. */
interface EvalArgs {
  quick?: boolean; liftLeg?: boolean; seeds?: string; samples?: string; methods?: string; clips?: string; frames?: string; workers?: string;
  prior?: string; out?: string; gainScale?: string; forceScale?: string; targetVelocity: boolean; weights?: string; costBound?: string; saved?: string; rollback?: string; retries?: string;
  lineage?: string; window?: string; defensive?: string; floor?: string; substeps?: string; solverIterations?: string; selfContacts: boolean; dampingInMass?: boolean; mode?: string; runs?: string; shard?: string; cached?: boolean;
  suite?: boolean; noise?: string; smooth?: string;
}

const evalCommand = () => scriptCommand('npm run eval --', 'tracking quality per clip × method × sample budget over seeds, into docs/eval.md and its JSON (see the header of scripts/eval.ts)')
  .option('--quick', 'every method once on a few frames, into .cache/eval-quick/')
  .option('--lift-leg', "the paper's Table 5 protocol on the lift-leg motion")
  .option('--suite', 'the suite: 10 s windows of real motion and the lift leg, clean and with perturb noise (scripts/eval-suite.ts)')
  .option('--noise <levels>', `--suite: noise levels, 0 (clean) to 3 (default ${SUITE_NOISE.join(',')})`)
  .option('--smooth <mode>', `clean each clip before tracking: ${SMOOTH_MODES.join(', ')} (mocon track --smooth; default ${DEFAULT_SMOOTH})`)
  .option('--seeds <n>', 'seeds 1..n')
  .option('--samples <list>', 'sample budgets, e.g. 1000,250')
  .option('--methods <list>', 'methods, e.g. gaussian=1000,cmaes,prior=1000/400')
  .option('--clips <list>', 'clips, e.g. demo,01_01')
  .option('--frames <A:B>', 'frames A..B of each clip')
  .option('--workers <n>', 'sampler workers')
  .option('--prior <file>', 'the prior model (.onnx)')
  .option('--out <base>', 'report base path (BASE.md, BASE.json)')
  .option('--gain-scale <x>', "multiplies Table 1's gains")
  .option('--force-scale <x>', "multiplies Table 1's force limits (the PD torque's clamp)")
  .option('--no-target-velocity', 'PD damps the velocity, not its error')
  .option('--weights <NAME=VALUE,…>', "cost weights that replace the mode's")
  .option('--cost-bound <x|off>', 'the cost above which a frame fails')
  .option('--saved <k>', 'saved states per frame')
  .option('--rollback <frames>', `frames a failed frame goes back (default ${DEFAULT_SETTINGS.rollback})`)
  .option('--retries <n>', `retries per failure, each with twice the samples (default ${DEFAULT_SETTINGS.retries})`)
  .option('--lineage <rho>', 'offsets that follow their lineage (gaussian only)')
  .option('--defensive <share>', 'prior method: this share of every frame\'s samples drawn from the Gaussian around the reference (0 to 0.9; default 0)')
  .option('--window <frames>', `frames per sampling window: offsets held over it, the saved states chosen at its end (gaussian only; default the mode's)`)
  .option('--floor <rule>', 'where the floor is')
  .option('--substeps <n>', 'MuJoCo steps per control step')
  .option('--solver-iterations <n>', 'PGS iterations per MuJoCo step')
  .option('--no-self-contacts', "the body's links collide only with the floor and the scene")
  .option('--damping-in-mass', "implicit Kd as joint armature h·Kd instead of MuJoCo's joint damping")
  .option('--no-damping-in-mass', "implicit Kd as MuJoCo's joint damping (after the contact solve)")
  .option('--mode <name>', 'control mode')
  .option('--runs <dir>', 'run cache: keep each finished run there and take the ones it has')
  .option('--shard <i/n>', 'track shard i of n of the runs into --runs, reporting nothing')
  .option('--cached', 'track nothing: report the seeds whose every run is in --runs');

export function parseOptions(argv: string[]): Options {
  const a = parseScriptArgs<EvalArgs>(evalCommand(), argv);
  const quick = a.quick ?? false;
  const liftLeg = a.liftLeg ?? false;
  const suite = a.suite ?? false;
  if (suite && liftLeg) throw new Error('--suite and --lift-leg: give one of them (the suite has the lift leg among its windows)');
  if (a.noise !== undefined && !suite) throw new Error('--noise: applies to --suite only');
  const seeds = intArg('seeds', a.seeds ?? (quick ? '1' : liftLeg ? '100' : suite ? '5' : '10'), 10_000);
  const samples = a.samples ?? (quick ? '60' : String(DEFAULT_SETTINGS.samples));
  // budgets of at least the robust mode's 400 saved states
  // the suite measures the tracker at its defaults
  const defaultMethods = suite ? 'gaussian' : quick || liftLeg || a.samples ? 'gaussian,cmaes,prior' : 'gaussian=1000,cmaes=1000,prior=1000/400';
  const methods = parseMethods(a.methods ?? defaultMethods, samples);
  const clipNames = (a.clips ?? (quick ? 'demo' : 'demo,01_01')).split(',').map((s) => s.trim());
  if (liftLeg && a.clips) throw new Error('--lift-leg tracks the lift-leg motion; --clips does not apply');
  const suiteList = suite ? suiteClips(a.clips ? clipNames : null, parseNoiseLevels(a.noise ?? SUITE_NOISE.join(','))) : null;
  const clips = liftLeg ? [LIFT_LEG_CLIP] : suiteList ?? clipNames.map((n) => {
    const c = CLIPS[n];
    if (!c) throw new Error(`--clips: unknown clip '${n}' (expected ${Object.keys(CLIPS).join(', ')})`);
    return c;
  });
  const frames: [number, number] | null = a.frames ? frameRange('--frames', a.frames) : quick ? [0, 8] : null;
  const workers = intArg('workers', a.workers ?? String(Math.min(64, availableParallelism())), 64);
  const outBase = resolve(repoRoot, a.out ?? (quick ? '.cache/eval-quick/eval' : 'docs/eval'));
  const prior = resolve(a.prior ?? DEFAULT_PRIOR);
  const command = ['npm run eval --', ...argv].join(' ').replace(/ --$/, '');
  const mode = modeNamed(a.mode ?? DEFAULT_MODE, '--mode');
  const m = MODES[mode];
  const character = stepArgs(a.solverIterations, a.selfContacts, a.dampingInMass, substepsArg(a.substeps, characterArgs(a.gainScale, a.forceScale, !a.targetVelocity, m.options)));
  // the suite measures the tracker at its defaults (ρ 0.9); the method comparisons name the paper's ρ 0
  const lineage = a.lineage === undefined ? (suite ? DEFAULT_LINEAGE : 0) : numberIn('--lineage', a.lineage, 0, MAX_LINEAGE);
  if (lineage > 0 && methods.some((x) => x.name !== 'gaussian')) throw new Error(`--lineage: applies to the gaussian method only, got --methods ${methods.map((x) => x.name).join(',')}`);
  const window = a.window === undefined ? m.window : intIn('--window', a.window, 1, MAX_WINDOW);
  if (window > 1 && methods.some((x) => x.name !== 'gaussian')) throw new Error(`--window: applies to the gaussian method only, got --methods ${methods.map((x) => x.name).join(',')}`);
  const defensive = a.defensive === undefined ? 0 : numberIn('--defensive', a.defensive, 0, 0.9);
  if (defensive > 0 && !methods.some((x) => x.name === 'prior')) throw new Error(`--defensive: applies to the prior method, got --methods ${methods.map((x) => x.name).join(',')}`);
  const weights = weightsArg(a.weights, m.weights);
  const costBound = costBoundArg(a.costBound, m.costBound);
  const rollback = a.rollback === undefined ? DEFAULT_SETTINGS.rollback : intIn('--rollback', a.rollback, 1, 30);
  const retries = a.retries === undefined ? DEFAULT_SETTINGS.retries : intIn('--retries', a.retries, 0, 6);
  // the quick run's 60 samples are fewer than the robust mode's 400 saved states: it keeps 20, the paper's
  const saved = intArg('saved', a.saved ?? String(quick ? Math.min(m.saved, 20) : m.saved), 4096);
  const floor = floorRuleNamed(a.floor ?? DEFAULT_FLOOR, '--floor');
  const smooth = a.smooth ?? DEFAULT_SMOOTH;
  if (!isSmoothMode(smooth)) throw new Error(`--smooth: expected one of ${SMOOTH_MODES.join(', ')}, got '${a.smooth}'`);
  const smallest = Math.min(...methods.flatMap((m) => m.budgets));
  if (saved > smallest) throw new Error(`--saved: expected at most the smallest sample budget (${smallest}), got ${saved}`);
  const runsDir = a.runs === undefined ? null : runsDirArg(a.runs);
  // shards share their runs through the cache; a report needs all of them
  if (a.shard !== undefined && runsDir === null) throw new Error('--shard: needs --runs DIR (the shards keep their runs there; an invocation without --shard reports them)');
  const shard = a.shard === undefined ? null : parseShard(a.shard);
  const cachedOnly = a.cached ?? false;
  if (cachedOnly && runsDir === null) throw new Error('--cached: needs --runs DIR (the run cache it reports from)');
  if (cachedOnly && shard !== null) throw new Error('--cached: reports, and a --shard process tracks without reporting; give one of them');
  return { quick, liftLeg, suite: suiteList, seeds, methods, clips, frames, workers, outBase, prior, mode, character, weights, costBound, saved, rollback, retries, lineage, window, defensive, floor, smooth, runsDir, shard, cachedOnly, command };
}

const plausibility = (p: ReturnType<typeof evaluateTracking>['output']): Plausibility => ({
  penetrationMeanMm: p.penetration.meanMm, penetrationMaxMm: p.penetration.maxMm, floatingMeanMm: p.floating.meanMm,
  skating: p.footSkating?.ratio ?? null, jitter: p.jitterMmPerFrame2, unbalanced: p.balance?.ratio ?? null,
});

/** The parts of every run's cache key that do not change from run to run. */
interface CacheBase {
  mjcf: string;
  sources: string;
  prior: string | null;
}

function cacheBase(core: Core, o: Options, loaded: LoadedMethod[]): CacheBase {
  // the mode's gains are in the character's MJCF, as in the batch's key
  const c = core.buildCharacter(undefined, o.character);
  const mjcf = c.mjcf;
  c.free();
  const prior = loaded.some((m) => m.name === 'prior' && m.available) ? priorSha256(o.prior) : null;
  return { mjcf, sources: sourcesSha256(resolve(repoRoot, 'web/src')), prior };
}

function runLine(run: Run, note: string): string {
  return `${run.clip} ${run.method} N=${run.samples} seed ${run.seed}: ${run.success ? 'success' : `failed at ${run.failedFrames.slice(0, 5).join(', ')}${fallNote(run.fellAt)}`}, ` +
    `MPJPE ${run.mpjpeMm.toFixed(1)} mm, ${(run.rollouts / (run.frames - 1)).toFixed(0)} rollouts/frame, ${run.seconds.toFixed(1)} s${note}\n`;
}

/**
 * Progress of a long evaluation: "[k/n]" before each run's line and, once a
 * run has been tracked, the time the runs not yet reached would take at this
 * invocation's pace (runs found in the run cache take none).
 */
export function progress(total: number): (trackedSeconds: number | null) => string {
  let done = 0, tracked = 0, seconds = 0;
  return (s) => {
    done++;
    if (s !== null) {
      tracked++;
      seconds += s;
    }
    const left = (total - done) * (tracked ? seconds / tracked : 0);
    const time = left >= 5400 ? `${(left / 3600).toFixed(1)} h` : left >= 90 ? `${Math.ceil(left / 60)} min` : `${Math.ceil(left)} s`;
    return `[${done}/${total}${left > 0 ? `, about ${time} left if the rest are tracked` : ''}] `;
  };
}

/** Runs in report order (clip, method, budget, seed), whatever order they ran in. */
function reportOrder(runs: Run[], o: Options): Run[] {
  const rank = (r: Run): number[] => {
    const m = o.methods.findIndex((x) => x.name === r.method);
    return [o.clips.findIndex((c) => c.name === r.clip), m, o.methods[m].budgets.indexOf(r.samples), r.seed];
  };
  return [...runs].sort((a, b) => {
    const ra = rank(a), rb = rank(b);
    for (let i = 0; i < ra.length; i++) if (ra[i] !== rb[i]) return ra[i] - rb[i];
    return 0;
  });
}

/** Seeds 1 … M, or with --shard i/n those s with (s - 1) mod n = i: the shards of one M are disjoint and cover it. */
export function seedsToRun(o: Pick<Options, 'seeds' | 'shard'>): number[] {
  const all = Array.from({ length: o.seeds }, (_, k) => k + 1);
  const { shard } = o;
  return shard ? all.filter((s) => (s - 1) % shard.count === shard.index) : all;
}

/**
 * The main thread keeps the engine it loaded at the start (references,
 * metrics) while each run's sampler workers load the wasm file again. A
 * rebuild during an evaluation would mix two engines in one report and keep
 * a run under a key its metrics were not made with, so every run's key, made
 * before and again after it is tracked, must name the engine of the first.
 */
export function sameEngineGuard(wasmPath: string): (key: RunKey) => void {
  let first: string | null = null;
  return (key) => {
    first ??= key.engine.wasmSha256;
    if (key.engine.wasmSha256 !== first) {
      throw new Error(`${wasmPath} changed while the evaluation ran (rebuilt?): stopping; runs finished before are kept with --runs; rerun to do the rest with the new engine`);
    }
  };
}

/** A run that --cached looked for and the run cache did not have, and why. */
interface Missing {
  seed: number;
  run: string;
  reason: string;
}

/**
 * --cached: the seeds 1 … k before the first one that lacks a run, so that
 * every method reports the same seeds; the runs of later seeds are left out.
 * `lacks` names the runs the next seed needs, `why` adds the cache's reasons.
 */
export function completeSeeds(runs: Run[], missing: Missing[], seeds: number): { seeds: number; runs: Run[]; lacks: string; why: string } {
  if (missing.length === 0) return { seeds, runs, lacks: '', why: `every run of seeds 1–${seeds} is in the cache` };
  const gap = Math.min(...missing.map((m) => m.seed));
  const next = missing.filter((m) => m.seed === gap);
  const lacks = `seed ${gap} lacks ${next.map((m) => m.run).join(', ')}`;
  const why = `seed ${gap} lacks ${next.map((m) => `${m.run} (${m.reason})`).join(', ')}`;
  if (gap === 1) throw new Error(`--cached: no seed has every run in the run cache: ${why}`);
  return { seeds: gap - 1, runs: runs.filter((r) => r.seed < gap), lacks, why };
}

// with a lineage or windows the tracker draws the Gaussian offsets itself (it refuses a distribution beside them)
const hooksOf = (m: Extract<LoadedMethod, { available: true }>, o: Pick<Options, 'lineage' | 'window'>): MethodHooks =>
  (o.lineage > 0 || o.window > 1) && m.name === 'gaussian' ? {} : m.hooks;

async function runAll(core: Core, o: Options, loaded: LoadedMethod[]): Promise<{ runs: Run[]; cached: number; missing: Missing[] }> {
  const character = core.buildCharacter();
  const sim = character.simulate();
  const base = cacheBase(core, o, loaded);
  const sameEngine = sameEngineGuard(wasmPath());
  const runs: Run[] = [];
  const missing: Missing[] = [];
  let cached = 0;
  const budgets = o.methods.filter((spec) => loaded.find((x) => x.name === spec.name)!.available).reduce((n, spec) => n + spec.budgets.length, 0);
  const step = progress(o.clips.length * seedsToRun(o).length * budgets);
  try {
    for (const clip of o.clips) {
      const com = centreOfMassOf(character, sim);
      const motion = smoothIf(clip.load(com), o.smooth);
      // a noisy suite window is also measured against the clean window it was made from
      const truth = clip.truth ? makeReference(clip.truth(com), character, sim, null, o.floor) : null;
      const reference = referenceSha256(motion);
      const [first, last] = o.frames ?? clip.frames;
      // seeds outermost: an evaluation stopped early leaves every method with about as many seeds
      for (const seed of seedsToRun(o)) {
        for (const spec of o.methods) {
          const m = loaded.find((x) => x.name === spec.name)!;
          if (!m.available) continue;
          for (const samples of spec.budgets) {
            const settings = { samples, saved: o.saved, seed, first, last, costBound: o.costBound, rollback: o.rollback, retries: o.retries, stopAtFall: true, lineage: o.lineage, window: o.window, floor: o.floor };
            const engineKey = (): Promise<RunKey> => runKey(core, settings, base.mjcf, null, false, o.weights);
            const key: RunCacheKey = {
              format: RUN_FORMAT, clip: clip.name, method: spec.name, run: await engineKey(),
              character: o.character, reference, prior: spec.name === 'prior' ? base.prior : null, sources: base.sources,
              ...(spec.name === 'prior' && o.defensive ? { defensive: o.defensive } : {}),
            };
            sameEngine(key.run);
            const hit = o.runsDir === null ? null : cachedRun(o.runsDir, key);
            if (hit?.run) {
              runs.push(hit.run);
              cached++;
              process.stderr.write(step(null) + runLine(hit.run, ' (run cache)'));
              continue;
            }
            if (o.cachedOnly) {
              step(null);
              missing.push({ seed, run: `${clip.name} ${spec.name} N=${samples}`, reason: hit && !hit.run ? hit.reason : NOT_CACHED });
              continue;
            }
            const { result, reference: ref } = await trackMotion(core, motion, spawnNodeWorker, o.workers, settings, { ...hooksOf(m, o), options: o.character, weights: o.weights });
            const r = evaluateTracking(result, ref, sim);
            const run: Run = {
              clip: clip.name, method: spec.name, samples, seed, success: result.success, failedFrames: result.failedFrames, fellAt: firstFall(result, ref),
              frames: result.frames, seconds: result.stats.seconds, rollouts: result.stats.samplesEvaluated,
              samplesPerSecond: result.stats.samplesEvaluated / result.stats.seconds, retries: result.stats.retries, hash: await resultHash(result),
              mpjpeMm: r.accuracy.mpjpeMm, paMpjpeMm: r.accuracy.paMpjpeMm, globalMpjpeMm: r.accuracy.globalMpjpeMm,
              accelErrorMmPerFrame2: r.accuracy.accelErrorMmPerFrame2, jointAngleDeg: r.accuracy.jointAngleDeg,
              truthMpjpeMm: truth ? mpjpeAgainst(result, truth) : null, output: plausibility(r.output), input: plausibility(r.reference),
            };
            sameEngine(await engineKey());
            if (o.runsDir !== null) keepRun(o.runsDir, key, run);
            runs.push(run);
            const why = hit && hit.reason !== NOT_CACHED ? ` (redone: ${hit.reason})` : '';
            process.stderr.write(step(run.seconds) + runLine(run, why));
          }
        }
      }
    }
  } finally {
    sim.free();
    character.free();
  }
  return { runs: reportOrder(runs, o), cached, missing };
}

function characterLine(o: Options): string {
  const names = Object.keys(o.weights) as (keyof CostWeights)[];
  const isDefault = names.every((k) => o.weights[k] === DEFAULT_WEIGHTS[k]);
  const pd = o.character.targetVelocity === false ? 'PD damping against zero velocity' : 'PD damping against the reference\'s joint velocity';
  const steps = (o.character.substeps === undefined ? '' : `; ${o.character.substeps} MuJoCo step${o.character.substeps === 1 ? '' : 's'} per control step`) +
    (o.character.solverIterations === undefined ? '' : `; ${o.character.solverIterations} PGS iterations`) +
    (o.character.selfContacts === false ? '; no contacts between the body\'s own links' : '') +
    (o.character.dampingInMass === undefined ? '' : o.character.dampingInMass ? '; Kd in the mass (armature h·Kd)' : "; Kd as MuJoCo's joint damping");
  const lineage = (o.lineage > 0 ? `Gaussian offsets follow their lineage, ρ = ${o.lineage}` : "Gaussian offsets drawn afresh each frame, ρ = 0 (the paper's SAMCON baseline)") +
    (o.window > 1 ? `, held over sampling windows of ${o.window} frames (the saved states chosen at a window's end)` : '');
  const floor = o.floor === 'contact' ? 'floor where the feet rest (median lowest point over the contact frames)' : "floor at the clip's lowest point";
  const smooth = o.smooth === 'off' ? '' : ` Inputs cleaned before tracking (--smooth ${o.smooth}: ${o.smooth === 'auto' ? `when their joints jitter over ${SHAKY_JITTER} mm/frame², ` : ''}median ±${1000 * SMOOTH_DEFAULT.medianSeconds} ms, low-pass σ ${1000 * SMOOTH_DEFAULT.sigmaSeconds} ms).`;
  return `Mode ${o.mode}; ${floor}; ${lineage}.${smooth} Character: Table 1 gains × ${o.character.gainScale ?? 1}${o.character.forceScale === undefined ? '' : `, force limits × ${o.character.forceScale}`}${steps}; ${pd}; cost weights ${names.map((k) => `${k} ${o.weights[k]}`).join(', ')}${isDefault ? ' (the defaults)' : ''}.`;
}

function failureLine(o: Options): string {
  const { fallDrop } = DEFAULT_SETTINGS;
  const { rollback, retries } = o;
  const when = Number.isFinite(o.costBound)
    ? `when the pelvis is ${fallDrop} m below the reference's (a fall) or its best cost is above ${o.costBound}`
    : `only when the pelvis is ${fallDrop} m below the reference's (a fall; cost bound off)`;
  return `A frame fails ${when}; then ${rollback} frames back and up to ${retries} retries, each with twice the samples of the one before. A run ends at the first frame it gives up on with the pelvis down (its success is decided there), so its errors are over the frames up to its fall.`;
}

// how many runs came from the run cache (--runs): the wall time covers only the others
function cacheLine(o: Options, runs: Run[], cached: number): string {
  if (!o.runsDir) return '';
  const dir = shownPath(o.runsDir, repoRoot);
  if (cached === 0) return ` Every run was kept in the run cache \`${dir}\`.`;
  return ` ${cached} of the ${runs.length} runs were taken from the run cache \`${dir}\` (tracked earlier by the same engine, code and settings; the time above does not include theirs).`;
}

function header(o: Options, seconds: number, cacheNote: string): string[] {
  const frames = (c: ClipDef): string => {
    const [a, b] = o.frames ?? c.frames;
    return `${a}–${b} (${((b - a) / 30).toFixed(1)} s)`;
  };
  return [
    `Made by \`${o.command}\` on ${new Date().toISOString().slice(0, 10)} (${cpus().length} × ${cpus()[0]?.model ?? 'CPU'}, ${o.workers} worker${o.workers === 1 ? '' : 's'}), ${seconds.toFixed(0)} s in all; ${o.seeds === 1 ? 'seed 1' : `seeds 1–${o.seeds}`}, K = ${o.saved}.${cacheNote}`,
    '',
    '| clip | what | frames at 30 Hz |',
    '|---|---|---|',
    ...o.clips.map((c) => `| ${c.name} | ${c.description} | ${frames(c)} |`),
    '',
    characterLine(o),
    '',
    failureLine(o),
    '',
    'Methods: ' + o.methods.map((m) => `${m.name} = ${METHOD_LABELS[m.name]} (N = ${m.budgets.join(', ')})`).join('; ') + '.',
    '',
  ];
}

async function main(): Promise<void> {
  const o = parseOptions(process.argv.slice(2));
  const core = await loadCoreNode();
  const loaded = await Promise.all(o.methods.map((m) => loadMethodNode(m.name, o.prior, m.name === 'prior' ? o.defensive : 0)));
  const unavailable: Unavailable[] = loaded.flatMap((m) => (m.available ? [] : [{ method: m.name, reason: m.reason }]));
  for (const u of unavailable) process.stderr.write(`eval: ${u.method} not run: ${u.reason}\n`);
  const t0 = performance.now();
  let runs: Run[];
  let cached: number;
  let missing: Missing[];
  try {
    ({ runs, cached, missing } = await runAll(core, o, loaded));
  } finally {
    for (const m of loaded) if (m.available) await m.release();
  }
  const seconds = (performance.now() - t0) / 1000;
  let cachedNote = '';
  let seeds = o.seeds;
  if (o.cachedOnly) {
    const complete = completeSeeds(runs, missing, o.seeds);
    process.stderr.write(`eval: --cached: reporting seeds 1–${complete.seeds} of 1–${o.seeds}: ${complete.why}\n`);
    runs = complete.runs;
    cached = runs.length;
    if (complete.lacks) cachedNote = ` With \`--cached\`, the seeds before the first that lacks a run: ${complete.lacks}.`;
    seeds = complete.seeds;
  }
  if (o.shard) {
    process.stdout.write(`shard ${o.shard.index}/${o.shard.count}: ${runs.length} runs (${cached} from the run cache) kept in ${shownPath(o.runsDir!, repoRoot)}, ` +
      `${seconds.toFixed(0)} s; no tables written: the same command without --shard reports every seed from the cache\n`);
    return;
  }

  const place = reportPlace(o);
  const note = cacheLine(o, runs, cached) + cachedNote;
  const tables = [...(o.suite ? suiteTables(runs, o.suite, unavailable) : o.liftLeg ? liftLegTable(runs, unavailable) : trackingTables(runs, unavailable)), '', `Every run (seed, result, frame of a fall, MPJPE, retries, rollouts, seconds, result hash) is in ${basename(place.json)} beside this page.`];
  const section = [place.begin, `## ${place.title}`, '', ...header({ ...o, seeds }, seconds, note), ...tables, place.end].join('\n');
  const mdPath = `${o.outBase}.md`;
  const jsonPath = place.json;
  mkdirSync(dirname(mdPath), { recursive: true });
  const md = existsSync(mdPath) ? readFileSync(mdPath, 'utf8') : '# Evaluation\n';
  writeFileSync(mdPath, replaceSection(md, place.begin, place.end, section));
  const { methods, clips, frames, workers, command, mode, character, weights, saved, lineage } = o;
  const costBound = Number.isFinite(o.costBound) ? o.costBound : 'off';
  const json = JSON.stringify({ command, clips: clips.map(({ name, description, frames: f }) => ({ name, description, frames: frames ?? f })), methods, seeds, workers, mode, saved, lineage, floor: o.floor, character, weights, costBound, seconds, cachedRuns: cached, unavailable, runs }, null, 1) + '\n';
  writeFileSync(jsonPath, json);
  const written = [mdPath, jsonPath];
  // the main run into docs/ is the one docs/benchmarks.md repeats
  const benchPath = resolve(repoRoot, 'docs/benchmarks.md');
  if (!o.liftLeg && jsonPath === resolve(repoRoot, DEFAULT_EVAL_JSON) && existsSync(benchPath)) {
    writeFileSync(benchPath, replaceSection(readFileSync(benchPath, 'utf8'), BENCH_TRACKING.begin, BENCH_TRACKING.end, benchTrackingSection(json)));
    written.push(benchPath);
  }
  process.stdout.write(section + `\n\nwritten to ${written.join(', ')}\n`);
}

if (process.argv[1] && resolve(process.argv[1]) === resolve(repoRoot, 'scripts/eval.ts')) {
  main().catch((e) => {
    process.stderr.write(`eval: ${e instanceof Error ? e.message : String(e)}\n`);
    process.exit(1);
  });
}
