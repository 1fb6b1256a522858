// Physical plausibility of input vs output (and the accuracy of the output)
// from the tracker worker's metrics report, as a small table.
import type { PlausibilityReport, TrackingReport } from '../metrics/index';
import { fmt } from './dom';

const num = (v: number | null, digits: number): string => (v === null || !Number.isFinite(v) ? '–' : fmt(v, digits));

const ROWS: { label: string; title: string; value: (p: PlausibilityReport) => string }[] = [
  { label: 'floor penetration (mm)', title: 'mean over all frames / max of the depth of the lowest body point below the floor', value: (p) => `${num(p.penetration.meanMm, 1)} / ${num(p.penetration.maxMm, 1)}` },
  { label: 'floating (mm)', title: 'mean over contact frames of the height of the lowest point above the floor', value: (p) => num(p.floating.meanMm, 1) },
  { label: 'foot sliding', title: 'share of frame steps in which a low foot moves faster than the skating speed', value: (p) => (p.footSkating ? `${num(100 * p.footSkating.ratio, 1)} %` : '–') },
  { label: 'jitter (mm/frame²)', title: 'mean joint acceleration at 30 Hz', value: (p) => num(p.jitterMmPerFrame2, 2) },
];

export function renderMetrics(table: HTMLTableElement, report: TrackingReport | null): void {
  table.replaceChildren();
  if (report === null) {
    table.hidden = true;
    return;
  }
  table.hidden = false;
  const head = table.createTHead().insertRow();
  for (const h of ['', 'input', 'output']) head.append(Object.assign(document.createElement('th'), { textContent: h }));
  const body = table.createTBody();
  for (const r of ROWS) {
    const row = body.insertRow();
    row.insertCell().textContent = r.label;
    row.cells[0].title = r.title;
    row.insertCell().textContent = r.value(report.reference);
    row.insertCell().textContent = r.value(report.output);
  }
  const a = report.accuracy;
  const acc = body.insertRow();
  acc.insertCell().textContent = 'MPJPE / PA / global (mm)';
  const c = acc.insertCell();
  c.colSpan = 2;
  c.textContent = `${num(a.mpjpeMm, 1)} / ${num(a.paMpjpeMm, 1)} / ${num(a.globalMpjpeMm, 1)}`;
  const run = body.insertRow();
  run.insertCell().textContent = 'run';
  const rc = run.insertCell();
  rc.colSpan = 2;
  rc.textContent = report.run.success ? 'success' : `failed at frame ${report.run.failedAt} (${report.run.reason})`;
}
