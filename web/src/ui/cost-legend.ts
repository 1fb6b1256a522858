// The legend of the candidates drawn during tracking: the colour scale of
// the cost (cost-scale.ts) under a histogram of every rollout of the frame,
// ticks at the costs of the bodies drawn, the failure bound, and one line
// saying what is drawn.
import { COST_BINS, COST_HI, COST_LO, costHsl, costUnit } from '../view/cost-scale';
import { $ } from './dom';

const W = 280;
const H = 58;
const BAR_H = 30;
const STRIP_Y = BAR_H + 6;
const TICKS = [0.5, 1, 2, 5, 10, 25, 50];

export interface FrameCandidates {
  frame: number;
  samples: number;
  histogram: Uint32Array;
  unstable: number;
  saved: number;
  count: number;
  costs: Float64Array;
}

const hsl = (c: number): string => {
  const [h, s, l] = costHsl(c);
  return `hsl(${h * 360} ${s * 100}% ${l * 100}%)`;
};

export class CostLegend {
  private readonly box = $('cost-legend');
  private readonly canvas = $('cost-legend-plot') as HTMLCanvasElement;
  private readonly text = $('cost-legend-text');
  private readonly ctx: CanvasRenderingContext2D;
  /** the colour scale, drawn once: a colour per pixel column was most of a redraw's 1–12 ms */
  private readonly strip = document.createElement('canvas');

  constructor(private readonly costBound: number) {
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    this.canvas.width = W * dpr;
    this.canvas.height = H * dpr;
    this.canvas.style.width = `${W}px`;
    this.canvas.style.height = `${H}px`;
    this.ctx = this.canvas.getContext('2d')!;
    this.ctx.scale(dpr, dpr);
    this.strip.width = W - 8;
    this.strip.height = 1;
    const sctx = this.strip.getContext('2d')!;
    for (let i = 0; i < W - 8; i++) {
      sctx.fillStyle = hsl(COST_LO * (COST_HI / COST_LO) ** (i / (W - 8)));
      sctx.fillRect(i, 0, 1, 1);
    }
    this.box.hidden = true;
  }

  show(f: FrameCandidates, bodies: number): void {
    this.box.hidden = false;
    const { ctx } = this;
    const x = (c: number): number => 4 + costUnit(c) * (W - 8);
    ctx.clearRect(0, 0, W, H);
    const max = Math.max(1, ...f.histogram);
    const bw = (W - 8) / COST_BINS;
    f.histogram.forEach((n, i) => {
      if (n === 0) return;
      const h = Math.max(1, (BAR_H - 6) * Math.sqrt(n / max)); // sqrt: the few best rollouts stay visible
      ctx.fillStyle = hsl(COST_LO * (COST_HI / COST_LO) ** ((i + 0.5) / COST_BINS));
      ctx.fillRect(4 + i * bw, BAR_H - h, Math.max(1, bw - 1), h);
    });
    ctx.fillStyle = '#1d2433';
    for (let i = 0; i < Math.min(bodies, f.costs.length); i++) ctx.fillRect(x(f.costs[i]) - 0.5, 0, 1, 5);
    ctx.drawImage(this.strip, 4, STRIP_Y, W - 8, 5);
    ctx.strokeStyle = '#b00020';
    ctx.setLineDash([3, 2]);
    ctx.beginPath();
    ctx.moveTo(x(this.costBound), 2);
    ctx.lineTo(x(this.costBound), STRIP_Y + 5);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.font = '10px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.fillStyle = '#445';
    for (const t of TICKS) ctx.fillText(t === COST_HI ? `${t}+` : String(t), Math.min(W - 10, Math.max(8, x(t))), H - 2);
    const drawn = Math.min(bodies, f.count);
    this.text.textContent =
      `frame ${f.frame}: ${f.samples} rollouts${f.unstable ? ` (${f.unstable} unstable)` : ''}, costs above (log scale; dashed: failure bound ${this.costBound}). ` +
      `Bodies: the ${drawn} lowest-cost end states (ticks); lines: ${f.count} of the ${f.saved} saved states, the starts of the next frame.`;
  }

  hide(): void {
    this.box.hidden = true;
  }
}
