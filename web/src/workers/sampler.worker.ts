// Sampler worker in the browser: the shared host over the Worker's port.
import { loadCoreBrowser } from '../engine/load-browser';
import { createSamplerHost } from '../tracking/sampler-host';
import type { ToWorker } from '../tracking/protocol';

const handle = createSamplerHost(loadCoreBrowser, (msg, transfer) => postMessage(msg, { transfer }));
let chain = Promise.resolve();
self.onmessage = (ev: MessageEvent<ToWorker>) => {
  chain = chain.then(() => handle(ev.data));
};
