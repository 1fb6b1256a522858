// Fits the refinement's pose prior (docs/scenes.md, "Refinement") and writes
// models/pose-prior.json:  npx tsx scripts/fit-pose-prior.ts [--out FILE]
//
// A Gaussian over the 51 axis-angle values of the character's movable joints,
// fitted on every frame (at 30 Hz) of the real motion data we may ship from:
// CMU 01_01 and 01_03 and Boxing_Toes from Debian's assimp-testmodels
// (scripts/fetch-motion-data.sh puts them in .cache/motion/), each also
// mirrored left-right. The covariance gets a floor of REGULARISATION² on its
// diagonal (three clips do not span every pose). Stored as the mean and the
// whitening matrix W = L⁻¹ of the Cholesky factor Σ = L Lᵀ, so that
// ‖W (a − mean)‖² is the squared Mahalanobis distance the refinement uses.
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { repoRoot } from '../web/src/engine/load-node';
import { readBvh } from '../web/src/motion/bvh-retarget';
import { mirrorMotion } from '../web/src/motion/mirror';
import { resample } from '../web/src/motion/process';
import { POSE_PRIOR_FORMAT, PRIOR_JOINTS, PRIOR_DIM } from '../web/src/refine/prior';
import { parseScriptArgs, scriptCommand } from './args';

const FILES = ['01_01.bvh', '01_03.bvh', 'Boxing_Toes.bvh'];
/** radians: standard deviation added in quadrature on every axis */
const REGULARISATION = 0.05;

function cholesky(a: Float64Array, n: number): Float64Array {
  const l = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = a[i * n + j];
      for (let k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
      if (i === j) {
        if (!(s > 0)) throw new Error(`covariance is not positive definite at ${i}`);
        l[i * n + i] = Math.sqrt(s);
      } else {
        l[i * n + j] = s / l[j * n + j];
      }
    }
  }
  return l;
}

/** Inverse of a lower-triangular matrix (lower-triangular). */
function lowerInverse(l: Float64Array, n: number): Float64Array {
  const w = new Float64Array(n * n);
  for (let c = 0; c < n; c++) {
    for (let i = c; i < n; i++) {
      let s = i === c ? 1 : 0;
      for (let k = c; k < i; k++) s -= l[i * n + k] * w[k * n + c];
      w[i * n + c] = s / l[i * n + i];
    }
  }
  return w;
}

const round = (v: number): number => Number(v.toPrecision(7));

function main(): void {
  const { out } = parseScriptArgs<{ out: string }>(
    scriptCommand('npx tsx scripts/fit-pose-prior.ts', "fits the refinement's Gaussian pose prior to the CMU clips").option('--out <file>', 'where to write it', resolve(repoRoot, 'models/pose-prior.json')),
    process.argv.slice(2),
  );
  const rows: number[][] = [];
  const data = FILES.map((file) => {
    const path = resolve(repoRoot, '.cache/motion', file);
    const text = readFileSync(path, 'utf8');
    const motion = resample(readBvh(text, file), 30);
    for (const m of [motion, mirrorMotion(motion)]) {
      for (let f = 0; f < m.frames; f++) rows.push(PRIOR_JOINTS.flatMap((j) => Array.from(m.poses.subarray(72 * f + 3 * j, 72 * f + 3 * j + 3))));
    }
    return { file, sha256: createHash('sha256').update(readFileSync(path)).digest('hex'), frames30: motion.frames };
  });
  const n = PRIOR_DIM;
  const mean = new Float64Array(n);
  for (const r of rows) for (let i = 0; i < n; i++) mean[i] += r[i] / rows.length;
  const cov = new Float64Array(n * n);
  for (const r of rows) {
    for (let i = 0; i < n; i++) for (let j = 0; j <= i; j++) cov[i * n + j] += ((r[i] - mean[i]) * (r[j] - mean[j])) / (rows.length - 1);
  }
  for (let i = 0; i < n; i++) {
    cov[i * n + i] += REGULARISATION ** 2;
    for (let j = 0; j < i; j++) cov[j * n + i] = cov[i * n + j];
  }
  const whitening = lowerInverse(cholesky(cov, n), n).map(round);
  const meanR = Array.from(mean, round);
  // the mean squared whitened norm over the data itself: ≈ 51 minus what the floor absorbs
  let msq = 0;
  for (const r of rows) {
    for (let i = 0; i < n; i++) {
      let z = 0;
      for (let k = 0; k <= i; k++) z += whitening[i * n + k] * (r[k] - meanR[k]);
      msq += (z * z) / rows.length;
    }
  }
  const json = {
    format: POSE_PRIOR_FORMAT,
    description: 'Gaussian pose prior of the kinematic refinement: axis-angle (SMPL local, radians) of the movable joints; E = |W (a - mean)|^2',
    joints: PRIOR_JOINTS,
    mean: meanR,
    whitening: Array.from(whitening),
    provenance: {
      script: 'scripts/fit-pose-prior.ts',
      data: data.map((d) => ({ ...d, package: 'Debian assimp-testmodels', terms: d.file.startsWith('01_') ? 'CMU Graphics Lab Motion Capture Database: free for research and commercial use' : 'as shipped in assimp-testmodels (see its debian/copyright)' })),
      mirrored: true,
      frames: rows.length,
      regularisation: REGULARISATION,
      meanSquaredNorm: Number(msq.toFixed(3)),
    },
  };
  writeFileSync(out, JSON.stringify(json) + '\n');
  process.stderr.write(`pose prior: ${rows.length} frames (${data.map((d) => `${d.file} ${d.frames30}`).join(', ')}, mirrored), mean |z|^2 ${msq.toFixed(2)} -> ${out}\n`);
}

main();
