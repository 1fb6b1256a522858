// The prior in the browser: a PriorRun that asks the prior worker
// (web/src/workers/prior.worker.ts), for the tracker worker's Distribution.
import type { PriorReply, PriorRequest } from '../workers/prior.worker';
import type { PriorOutputs } from './model';
import type { PriorRun } from './distribution';

export interface BrowserPrior {
  run: PriorRun;
  close: () => void;
}

export function spawnPriorWorker(): BrowserPrior {
  const w = new Worker(new URL('../workers/prior.worker.ts', import.meta.url), { type: 'module' });
  const pending = new Map<number, { resolve: (o: PriorOutputs) => void; reject: (e: Error) => void }>();
  let next = 0;
  const failAll = (e: Error): void => {
    for (const p of pending.values()) p.reject(e);
    pending.clear();
  };
  w.addEventListener('message', (ev: MessageEvent<PriorReply>) => {
    const r = ev.data;
    const p = pending.get(r.id);
    if (!p) return;
    pending.delete(r.id);
    if (r.type === 'result') p.resolve(r.outputs);
    else p.reject(new Error(`prior: ${r.message}`));
  });
  w.addEventListener('error', (ev) => failAll(new Error(`prior worker failed: ${ev.message || 'unknown error'}`)));
  w.addEventListener('messageerror', () => failAll(new Error('prior worker message could not be read')));
  return {
    run: (inputs) => new Promise((resolve, reject) => {
      const id = next++;
      pending.set(id, { resolve, reject });
      w.postMessage({ type: 'run', id, inputs } satisfies PriorRequest);
    }),
    close: () => {
      failAll(new Error('prior worker closed'));
      w.terminate();
    },
  };
}
