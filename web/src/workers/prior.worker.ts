// Prior worker (browser): the learned prior in onnxruntime-web's wasm backend,
// off the tracker worker's thread. Vite bundles the ONNX graph, its
// description and onnxruntime's .wasm as assets, so dist/ works from any
// static host; the description (normalisation tables, tens of KB) is
// fetched with the graph when the prior is first used, not carried in the
// worker's JavaScript. In: PriorRequest; out: PriorReply.
import * as ort from 'onnxruntime-web/wasm';
import ortWasmUrl from 'onnxruntime-web/ort-wasm-simd-threaded.wasm?url';

import modelUrl from '../../../models/prior.onnx?url';
import specUrl from '../../../models/prior.json?url';
import { PriorModel, type PriorInputs, type PriorOutputs } from '../prior/model';
import { parsePriorSpec } from '../prior/spec';

export type PriorRequest = { type: 'run'; id: number; inputs: PriorInputs };
export type PriorReply = { type: 'result'; id: number; outputs: PriorOutputs } | { type: 'error'; id: number; message: string };

ort.env.wasm.wasmPaths = { wasm: ortWasmUrl };

let model: Promise<PriorModel> | null = null;

async function fetched(url: string, what: string): Promise<Response> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`cannot fetch the ${what} (${url}): HTTP ${res.status}`);
  return res;
}

async function load(): Promise<PriorModel> {
  const spec = parsePriorSpec(await (await fetched(specUrl, 'prior description')).text(), 'models/prior.json');
  const graph = new Uint8Array(await (await fetched(modelUrl, 'prior model')).arrayBuffer());
  return PriorModel.create(ort, graph, spec, 'models/prior.onnx');
}

// one request at a time, in order: the tracker awaits each frame's answer anyway
let chain = Promise.resolve();
self.onmessage = (ev: MessageEvent<PriorRequest>) => {
  const { id, inputs } = ev.data;
  chain = chain.then(async () => {
    try {
      model ??= load();
      const outputs = await (await model).run(inputs);
      postMessage({ type: 'result', id, outputs } satisfies PriorReply, { transfer: [outputs.mean.buffer, outputs.std.buffer] });
    } catch (e) {
      model = null;
      postMessage({ type: 'error', id, message: e instanceof Error ? e.message : String(e) } satisfies PriorReply);
    }
  });
};
