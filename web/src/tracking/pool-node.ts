// Node's WorkerPort: a worker_thread running web/src/workers/sampler-node.mjs.
import { Worker } from 'node:worker_threads';

import type { Spawn, WorkerPort } from './pool';
import type { FromWorker } from './protocol';

const entry = new URL('../workers/sampler-node.mjs', import.meta.url);

export const spawnNodeWorker: Spawn = (): WorkerPort => {
  const w = new Worker(entry);
  let exiting = false;
  return {
    post: (msg) => w.postMessage(msg),
    onMessage: (cb) => w.on('message', (m: FromWorker) => cb(m)),
    onFailure: (cb) => {
      w.on('error', (e) => cb(e));
      w.on('exit', (code) => {
        if (!exiting) cb(new Error(`sampler worker exited with code ${code}`));
      });
    },
    terminate: () => {
      exiting = true;
      void w.terminate();
    },
  };
};
