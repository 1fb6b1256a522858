// The prior in Node (CLI, tests, benchmarks): models/prior.onnx and the
// prior.json beside it, run in-process by onnxruntime-web's wasm backend.
import { existsSync, readFileSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';

import { repoRoot } from '../engine/load-node';
import type { Distribution } from '../tracking/tracker';
import { priorDistribution } from './distribution';
import { PriorModel } from './model';
import { parsePriorSpec, type PriorSpec } from './spec';

export const DEFAULT_PRIOR = resolve(repoRoot, 'models/prior.onnx');

/** prior.json beside the .onnx file (same stem: x.onnx → x.json). */
export const specPathOf = (onnxPath: string): string => join(dirname(onnxPath), basename(onnxPath).replace(/\.onnx$/i, '') + '.json');

function read(path: string, what: string): Uint8Array {
  if (!existsSync(path)) throw new Error(`${path}: ${what} not found`);
  try {
    return readFileSync(path);
  } catch (e) {
    throw new Error(`cannot read ${path}: ${(e as Error).message}`);
  }
}

export async function loadPriorNode(onnxPath = DEFAULT_PRIOR): Promise<{ model: PriorModel; spec: PriorSpec }> {
  if (!/\.onnx$/i.test(onnxPath)) throw new Error(`--prior: expected an .onnx file, got '${onnxPath}'`);
  const bytes = read(onnxPath, 'the prior model');
  const specPath = specPathOf(onnxPath);
  const spec = parsePriorSpec(new TextDecoder().decode(read(specPath, 'the prior description (prior.json) of the model')), specPath);
  const ort = await import('onnxruntime-web');
  return { model: await PriorModel.create(ort, bytes, spec, onnxPath), spec };
}

export interface NodePrior {
  /** undefined: the tracker's default Gaussian around the reference */
  distribution?: Distribution;
  /** what the run samples from, for the CLI's summary */
  label: string;
  release: () => Promise<void>;
}

/**
 * The sampling distribution of `--prior FILE` / `--prior` (true:
 * models/prior.onnx) / `--no-prior` or neither (false, undefined: the
 * Gaussian around the reference; the prior is off by default until it
 * passes its gate, docs/prior.md). A file that was asked for and is missing
 * or broken is an error, never a silent fallback.
 */
export async function nodePrior(option: string | boolean | undefined): Promise<NodePrior> {
  const none: NodePrior = { label: 'Gaussian around the reference', release: async () => {} };
  if (option === false || option === undefined) return none;
  const path = resolve(option === true ? DEFAULT_PRIOR : option);
  const { model } = await loadPriorNode(path);
  return { distribution: priorDistribution((x) => model.run(x)), label: `prior ${path}`, release: () => model.release() };
}
