// The tables of npm run eval (scripts/eval.ts), kept apart from the runs so
// they can be tested: runs grouped by clip × method × sample budget, success
// rates with their Wilson intervals, the lift-leg table beside the paper's
// Table 5, and the sections of docs/eval.md they replace.
import { BALANCE_TOLERANCE, successRate } from '../web/src/metrics/index';
import { METHOD_LABELS, type MethodName } from '../web/src/tracking/methods';
import { DEFAULT_MODE } from '../web/src/tracking/modes';

/** The main table of the default mode, which docs/benchmarks.md repeats. */
export const DEFAULT_EVAL_JSON = `docs/eval-${DEFAULT_MODE}.json`;

export interface Plausibility {
  penetrationMeanMm: number;
  penetrationMaxMm: number;
  floatingMeanMm: number | null;
  skating: number | null;
  jitter: number | null;
  /** share of the frames needing support whose centre of pressure is off it (metrics balance); the input's only (null for the simulated output, and when no frame needs support) */
  unbalanced: number | null;
}

export interface Run {
  clip: string;
  method: MethodName;
  samples: number;
  seed: number;
  success: boolean;
  failedFrames: number[];
  /** first frame whose pelvis is more than the run's fall drop (0.35 m) below the reference's (firstFall); null if none */
  fellAt: number | null;
  frames: number;
  seconds: number;
  /** rollouts simulated over the run (retries included) */
  rollouts: number;
  samplesPerSecond: number;
  retries: number;
  hash: string;
  mpjpeMm: number;
  paMpjpeMm: number;
  globalMpjpeMm: number;
  accelErrorMmPerFrame2: number | null;
  /** mean angle between the output's and the input's local rotations of the joints the character moves, degrees (metrics jointAngleError) */
  jointAngleDeg: number | null;
  /** MPJPE (mm, root-relative) against the clean motion a noisy input was made from; null for a clean input */
  truthMpjpeMm: number | null;
  output: Plausibility;
  input: Plausibility;
}

/** Every field of a Run, checked by the compiler: the run cache redoes a kept run that lacks one (scripts/eval-runs.ts). */
export const RUN_FIELDS: Record<keyof Run, true> = {
  clip: true, method: true, samples: true, seed: true, success: true, failedFrames: true, fellAt: true, frames: true, seconds: true, rollouts: true,
  samplesPerSecond: true, retries: true, hash: true, mpjpeMm: true, paMpjpeMm: true, globalMpjpeMm: true, accelErrorMmPerFrame2: true, jointAngleDeg: true, truthMpjpeMm: true, output: true, input: true,
};

export interface Unavailable {
  method: MethodName;
  reason: string;
}

export interface Group {
  clip: string;
  method: MethodName;
  samples: number;
  runs: Run[];
}

/** Runs grouped by clip, method, budget, in the order they first appear. */
export function groupRuns(runs: readonly Run[]): Group[] {
  const groups: Group[] = [];
  for (const r of runs) {
    let g = groups.find((x) => x.clip === r.clip && x.method === r.method && x.samples === r.samples);
    if (!g) groups.push((g = { clip: r.clip, method: r.method, samples: r.samples, runs: [] }));
    g.runs.push(r);
  }
  return groups;
}

export const mean = (xs: readonly number[]): number => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN);
/** mean of the finite values (null and NaN left out); NaN when there are none */
const meanOf = (xs: readonly (number | null)[]): number => mean(xs.filter((x): x is number => x !== null && Number.isFinite(x)));

export function fmt(x: number | null | undefined, digits = 1): string {
  return x === null || x === undefined || !Number.isFinite(x) ? '–' : x.toFixed(digits);
}

/** "9/10 = 90 % (60–98 %)" */
export function rateText(outcomes: readonly boolean[]): string {
  const sr = successRate(outcomes);
  const pc = (x: number): string => (100 * x).toFixed(0);
  return `${sr.successes}/${sr.trials} = ${pc(sr.rate)} % (${pc(sr.ci95.low)}–${pc(sr.ci95.high)} %)`;
}

/** "4/5": runs that never fell, of all (a run can fail on its cost bound and still stand) */
const withoutFall = (rs: readonly Run[]): string => `${rs.filter((r) => r.fellAt === null).length}/${rs.length}`;

