// Prior inference for npm run bench: one frame's call of the learned prior
// for K = 20 start states in onnxruntime-web (wasm backend, one thread) in
// Node, as the tracker makes it (input built from the states and the
// reference, then the network). The target is ≤ 2 ms per batch of 20.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import type { Core } from '../web/src/engine/core';
import { repoRoot } from '../web/src/engine/load-node';
import { demoMotion } from '../web/src/motion/demo';
import { priorInputs } from '../web/src/prior/distribution';
import { DEFAULT_PRIOR, loadPriorNode } from '../web/src/prior/load-node';
import { initialState, makeReference } from '../web/src/tracking/reference';

const K = 20;
const WARMUP = 50;
const RUNS = 1000;
const TARGET_MS = 2;

export interface PriorBench {
  medianMs: number;
  p90Ms: number;
  inputsMs: number;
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
  // K distinct start states: the reference's own states at K frames
  const t = 100;
  const states = new Float64Array(K * S);
  for (let i = 0; i < K; i++) states.set(initialState(ref, t - K + i, S), i * S);
  const x = priorInputs(ref, t, states, K);
  for (let i = 0; i < WARMUP; i++) await model.run(x);
  const runs: number[] = [];
  for (let i = 0; i < RUNS; i++) {
    const a = performance.now();
    await model.run(x);
    runs.push(performance.now() - a);
  }
  const a = performance.now();
  for (let i = 0; i < RUNS; i++) priorInputs(ref, t, states, K);
  const inputsMs = (performance.now() - a) / RUNS;
  await model.release();
  return { medianMs: quantile(runs, 0.5), p90Ms: quantile(runs, 0.9), inputsMs, onnxBytes: readFileSync(DEFAULT_PRIOR).length };
}

export function priorLines(b: PriorBench | null): string[] {
  const head = [`## Prior inference (onnxruntime-web, wasm backend, 1 thread, Node; K = ${K} start states per call)`, ''];
  if (b === null) return [...head, '`models/prior.onnx` is missing: nothing measured.', ''];
  return [
    ...head,
    `\`models/prior.onnx\` (${(b.onnxBytes / 2 ** 20).toFixed(1)} MB), ${RUNS} calls after ${WARMUP} warm-up calls on the same input.`,
    '',
    '| what | value |',
    '|---|---:|',
    `| network, median ms per batch of ${K} | ${b.medianMs.toFixed(3)} |`,
    `| network, 90th percentile ms | ${b.p90Ms.toFixed(3)} |`,
    `| input from the states and the reference (TypeScript), ms | ${b.inputsMs.toFixed(3)} |`,
    `| median / target (${TARGET_MS} ms) | ${(b.medianMs / TARGET_MS).toFixed(2)} |`,
    '',
  ];
}
