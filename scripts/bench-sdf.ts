// The SDF section of npm run bench: build time and memory of the scene SDF
// (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.6) for a
// 100k-triangle closed mesh at 256 samples per axis,
// native and wasm in the same run.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { buildSdf, type Core } from '../web/src/engine/core';
import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';

export const SDF_RESOLUTION = 256;
const SDF_MARGIN = 0.05;
const SDF_ROUNDS = 3;

/** A closed, bumpy UV sphere (radius 0.5 m ± 10 %) of 4 (rings - 1) segments … triangles: rings 158 → 99,224. */
export function bumpySphere(rings: number): { vertices: Float64Array; triangles: Int32Array } {
  const segments = 2 * rings;
  const v: number[] = [0, 0, 0.5];
  for (let i = 1; i < rings; i++) {
    const th = (Math.PI * i) / rings;
    for (let j = 0; j < segments; j++) {
      const ph = (2 * Math.PI * j) / segments;
      const r = 0.5 * (1 + 0.1 * Math.sin(5 * th) * Math.cos(3 * ph));
      v.push(r * Math.sin(th) * Math.cos(ph), r * Math.sin(th) * Math.sin(ph), r * Math.cos(th));
    }
  }
  v.push(0, 0, -0.5);
  const bottom = v.length / 3 - 1;
  const ring = (i: number, j: number): number => 1 + (i - 1) * segments + (j % segments);
  const t: number[] = [];
  for (let j = 0; j < segments; j++) t.push(0, ring(1, j), ring(1, j + 1));
  for (let i = 1; i + 1 < rings; i++) {
    for (let j = 0; j < segments; j++) t.push(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
  }
  for (let j = 0; j < segments; j++) t.push(bottom, ring(rings - 1, j + 1), ring(rings - 1, j));
  return { vertices: Float64Array.from(v), triangles: Int32Array.from(t) };
}

/** The mesh file mocon_native sdf-bench reads: int32 nv, nt; nv × 3 float64; nt × 3 int32 (little-endian). */
function meshFile(vertices: Float64Array, triangles: Int32Array): Uint8Array {
  const out = new Uint8Array(8 + vertices.byteLength + triangles.byteLength);
  const dv = new DataView(out.buffer);
  dv.setInt32(0, vertices.length / 3, true);
  dv.setInt32(4, triangles.length / 3, true);
  out.set(new Uint8Array(vertices.buffer, vertices.byteOffset, vertices.byteLength), 8);
  out.set(new Uint8Array(triangles.buffer, triangles.byteOffset, triangles.byteLength), 8 + vertices.byteLength);
  return out;
}

export interface SdfBench {
  triangles: number;
  size: [number, number, number];
  nativeSeconds: number;
  wasmSeconds: number;
  peakBytes: number;
  /** growth of a fresh wasm module's linear memory during one build */
  wasmHeapGrowth: number;
}

export async function benchSdf(core: Core): Promise<SdfBench> {
  const { vertices, triangles } = bumpySphere(158);
  const dir = mkdtempSync(join(tmpdir(), 'mocon-sdf-'));
  const file = join(dir, 'mesh.bin');
  writeFileSync(file, meshFile(vertices, triangles));
  const tool = resolve(repoRoot, '.cache/build/native/mocon_native');
  let nativeSeconds = Infinity;
  let wasmSeconds = Infinity;
  let size: [number, number, number] = [0, 0, 0];
  let peakBytes = 0;
  try {
    for (let r = 0; r < SDF_ROUNDS; r++) {
      const out = JSON.parse(execFileSync(tool, ['sdf-bench', file, String(SDF_RESOLUTION), String(SDF_MARGIN)], { encoding: 'utf8' }));
      nativeSeconds = Math.min(nativeSeconds, out.seconds);
      const t0 = performance.now();
      const sdf = buildSdf(core, vertices, triangles, SDF_RESOLUTION, SDF_MARGIN);
      wasmSeconds = Math.min(wasmSeconds, (performance.now() - t0) / 1000);
      size = sdf.info.size;
      peakBytes = sdf.info.peakBytes;
      sdf.free();
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  const fresh = await loadCoreNode();
  const before = fresh.mod.HEAPU8.byteLength;
  buildSdf(fresh, vertices, triangles, SDF_RESOLUTION, SDF_MARGIN).free();
  return { triangles: triangles.length / 3, size, nativeSeconds, wasmSeconds, peakBytes, wasmHeapGrowth: fresh.mod.HEAPU8.byteLength - before };
}

export function sdfLines(b: SdfBench): string[] {
  const mb = (n: number): string => (n / 1e6).toFixed(1);
  return [
    `## Scene SDF (docs/scenes.md; ${b.triangles.toLocaleString('en-US')}-triangle closed mesh, ${b.size.join(' × ')} samples, best of ${SDF_ROUNDS} alternating rounds)`,
    '',
    '| what | value |',
    '|---|---:|',
    `| native build, s | ${b.nativeSeconds.toFixed(2)} |`,
    `| wasm build (Node), s | ${b.wasmSeconds.toFixed(2)} |`,
    `| wasm / native time | ${(b.wasmSeconds / b.nativeSeconds).toFixed(2)} |`,
    `| peak memory of the build (grid + scratch), MB | ${mb(b.peakBytes)} |`,
    `| growth of a fresh wasm module's memory during one build (mesh copy included), MB | ${mb(b.wasmHeapGrowth)} |`,
    '',
  ];
}