function unavailableLines(unavailable: readonly Unavailable[]): string[] {
  return unavailable.map((u) => `**${u.method} (${METHOD_LABELS[u.method]}) was not run: ${u.reason}.**`);
}

/** Success rate and accuracy per clip × method × budget (also in docs/benchmarks.md, scripts/bench.ts). */
export function successTable(runs: readonly Run[]): string[] {
  const lines = [
    '| clip | method | samples | success rate (95 % CI) | runs without a fall | MPJPE mm | PA-MPJPE mm | global MPJPE mm | accel error mm/frame² | rollouts per frame | samples/s | s per run |',
    '|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|',
  ];
  for (const g of groupRuns(runs)) {
    const rs = g.runs;
    lines.push(
      `| ${g.clip} | ${g.method} | ${g.samples} | ${rateText(rs.map((r) => r.success))} | ${withoutFall(rs)} | ${fmt(mean(rs.map((r) => r.mpjpeMm)))} | ` +
        `${fmt(mean(rs.map((r) => r.paMpjpeMm)))} | ${fmt(mean(rs.map((r) => r.globalMpjpeMm)))} | ${fmt(meanOf(rs.map((r) => r.accelErrorMmPerFrame2)), 2)} | ` +
        `${fmt(mean(rs.map((r) => r.rollouts / Math.max(1, r.frames - 1))), 0)} | ${fmt(mean(rs.map((r) => r.samplesPerSecond)), 0)} | ${fmt(mean(rs.map((r) => r.seconds)), 0)} |`,
    );
  }
  return lines;
}

/** The markers of docs/benchmarks.md's copy of the main success table. */
export const BENCH_TRACKING = { begin: '<!-- tracking:begin (scripts/eval.ts, scripts/bench.ts) -->', end: '<!-- tracking:end -->' };

/**
 * docs/benchmarks.md's section with the success table of the last main
 * `npm run eval` in the default mode, from the text of its JSON (or the error reading it):
 * npm run eval writes it when it writes that file, npm run bench with the
 * rest of benchmarks.md, so the two never disagree.
 */
export function benchTrackingSection(evalJson: string | Error): string {
  const head = [BENCH_TRACKING.begin, `## Tracking quality (the last \`npm run eval\` in the default mode: ${DEFAULT_EVAL_JSON}, tables in [eval.md](eval.md))`, ''];
  const unreadable = (why: string): string[] => [`${DEFAULT_EVAL_JSON} could not be read (${why}): run \`npm run eval\`.`];
  const body = ((): string[] => {
    if (evalJson instanceof Error) return unreadable(evalJson.message);
    let e: { command?: unknown; seeds?: unknown; runs?: unknown } | null;
    try {
      e = JSON.parse(evalJson);
    } catch (err) {
      return unreadable((err as Error).message);
    }
    if (typeof e !== 'object' || e === null || typeof e.command !== 'string' || !Number.isInteger(e.seeds) || !Array.isArray(e.runs)) {
      return unreadable('expected command (string), seeds (integer) and runs (array)');
    }
    return [`Made by \`${e.command}\`; seeds 1–${e.seeds}.`, '', ...successTable(e.runs as Run[])];
  })();
  return [...head, ...body, BENCH_TRACKING.end].join('\n');
}

/** Success, accuracy, plausibility (input and output) and every run, per clip × method × budget. */
export function trackingTables(runs: readonly Run[], unavailable: readonly Unavailable[]): string[] {
  const groups = groupRuns(runs);
  const lines = [...unavailableLines(unavailable), ...(unavailable.length ? [''] : [])];
  lines.push('### Success and accuracy', '', ...successTable(runs));
  lines.push(
    '',
    '### Physical plausibility, input vs output',
    '',
    'Lowest point of the character\'s geometry per frame (the input posed kinematically on the same body); means over runs, max over runs for the max. ' +
      `Unbalanced: share of the input's frames whose centre of pressure (zero-moment point, from inverse dynamics on the character) is more than ${BALANCE_TOLERANCE * 100} cm off the body's support, ` +
      'frames the character cannot perform as given; not measured on the simulated output, which the floor carries by construction ([metrics.md](metrics.md)).',
    '',
    '| clip | method | samples | motion | penetration mean / max mm | floating mean mm | foot skating | jitter mm/frame² | unbalanced |',
    '|---|---|---:|---|---|---:|---:|---:|---:|',
  );
  for (const g of groups) {
    for (const which of ['input', 'output'] as const) {
      const p = g.runs.map((r) => r[which]);
      lines.push(
        `| ${g.clip} | ${g.method} | ${g.samples} | ${which} | ${fmt(mean(p.map((x) => x.penetrationMeanMm)))} / ${fmt(Math.max(...p.map((x) => x.penetrationMaxMm)))} | ` +
          `${fmt(meanOf(p.map((x) => x.floatingMeanMm)))} | ${fmt(meanOf(p.map((x) => x.skating)), 3)} | ${fmt(meanOf(p.map((x) => x.jitter)), 2)} | ${fmt(meanOf(p.map((x) => x.unbalanced)), 3)} |`,
      );
    }
  }
  return lines;
}

