// The browser's WorkerPort: a module Web Worker running sampler.worker.ts.
import type { Spawn, WorkerPort } from './pool';
import type { FromWorker } from './protocol';

export const spawnBrowserWorker: Spawn = (): WorkerPort => {
  const w = new Worker(new URL('../workers/sampler.worker.ts', import.meta.url), { type: 'module' });
  return {
    post: (msg) => w.postMessage(msg),
    onMessage: (cb) => w.addEventListener('message', (ev: MessageEvent<FromWorker>) => cb(ev.data)),
    onFailure: (cb) => {
      w.addEventListener('error', (ev) => {
        // handled here (the pool replaces the worker and reruns its batch, or
        // ends the run with this message): not also an uncaught error of the
        // tracker worker
        ev.preventDefault();
        cb(new Error(ev.message || 'sampler worker failed'));
      });
      w.addEventListener('messageerror', () => cb(new Error('sampler worker message could not be read')));
    },
    terminate: () => w.terminate(),
  };
};
