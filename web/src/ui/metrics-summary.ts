// Physical plausibility of the input (the kinematic reference) and the
// output (the simulated motion) side by side, from the tracker worker's
// metrics report (web/src/metrics, docs/metrics.md), then the output's
// accuracy against the input and the outcome of the run.
import { BALANCE_TOLERANCE, FALL_DISTANCE, OFF_TRACK_MPJPE, OFF_TRACK_WINDOW, type PlausibilityReport, type TrackingReport } from '../metrics/index';
import { RUN_REASONS } from '../tracking/summary';
import { fmt } from './dom';

const num = (v: number | null, digits: number): string => (v === null || !Number.isFinite(v) ? '–' : fmt(v, digits));

interface Row {
  label: string;
  title: string;
  /** the number compared (lower is more plausible), null when not measurable */
  key: (p: PlausibilityReport) => number | null;
  text: (p: PlausibilityReport) => string;
}

const ROWS: Row[] = [
  {
    label: 'floor penetration (mm)', title: 'depth of the lowest body point below the floor: mean over all frames / max',
    key: (p) => p.penetration.meanMm, text: (p) => `${num(p.penetration.meanMm, 1)} / ${num(p.penetration.maxMm, 1)}`,
  },
  {
    label: 'floating (mm)', title: 'height of the lowest body point above the floor, mean over the frames where a foot should be down (from the input)',
    key: (p) => p.floating.meanMm, text: (p) => num(p.floating.meanMm, 1),
  },
  {
    label: 'foot sliding (%)', title: 'share of frame steps in which a foot near the floor moves faster than the skating speed',
    key: (p) => (p.footSkating ? p.footSkating.ratio : null),
    text: (p) => (p.footSkating ? `${num(100 * p.footSkating.ratio, 1)} (${p.footSkating.skatingSteps}/${p.footSkating.steps})` : '–'),
  },
  {
    label: 'jitter (mm/frame²)', title: 'mean joint acceleration at 30 Hz',
    key: (p) => p.jitterMmPerFrame2, text: (p) => num(p.jitterMmPerFrame2, 2),
  },
  {
    label: 'unbalanced frames (%)',
    title: `share of the frames whose centre of pressure (from inverse dynamics on the character) is more than ${BALANCE_TOLERANCE * 100} cm off the feet, or that need support and have none; hops are not counted. ` +
      'Input only: the output is simulated, the floor carries it by construction',
    key: (p) => p.balance?.ratio ?? null,
    text: (p) => (p.balance === null ? 'simulated' : p.balance.ratio === null ? '–' : `${num(100 * p.balance.ratio, 1)} (${p.balance.unbalanced}/${p.balance.frames})`),
  },
];

function cell(row: HTMLTableRowElement, text: string, title = '', className = ''): HTMLTableCellElement {
  const c = row.insertCell();
  c.textContent = text;
  if (title) c.title = title;
  if (className) c.className = className;
  return c;
}

/** Fills the table, or says why there is nothing to measure (report null: fewer than 3 frames). */
export function renderMetrics(table: HTMLTableElement, report: TrackingReport | null): void {
  table.replaceChildren();
  table.createCaption().textContent = report === null
    ? 'The result is too short to measure (fewer than 3 frames).'
    : `${report.framesCompared} frames at ${report.output.fps} Hz; lower is more plausible (green: the output is, red: it is not).`;
  if (report === null) return;
  const head = table.createTHead().insertRow();
  for (const [h, t] of [['', ''], ['input', 'the kinematic reference, on the same floor'], ['output', 'the simulated motion']]) {
    head.append(Object.assign(document.createElement('th'), { textContent: h, title: t }));
  }
  const body = table.createTBody();
  for (const r of ROWS) {
    const row = body.insertRow();
    cell(row, r.label, r.title);
    const a = r.key(report.reference);
    const b = r.key(report.output);
    cell(row, r.text(report.reference));
    // a difference below the printed precision is no difference
    const verdict = a === null || b === null || Math.abs(a - b) < 0.05 * Math.max(1e-9, Math.abs(a), Math.abs(b)) ? '' : b < a ? 'better' : 'worse';
    cell(row, r.text(report.output), verdict ? `output ${verdict} than input` : '', verdict);
  }
  const acc = report.accuracy;
  const span = (label: string, text: string, title: string): void => {
    const row = body.insertRow();
    cell(row, label, title);
    cell(row, text).colSpan = 2;
  };
  span('MPJPE / PA / global (mm)', `${num(acc.mpjpeMm, 1)} / ${num(acc.paMpjpeMm, 1)} / ${num(acc.globalMpjpeMm, 1)}`,
    'output joints against the input: root-relative, after Procrustes alignment, in world coordinates');
  span('acceleration error (mm/frame²)', num(acc.accelErrorMmPerFrame2, 2), 'mean difference of the joint accelerations, output vs input');
  span('joint-angle error (°)', num(acc.jointAngleDeg, 1), 'mean angle between the output\'s and the input\'s local rotation of the 17 joints the character moves');
  const run = report.run;
  span('run', run.success ? 'success' : `failed at frame ${run.failedAt}: ${RUN_REASONS[run.reason!]}`,
    `the one success rule: a run fails at the first frame whose pelvis fell, whose joints are on average over ${FALL_DISTANCE} m from the input's (PHC), ` +
    `that starts a ${OFF_TRACK_WINDOW}-frame stretch averaging over ${OFF_TRACK_MPJPE * 1000} mm root-relative joint error, that the tracker gave up on, or that it did not reach`);
}
