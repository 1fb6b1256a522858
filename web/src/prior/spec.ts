// models/prior.json: what the prior's ONNX graph takes and gives (written by
// training/export.py). Read with typed errors, so a wrong or foreign file is
// refused before any tracking starts.
import { TARGET_DOF } from '../engine/core';
import { STATE_DIM } from './state';

export const PRIOR_FORMAT = 'mocon-prior/1';
/** Input order of the graph, each batch × 114 float32 (layout of state.ts). */
export const PRIOR_INPUTS = ['state', 'reference_prev', 'reference'] as const;
/** Outputs, each batch × 51 float32: mean and std of the target-pose offset. */
export const PRIOR_OUTPUTS = ['mean', 'std'] as const;

export interface PriorSpec {
  format: typeof PRIOR_FORMAT;
  onnx: { file: string; sha256: string; opset: number };
  metrics?: unknown;
}

function fail(file: string, field: string, expected: string, got: unknown): never {
  const shown = typeof got === 'string' ? `'${got}'` : JSON.stringify(got);
  throw new Error(`${file}: field '${field}' must be ${expected}, got ${shown === undefined ? 'nothing' : shown.slice(0, 80)}`);
}

function checkTensors(file: string, field: string, list: unknown, names: readonly string[], dim: number): void {
  if (!Array.isArray(list) || list.length !== names.length) fail(file, field, `a list of ${names.length} tensors (${names.join(', ')})`, list);
  list.forEach((t: { name?: unknown; shape?: unknown; dtype?: unknown }, i) => {
    if (t?.name !== names[i]) fail(file, `${field}[${i}].name`, `'${names[i]}'`, t?.name);
    const s = t.shape;
    if (!Array.isArray(s) || s.length !== 2 || s[0] !== 'batch' || s[1] !== dim) fail(file, `${field}[${i}].shape`, `["batch", ${dim}]`, s);
    if (t.dtype !== 'float32') fail(file, `${field}[${i}].dtype`, "'float32'", t.dtype);
  });
}

/** Parses and checks prior.json; `file` names it in errors. */
export function parsePriorSpec(text: string, file: string): PriorSpec {
  let j: Record<string, unknown>;
  try {
    j = JSON.parse(text) as Record<string, unknown>;
  } catch (e) {
    throw new Error(`${file}: not JSON (${(e as Error).message})`);
  }
  if (j === null || typeof j !== 'object' || Array.isArray(j)) fail(file, '(top level)', 'an object', j);
  if (j.format !== PRIOR_FORMAT) fail(file, 'format', `'${PRIOR_FORMAT}'`, j.format);
  checkTensors(file, 'inputs', j.inputs, PRIOR_INPUTS, STATE_DIM);
  checkTensors(file, 'outputs', j.outputs, PRIOR_OUTPUTS, TARGET_DOF);
  const o = j.onnx as Record<string, unknown> | undefined;
  if (typeof o?.file !== 'string') fail(file, 'onnx.file', 'the ONNX file name', o?.file);
  if (typeof o.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(o.sha256)) fail(file, 'onnx.sha256', '64 hex digits', o.sha256);
  return j as unknown as PriorSpec;
}
