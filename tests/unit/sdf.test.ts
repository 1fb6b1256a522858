// The scene SDF through the wasm build: analytic box distances, gradients,
// errors that name the bad vertex or triangle and leave the module usable.
import { beforeAll, describe, expect, it } from 'vitest';

import { buildSdf, EngineError, type Core } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';

let core: Core;
beforeAll(async () => {
  core = await loadCoreNode();
});

/** An axis-aligned box as 12 outward-facing triangles. */
export function boxMesh(c: number[], h: number[]): { vertices: Float64Array; triangles: Int32Array } {
  const v: number[] = [];
  for (let i = 0; i < 8; i++) v.push(c[0] + (i & 1 ? h[0] : -h[0]), c[1] + (i & 2 ? h[1] : -h[1]), c[2] + (i & 4 ? h[2] : -h[2]));
  const quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
  const t = quads.flatMap((q) => [q[0], q[1], q[2], q[0], q[2], q[3]]);
  return { vertices: Float64Array.from(v), triangles: Int32Array.from(t) };
}

function boxDistance(p: number[], c: number[], h: number[]): number {
  const q = p.map((x, a) => Math.abs(x - c[a]) - h[a]);
  return Math.hypot(...q.map((x) => Math.max(x, 0))) + Math.min(Math.max(...q), 0);
}

describe('scene SDF (wasm)', () => {
  it('matches the analytic distance of a box within half a voxel', () => {
    const c = [0.2, 0.1, 0.3];
    const h = [0.6, 0.4, 0.3];
    const { vertices, triangles } = boxMesh(c, h);
    const sdf = buildSdf(core, vertices, triangles, 48, 0.2);
    try {
      const { size, origin, spacing } = sdf.info;
      expect(Math.max(...size)).toBe(48);
      const pts: number[] = [];
      let s = 1;
      const rand = (): number => ((s = (s * 16807) % 2147483647) / 2147483647);
      for (let i = 0; i < 3000; i++) for (let a = 0; a < 3; a++) pts.push(origin[a] + rand() * (size[a] - 1) * spacing);
      const { distances, gradients } = sdf.query(pts, true);
      let worst = 0;
      for (let i = 0; i < 3000; i++) worst = Math.max(worst, Math.abs(distances[i] - boxDistance(pts.slice(3 * i, 3 * i + 3), c, h)));
      expect(worst).toBeLessThanOrEqual(0.5 * spacing);
      // straight above the top face the gradient is +z
      const top = sdf.query([c[0], c[1], c[2] + h[2] + 0.1], true);
      expect(top.distances[0]).toBeCloseTo(0.1, 6);
      expect(Array.from(top.gradients!)).toEqual([expect.closeTo(0, 6), expect.closeTo(0, 6), expect.closeTo(1, 6)]);
      expect(gradients!.length).toBe(9000);
    } finally {
      sdf.free();
    }
  });

  it('rejects bad meshes and points with the core message, and stays usable', () => {
    const { vertices, triangles } = boxMesh([0, 0, 0], [1, 1, 1]);
    const nan = vertices.slice();
    nan[7] = NaN;
    expect(() => buildSdf(core, nan, triangles)).toThrow(new EngineError('sdf: vertex 2 has a non-finite y'));
    const bad = triangles.slice();
    bad[5] = 99;
    expect(() => buildSdf(core, vertices, bad)).toThrow('sdf: triangle 1 refers to vertex 99, but the mesh has 8 vertices');
    expect(() => buildSdf(core, new Float64Array(), new Int32Array())).toThrow('sdf: the mesh has no triangles');
    const ok = buildSdf(core, vertices, triangles, 16, 0.1);
    expect(() => ok.query([0, Infinity, 0])).toThrow('mc_sdf_query: point 0 is not finite');
    expect(ok.query([0, 0, 0]).distances[0]).toBeLessThan(-0.9);
    ok.free();
    expect(() => ok.query([0, 0, 0])).toThrow('SceneSdf used after free()');
  });
});
