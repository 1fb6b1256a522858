// The scene presets (docs/scenes.md): fixed in the world frame, rising along
// +x from 1 m in front of the origin, 2–3 m wide around y = 0, so a motion
// that walks along +x from the origin walks onto them.
// Descriptions are mc_scene_create's flat layout:
//   [floor_z, B, B × (cx cy cz hx hy hz yaw), T, T ? (cx cy hx hy nrow ncol, heights) : ()]

export const PRESET_NAMES = ['stairs', 'box', 'slope'] as const;
export type PresetName = (typeof PRESET_NAMES)[number];

/** Stairs: 4 steps of 0.15 m rise and 0.30 m tread from x = 1 m, then a 2 m landing (top 0.6 m). */
export const STAIRS = { steps: 4, rise: 0.15, tread: 0.3, start: 1.0, landing: 2.0, halfWidth: 1.0 };
/** Box: 0.2 m high, 2 m × 2 m, from x = 1 m to 3 m. */
export const BOX = { height: 0.2, start: 1.0, length: 2.0, halfWidth: 1.0 };
/** Slope: 10° up from x = 1 m to a 0.5 m plateau that ends at x = 5.5 m (a height field, 5 cm apart). */
export const SLOPE = { degrees: 10, start: 1.0, top: 0.5, end: 5.5, halfWidth: 1.5, spacing: 0.05 };

function boxes(list: { x0: number; x1: number; top: number; halfWidth: number }[]): number[] {
  const d = [0, list.length];
  for (const b of list) d.push((b.x0 + b.x1) / 2, 0, b.top / 2, (b.x1 - b.x0) / 2, b.halfWidth, b.top / 2, 0);
  return d;
}

export function presetDescription(name: PresetName): Float64Array {
  switch (name) {
    case 'box':
      return Float64Array.from([...boxes([{ x0: BOX.start, x1: BOX.start + BOX.length, top: BOX.height, halfWidth: BOX.halfWidth }]), 0]);
    case 'stairs': {
      // each step a box from its nosing to the end of the landing: stacked
      // boxes overlap, which the simulator and the SDF (winding number) both take as one solid
      const end = STAIRS.start + STAIRS.steps * STAIRS.tread + STAIRS.landing;
      const steps = Array.from({ length: STAIRS.steps }, (_, k) => ({
        x0: STAIRS.start + k * STAIRS.tread, x1: end, top: (k + 1) * STAIRS.rise, halfWidth: STAIRS.halfWidth,
      }));
      return Float64Array.from([...boxes(steps), 0]);
    }
    case 'slope': {
      const x0 = SLOPE.start - 0.5;
      const ncol = Math.round((SLOPE.end - x0) / SLOPE.spacing) + 1;
      const nrow = Math.round((2 * SLOPE.halfWidth) / SLOPE.spacing) + 1;
      const rise = Math.tan((SLOPE.degrees * Math.PI) / 180);
      const heights: number[] = [];
      for (let r = 0; r < nrow; r++) {
        for (let c = 0; c < ncol; c++) heights.push(Math.min(SLOPE.top, Math.max(0, rise * (x0 + c * SLOPE.spacing - SLOPE.start))));
      }
      const half = ((ncol - 1) * SLOPE.spacing) / 2;
      return Float64Array.from([0, 0, 1, x0 + half, 0, half, ((nrow - 1) * SLOPE.spacing) / 2, nrow, ncol, ...heights]);
    }
  }
}

export function isPresetName(s: string): s is PresetName {
  return (PRESET_NAMES as readonly string[]).includes(s);
}
