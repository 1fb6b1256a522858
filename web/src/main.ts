// Start page: shows that the engine runs in a Worker (version, live step rate).
const $ = (id: string): HTMLElement => document.getElementById(id)!;

const worker = new Worker(new URL('./workers/engine-probe.worker.ts', import.meta.url), { type: 'module' });
worker.onmessage = (ev: MessageEvent) => {
  const msg = ev.data;
  if (msg.type === 'ready') {
    $('engine-version').textContent = msg.version;
    $('engine-model').textContent = msg.model;
  } else if (msg.type === 'rate') {
    $('engine-rate').textContent = `${Math.round(msg.stepsPerSecond).toLocaleString('en-US')} steps/s`;
  } else if (msg.type === 'error') {
    $('engine-error').textContent = `Engine failed: ${msg.message}`;
    $('engine-error').hidden = false;
  }
};
worker.onerror = (ev) => {
  $('engine-error').textContent = `Engine worker failed: ${ev.message}`;
  $('engine-error').hidden = false;
};