/** The paper's Table 5 (Sec. 2): lift-leg success rates, and which of our methods stands for each. */
export const TABLE5: readonly { method: MethodName; paper: string; rate: number }[] = [
  { method: 'prior', paper: 'Neural MoCon', rate: 0.97 },
  { method: 'cmaes', paper: 'Liu et al. 2015', rate: 0.9 },
  { method: 'gaussian', paper: 'Liu et al. 2010', rate: 0.83 },
];

/** "46.1–59.2", or one value when all are the same, "–" when there are none */
function rangeText(xs: readonly number[], digits: number): string {
  const v = xs.filter((x) => Number.isFinite(x));
  if (v.length === 0) return '–';
  const [lo, hi] = [fmt(Math.min(...v), digits), fmt(Math.max(...v), digits)];
  return lo === hi ? lo : `${lo}–${hi}`;
}

/**
 * Our lift-leg success rates beside the paper's, one row per method and
 * budget, with what tells the methods apart when the rates do not: where
 * they fell, how closely and how plausibly they tracked (means and ranges
 * over the seeds; a run that fell is measured up to its fall).
 */
export function liftLegTable(runs: readonly Run[], unavailable: readonly Unavailable[]): string[] {
  const lines = [
    '| method (ours) | paper\'s counterpart | paper: success rate | samples | ours: success rate (95 % CI) | runs without a fall | falls at | MPJPE mm, mean (range) | max penetration mm | foot skating, output / input | s per run |',
    '|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|',
  ];
  const empty = (paper: string, why: string): string => `| ${paper} | – | ${why} |${' – |'.repeat(6)}`;
  for (const row of TABLE5) {
    const paper = `${row.method} | ${row.paper} | ${(100 * row.rate).toFixed(0)} %`;
    const u = unavailable.find((x) => x.method === row.method);
    if (u) {
      lines.push(empty(paper, `not run: ${u.reason}`));
      continue;
    }
    const groups = groupRuns(runs.filter((r) => r.method === row.method));
    if (groups.length === 0) lines.push(empty(paper, 'not asked for (--methods)'));
    for (const g of groups) {
      const rs = g.runs;
      const falls = rs.flatMap((r) => (r.fellAt === null ? [] : [r.fellAt]));
      const mpjpe = rs.map((r) => r.mpjpeMm);
      lines.push(
        `| ${paper} | ${g.samples} | ${rateText(rs.map((r) => r.success))} | ${withoutFall(rs)} | ${rangeText(falls, 0)} | ${fmt(mean(mpjpe))} (${rangeText(mpjpe, 1)}) | ` +
          `${rangeText(rs.map((r) => r.output.penetrationMaxMm), 1)} | ${fmt(meanOf(rs.map((r) => r.output.skating)), 3)} / ${fmt(meanOf(rs.map((r) => r.input.skating)), 3)} | ${fmt(mean(rs.map((r) => r.seconds)), 0)} |`,
      );
    }
  }
  return lines;
}

/** `md` with the part between `begin` and `end` (markers included) replaced by `section`, or `section` appended. */
export function replaceSection(md: string, begin: string, end: string, section: string): string {
  const a = md.indexOf(begin);
  const b = md.indexOf(end, a);
  if (a >= 0 && b > a) return md.slice(0, a) + section + md.slice(b + end.length);
  return md.trimEnd() + '\n\n' + section + '\n';
}
