// Runs a prior .onnx (with its prior.json) in onnxruntime-web in Node, the
// path the tracker takes, for the parity tests in Python:
//   npx tsx tests/training/ort_web_run.mts MODEL.onnx IN.json OUT.json
// IN: {rows, state, reference_prev, reference} (flat lists); OUT: {mean, std}.
import { readFileSync, writeFileSync } from 'node:fs';

import { loadPriorNode } from '../../web/src/prior/load-node';

const [model, input, output] = process.argv.slice(2);
const x = JSON.parse(readFileSync(input, 'utf8'));
const { model: prior } = await loadPriorNode(model);
const out = await prior.run({
  rows: x.rows, state: Float32Array.from(x.state), reference_prev: Float32Array.from(x.reference_prev), reference: Float32Array.from(x.reference),
});
writeFileSync(output, JSON.stringify({ mean: Array.from(out.mean), std: Array.from(out.std) }));
await prior.release();
