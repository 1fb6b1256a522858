// Prior inference for npm run bench: one frame's call of the learned prior
// in onnxruntime-web (wasm backend, one thread) in Node, as the tracker makes
// it (input built from the states and the reference, then the network), for
// the paper's K = 20 start states and the robust mode's K = 400. The prior
// runs once per start state and frame, so its cost is set against the
// frame's sampling time: it should stay under 10 % of it.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import type { Core } from '../web/src/engine/core';
import { repoRoot } from '../web/src/engine/load-node';
import { demoMotion } from '../web/src/motion/demo';
import { priorInputs } from '../web/src/prior/distribution';
import { DEFAULT_PRIOR, loadPriorNode } from '../web/src/prior/load-node';
import { initialState, makeReference } from '../web/src/tracking/reference';

const BATCHES = [20, 100, 250, 400] as const;
const WARMUP = 20;
const RUNS: Record<number, number> = { 20: 1000, 100: 300, 250: 100, 400: 100 };
const TARGET_SHARE = 0.1;

export interface PriorBatch {
  k: number;
  medianMs: number;
  p90Ms: number;
  inputsMs: number;
}

export interface PriorBench {
  batches: PriorBatch[];
  onnxBytes: number;
}

const quantile = (xs: number[], q: number): number => [...xs].sort((a, b) => a - b)[Math.floor(q * (xs.length - 1))];

export async function benchPrior(core: Core): Promise<PriorBench | null> {
  if (!existsSync(DEFAULT_PRIOR)) return null;
  const { model } = await loadPriorNode(DEFAULT_PRIOR);
  const ch = core.buildCharacter();
  const sim = ch.simulate();
  const ref = makeReference(demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8')), ch, sim);
  const S = sim.dims.state;
  sim.free();
  ch.free();
  const t = 100;
  const batches: PriorBatch[] = [];
  for (const k of BATCHES) {
    // K start states: the reference's own states at the 100 frames before t, in turn
    const states = new Float64Array(k * S);
    for (let i = 0; i < k; i++) states.set(initialState(ref, t - 100 + (i % 100), S), i * S);
    const x = priorInputs(ref, t, states, k);
    for (let i = 0; i < WARMUP; i++) await model.run(x);
    const runs: number[] = [];
    for (let i = 0; i < RUNS[k]; i++) {
      const a = performance.now();
      await model.run(x);
      runs.push(performance.now() - a);
    }
    const a = performance.now();
    for (let i = 0; i < RUNS[k]; i++) priorInputs(ref, t, states, k);
    batches.push({ k, medianMs: quantile(runs, 0.5), p90Ms: quantile(runs, 0.9), inputsMs: (performance.now() - a) / RUNS[k] });
  }
  await model.release();
  return { batches, onnxBytes: readFileSync(DEFAULT_PRIOR).length };
}

/** The section; `frameMs`: one frame of N = 1000 samples on one worker (the real-tracking rate of the same run). */
export function priorLines(b: PriorBench | null, frameMs: number): string[] {
  const head = ['## Prior inference (onnxruntime-web, wasm backend, 1 thread, Node; one call per frame for K start states)', ''];
  if (b === null) return [...head, '`models/prior.onnx` is missing: nothing measured.', ''];
  return [
    ...head,
    `\`models/prior.onnx\` (${(b.onnxBytes / 2 ** 20).toFixed(1)} MB), ${BATCHES.map((k) => `${RUNS[k]} calls for K = ${k}`).join(', ')}, after ${WARMUP} warm-up calls on the same input. ` +
      `The frames it is set against: N = 1000 samples on one worker at this run's real-tracking rate, ${frameMs.toFixed(0)} ms, and N = 250 (the prior's gate), ${(frameMs / 4).toFixed(0)} ms; K is at most N. The target is under ${100 * TARGET_SHARE} % of the frame.`,
    '',
    '| K | network, median ms | network, 90th percentile ms | input (TypeScript), ms | (network + input) ÷ frame of N = 1000 | ÷ frame of N = 250 |',
    '|---:|---:|---:|---:|---:|---:|',
    ...b.batches.map((x) => {
      const share = (n: number): string => (x.k > n ? '–' : `${(100 * (x.medianMs + x.inputsMs) / (frameMs * n / 1000)).toFixed(1)} %`);
      return `| ${x.k} | ${x.medianMs.toFixed(2)} | ${x.p90Ms.toFixed(2)} | ${x.inputsMs.toFixed(2)} | ${share(1000)} | ${share(250)} |`;
    }),
    '',
  ];
}
