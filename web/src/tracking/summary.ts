// What a finished run says about itself, the same numbers wherever it is
// shown: `mocon track`'s closing lines and its --json object, the batch
// sidecar, the app's metrics table (which reads the same TrackingReport).
import type { PlausibilityReport, RunFailure, TrackingReport } from '../metrics/index';
import { FALL_DISTANCE, FALL_DROP, OFF_TRACK_MPJPE, OFF_TRACK_WINDOW } from '../metrics/index';
import type { PhysicalMotion } from './tracker';

/** One motion's plausibility in flat numbers (mm, ratios in [0, 1]); null: not measurable. */
export interface MotionFigures {
  penetrationMeanMm: number;
  penetrationMaxMm: number;
  floatingMeanMm: number | null;
  /** share of frame steps in which a foot near the floor slides (metrics footSkating) */
  skatingRatio: number | null;
  jitterMmPerFrame2: number | null;
  /** share of the frames needing support whose centre of pressure is off it; the input's only (null for the simulated output) */
  unbalancedRatio: number | null;
}

export function motionFigures(p: PlausibilityReport): MotionFigures {
  return {
    penetrationMeanMm: p.penetration.meanMm, penetrationMaxMm: p.penetration.maxMm, floatingMeanMm: p.floating.meanMm,
    skatingRatio: p.footSkating?.ratio ?? null, jitterMmPerFrame2: p.jitterMmPerFrame2, unbalancedRatio: p.balance?.ratio ?? null,
  };
}

/** The success rule's reasons in words (web/src/metrics/success.ts), for every place that shows a run. */
export const RUN_REASONS: Readonly<Record<RunFailure, string>> = {
  fall: `the pelvis fell over ${FALL_DROP} m below the input's`,
  distance: `joints over ${FALL_DISTANCE} m from the input's`,
  'off-track': `off track: the ${OFF_TRACK_WINDOW} frames from there average over ${OFF_TRACK_MPJPE * 1000} mm root-relative joint error`,
  tracker: 'the tracker gave up on it',
  incomplete: 'the output ends there',
};

/** A run's verdict in words: "success", or "failed at frame F: why". */
export function verdictText(m: Pick<PhysicalMotion, 'outcome' | 'cancelled'>): string {
  if (m.cancelled) return 'cancelled';
  const o = m.outcome;
  if (!o) return 'not judged';
  return o.success ? 'success' : `failed at frame ${o.failedAt}: ${RUN_REASONS[o.reason!]}`;
}

export interface RunSummary {
  success: boolean;
  cancelled: boolean;
  /** why not (RunFailure) and where; null on success */
  reason: RunFailure | null;
  failedAt: number | null;
  /** worst 30-frame mean root-relative MPJPE of the body joints (mm) */
  worstWindowMm: number | null;
  frames: number;
  failedFrames: number[];
  accuracy: TrackingReport['accuracy'] | null;
  input: MotionFigures | null;
  output: MotionFigures | null;
  seconds: number;
  samplesPerSecond: number;
  workers: number;
  retries: number;
}

/** The summary of `result`; `report`: its TrackingReport (null when the output is too short to measure). */
export function runSummary(result: PhysicalMotion, report: TrackingReport | null): RunSummary {
  const s = result.stats;
  const o = result.outcome;
  return {
    success: result.success, cancelled: result.cancelled,
    reason: o?.reason ?? null, failedAt: o?.failedAt ?? null, worstWindowMm: o?.worstWindowMm ?? null,
    frames: result.frames, failedFrames: result.failedFrames,
    accuracy: report?.accuracy ?? null,
    input: report ? motionFigures(report.reference) : null,
    output: report ? motionFigures(report.output) : null,
    seconds: s.seconds, samplesPerSecond: s.samplesEvaluated / s.seconds, workers: s.workers, retries: s.retries,
  };
}

const f = (v: number | null | undefined, digits: number): string => (v === null || v === undefined || !Number.isFinite(v) ? '–' : v.toFixed(digits));
const pct = (v: number | null | undefined): string => (v === null || v === undefined ? '–' : (100 * v).toFixed(1));

/** The figures of a summary as aligned lines: accuracy, then input beside output. */
export function summaryTable(r: RunSummary): string[] {
  if (!r.accuracy || !r.input || !r.output) return ['(the output is too short to measure: fewer than 3 frames)'];
  const a = r.accuracy;
  const rows: [string, string, string][] = [
    ['floor penetration, mean / max (mm)', `${f(r.input.penetrationMeanMm, 1)} / ${f(r.input.penetrationMaxMm, 1)}`, `${f(r.output.penetrationMeanMm, 1)} / ${f(r.output.penetrationMaxMm, 1)}`],
    ['foot sliding (%)', pct(r.input.skatingRatio), pct(r.output.skatingRatio)],
    ['jitter (mm/frame²)', f(r.input.jitterMmPerFrame2, 2), f(r.output.jitterMmPerFrame2, 2)],
  ];
  const w = Math.max(...rows.map((x) => x[0].length));
  const wi = Math.max(5, ...rows.map((x) => x[1].length));
  return [
    `MPJPE / PA / global (mm): ${f(a.mpjpeMm, 1)} / ${f(a.paMpjpeMm, 1)} / ${f(a.globalMpjpeMm, 1)} | joint-angle error ${f(a.jointAngleDeg, 1)}° | ` +
      `worst ${OFF_TRACK_WINDOW}-frame MPJPE ${f(r.worstWindowMm, 1)} mm`,
    `${''.padEnd(w)}  ${'input'.padEnd(wi)}  output`,
    ...rows.map(([l, i, o]) => `${l.padEnd(w)}  ${i.padEnd(wi)}  ${o}`),
  ];
}
