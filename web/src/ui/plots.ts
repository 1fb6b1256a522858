// Per-frame plots of a result (uPlot): cost, root height, foot contacts, the
// lowest body point of input and output, joint error, and how far off its
// support the input's centre of pressure is; failed frames shaded, the
// timeline's frame as a cursor line.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

import { BALANCE_TOLERANCE } from '../metrics/index';
import type { ResultSeries } from '../workers/tracker.worker';

const OFF_SUPPORT_CAP_CM = 50;
/** cm for the plot: a hop (NaN) needs no support, so 0; no support at all (Infinity) and far off are capped */
const offSupportCm = (m: number): number => (Number.isNaN(m) ? 0 : Math.min(OFF_SUPPORT_CAP_CM, 100 * m));

interface PlotSpec {
  title: string;
  series: { label: string; stroke: string; values: (s: ResultSeries, f: number) => number }[];
}

const SPECS: PlotSpec[] = [
  { title: 'tracking cost', series: [{ label: 'cost', stroke: '#8a3ffc', values: (s, f) => s.cost[f] }] },
  { title: 'root height (m)', series: [{ label: 'pelvis z', stroke: '#1f6feb', values: (s, f) => s.rootHeight[f] }] },
  {
    title: 'floor contacts',
    series: [
      { label: 'left foot', stroke: '#d4380d', values: (s, f) => s.contacts[3 * f] },
      { label: 'right foot', stroke: '#389e0d', values: (s, f) => s.contacts[3 * f + 1] },
      { label: 'other', stroke: '#8c8c8c', values: (s, f) => s.contacts[3 * f + 2] },
    ],
  },
  {
    title: 'lowest body point (mm; below 0: in the floor)',
    series: [
      { label: 'input', stroke: '#f0a030', values: (s, f) => s.lowestInput[f] },
      { label: 'output', stroke: '#4f7cac', values: (s, f) => s.lowestOutput[f] },
    ],
  },
  { title: 'joint error (mm, global MPJPE)', series: [{ label: 'error', stroke: '#cf1322', values: (s, f) => s.jointError[f] }] },
  {
    title: `input: centre of pressure off the support (cm; over ${BALANCE_TOLERANCE * 100}: unbalanced; shown up to ${OFF_SUPPORT_CAP_CM})`,
    series: [{ label: 'input', stroke: '#f0a030', values: (s, f) => offSupportCm(s.balanceInput[f]) }],
  },
];

export class Plots {
  private plots: uPlot[] = [];
  private frame = 0;
  private failed: number[] = [];
  private build = 0;

  constructor(private readonly container: HTMLElement) {}

  /** Builds the plots one per task: all of them at once held the page's thread for 30–40 ms. */
  show(series: ResultSeries, frames: number, failed: number[]): void {
    this.clear();
    const build = this.build;
    this.failed = failed;
    const x = Float64Array.from({ length: frames }, (_, i) => i);
    const width = Math.max(200, this.container.clientWidth - 8);
    const next = (i: number): void => {
      if (build !== this.build || i >= SPECS.length) return; // cleared, or done
      const spec = SPECS[i];
      const div = document.createElement('div');
      div.className = 'plot';
      this.container.append(div);
      const data: uPlot.AlignedData = [x, ...spec.series.map((s) => Float64Array.from({ length: frames }, (_, f) => s.values(series, f)))];
      const plot = new uPlot({
        title: spec.title, width, height: 110,
        scales: { x: { time: false } },
        legend: { show: spec.series.length > 1 },
        cursor: { drag: { x: false, y: false } },
        series: [{ label: 'frame' }, ...spec.series.map((s) => ({ label: s.label, stroke: s.stroke, width: 1.5, points: { show: false } }))],
        axes: [{ size: 24 }, { size: 44 }],
        hooks: { draw: [(u) => this.decorate(u)] },
      }, data, div);
      this.plots.push(plot);
      setTimeout(() => next(i + 1), 0);
    };
    setTimeout(() => next(0), 0);
  }

  /** Moves the cursor line to a frame (redraws without rebuilding paths). */
  setFrame(frame: number): void {
    this.frame = frame;
    for (const p of this.plots) p.redraw(false, false);
  }

  clear(): void {
    this.build++; // plots still to be built are not
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.container.replaceChildren();
  }

  private decorate(u: uPlot): void {
    const { ctx, bbox } = u;
    ctx.save();
    ctx.fillStyle = 'rgb(207 19 34 / 0.18)';
    for (const f of this.failed) {
      const a = u.valToPos(f - 0.5, 'x', true);
      const b = u.valToPos(f + 0.5, 'x', true);
      ctx.fillRect(a, bbox.top, Math.max(1, b - a), bbox.height);
    }
    const x = u.valToPos(this.frame, 'x', true);
    ctx.strokeStyle = '#1d2433';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(x, bbox.top);
    ctx.lineTo(x, bbox.top + bbox.height);
    ctx.stroke();
    ctx.restore();
  }
}
