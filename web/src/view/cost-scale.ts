// One colour scale for tracking costs, the same on every frame so that a
// colour always means the same cost: logarithmic from LO (green) to HI (red),
// clamped at both ends. Typical costs of the demo (200 samples per frame):
// best 0.5–2, median 10–18, worst 80–180; the failure bound is 25.
// Shared by the tracker worker (histogram of a frame's samples) and the page
// (candidate colours, legend); no three.js here.

export const COST_LO = 0.5;
export const COST_HI = 50;
/** Histogram bins over [COST_LO, COST_HI] (log), the outer ones also hold what lies beyond. */
export const COST_BINS = 40;

/** 0 at COST_LO (or below), 1 at COST_HI (or above). */
export function costUnit(cost: number): number {
  const t = Math.log(cost / COST_LO) / Math.log(COST_HI / COST_LO);
  return Math.min(1, Math.max(0, Number.isNaN(t) ? 1 : t));
}

/** The inverse of costUnit on [0, 1]. */
export function unitCost(t: number): number {
  return COST_LO * (COST_HI / COST_LO) ** t;
}

/** Hue from green (120°) to red (0°); HSL for three.js Color.setHSL and CSS. */
export function costHsl(cost: number): [h: number, s: number, l: number] {
  return [(1 - costUnit(cost)) / 3, 0.85, 0.45];
}

/** Finite costs per bin; unstable (non-finite) samples counted apart. */
export function costHistogram(costs: ArrayLike<number>): { bins: Uint32Array; unstable: number } {
  const bins = new Uint32Array(COST_BINS);
  let unstable = 0;
  for (let i = 0; i < costs.length; i++) {
    const c = costs[i];
    if (!Number.isFinite(c)) unstable++;
    else bins[Math.min(COST_BINS - 1, Math.floor(costUnit(c) * COST_BINS))]++;
  }
  return { bins, unstable };
}
