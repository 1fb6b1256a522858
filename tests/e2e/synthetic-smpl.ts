// A tiny SMPL-format body model made by the tests themselves (the official
// model is licensed and never used): a cube of 8 vertices around each
// neutral joint, bound to that joint, the regressor the cube's mean (so the
// mean shape's joints are the neutral ones), and two made-up shape
// directions: beta 0 makes the body taller, beta 1 wider.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { zipSync } from 'fflate';

import { writeNpy } from '../../web/src/motion/npy';

// The project's table of SMPL facts (skeleton.ts imports it as JSON, which
// Playwright's loader cannot).
const table = JSON.parse(readFileSync(resolve('wasm/data/smpl_neutral.json'), 'utf8')) as { parents: number[]; joints: number[][] };
const SMPL_PARENTS = table.parents;
const SMPL_REST = table.joints;

const HALF = 0.045; // m, half the cube's edge
// Two triangles per face, outward, over the corners (±x, ±y, ±z) numbered by bits x=1 y=2 z=4.
const CUBE_FACES = [[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4], [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]];

export const SYNTHETIC_VERTICES = 24 * 8;

/** Arrays of the file; `patch` replaces (or with null removes) an entry. */
export function syntheticSmplModel(patch: Record<string, Uint8Array | null> = {}): Uint8Array {
  const V = SYNTHETIC_VERTICES;
  const v = new Float64Array(V * 3);
  const dirs = new Float64Array(V * 3 * 2);
  const reg = new Float64Array(24 * V);
  const weights = new Float64Array(V * 24);
  const faces: number[] = [];
  SMPL_REST.forEach((j, jn) => {
    for (let c = 0; c < 8; c++) {
      const vi = jn * 8 + c;
      const corner = [c & 1 ? HALF : -HALF, c & 2 ? HALF : -HALF, c & 4 ? HALF : -HALF];
      for (let a = 0; a < 3; a++) v[vi * 3 + a] = j[a] + corner[a];
      dirs[(vi * 3 + 1) * 2 + 0] = 0.05 * (j[1] - SMPL_REST[0][1]);
      dirs[(vi * 3 + 0) * 2 + 1] = 0.04 * j[0];
      dirs[(vi * 3 + 2) * 2 + 1] = 0.04 * j[2];
      reg[jn * V + vi] = 1 / 8;
      weights[vi * 24 + jn] = 1;
    }
    for (const f of CUBE_FACES) faces.push(...f.map((k) => jn * 8 + k));
  });
  const parents = SMPL_PARENTS.map((p) => (p < 0 ? 4294967295 : p));
  const files: Record<string, Uint8Array> = {
    'v_template.npy': writeNpy([V, 3], v),
    'shapedirs.npy': writeNpy([V, 3, 2], dirs),
    'J_regressor.npy': writeNpy([24, V], reg),
    'kintree_table.npy': writeNpy([2, 24], [...parents, ...SMPL_PARENTS.map((_, i) => i)]),
    'weights.npy': writeNpy([V, 24], weights),
    'f.npy': writeNpy([faces.length / 3, 3], faces),
  };
  for (const [k, val] of Object.entries(patch)) {
    if (val === null) delete files[k];
    else files[k] = val;
  }
  return zipSync(files);
}
