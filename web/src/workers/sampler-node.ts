// Sampler worker in Node: the shared host over worker_threads' port.
import { parentPort } from 'node:worker_threads';

import { loadCoreNode } from '../engine/load-node';
import { createSamplerHost } from '../tracking/sampler-host';
import type { ToWorker } from '../tracking/protocol';

const port = parentPort!;
const handle = createSamplerHost(loadCoreNode, (msg, transfer) => port.postMessage(msg, transfer));
// one message at a time, in order (the pool sends one batch per worker)
let chain = Promise.resolve();
port.on('message', (msg: ToWorker) => {
  chain = chain.then(() => handle(msg));
});
