// The evaluation's methods in Node: the prior is read from models/prior.onnx
// (or the file given). A missing model makes the method unavailable, with
// the reason, so the report says so instead of leaving it out; a model that
// is there but cannot be loaded is an error.
import { existsSync } from 'node:fs';
import { relative } from 'node:path';

import { repoRoot } from '../engine/load-node';
import { priorDistribution } from '../prior/distribution';
import { DEFAULT_PRIOR, loadPriorNode } from '../prior/load-node';
import { METHOD_LABELS, methodHooks, type MethodHooks, type MethodName } from './methods';

export type LoadedMethod =
  | { name: MethodName; label: string; available: true; hooks: MethodHooks; release: () => Promise<void> }
  | { name: MethodName; label: string; available: false; reason: string };

/** `defensive`: the prior's defensive share (methodHooks). */
export async function loadMethodNode(name: MethodName, priorPath: string = DEFAULT_PRIOR, defensive = 0): Promise<LoadedMethod> {
  const label = METHOD_LABELS[name] + (defensive ? `, ${Math.round(100 * defensive)} % of the samples from the Gaussian around the reference` : '');
  if (name !== 'prior') return { name, label, available: true, hooks: methodHooks(name, undefined, defensive), release: async () => {} };
  if (!existsSync(priorPath)) {
    return { name, label, available: false, reason: `${relative(repoRoot, priorPath) || priorPath} not found (npm run train makes it)` };
  }
  const { model } = await loadPriorNode(priorPath);
  return { name, label, available: true, hooks: methodHooks(name, priorDistribution((x) => model.run(x)), defensive), release: () => model.release() };
}
