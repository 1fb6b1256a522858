// Start page: the default physical character standing on the ground, simulated
// live in a Worker (workers/character-demo.worker.ts) and drawn here, with the
// engine version and the step rate in a small panel.
import { CharacterMesh } from './view/character-mesh';
import { SceneView } from './view/scene';
import type { DemoMessage } from './workers/character-demo.worker';

const $ = (id: string): HTMLElement => document.getElementById(id)!;
const fmt = (v: number, digits = 0): string => v.toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits });

const errors: string[] = [];
function showError(message: string): void {
  errors.push(message);
  const el = $('engine-error');
  el.textContent = errors.join('\n');
  el.hidden = false;
}

function createView(): SceneView | null {
  try {
    const view = new SceneView($('view'));
    view.canvas.addEventListener('webglcontextlost', (ev) => {
      ev.preventDefault();
      showError('The 3D view lost its WebGL context (GPU reset or too many pages using WebGL); reload the page.');
    });
    view.start();
    return view;
  } catch (e) {
    showError(`3D view unavailable: ${e instanceof Error ? e.message : String(e)}. The simulation still runs; WebGL is needed to draw it.`);
    return null;
  }
}

const view = createView();
let character: CharacterMesh | null = null;
let pending: Float64Array | null = null; // latest poses, applied at the next frame
let firstFrameShown = false;
let pelvis = 1; // body index of the root link, from the description

view?.addFrameCallback(() => {
  if (character === null || pending === null) return;
  character.setPoses(pending);
  pending = null;
  if (!firstFrameShown) {
    firstFrameShown = true;
    // Runs after this frame's render, which follows the callbacks synchronously.
    queueMicrotask(() => ($('first-frame').textContent = `${fmt(performance.now())} ms`));
  }
});

const worker = new Worker(new URL('./workers/character-demo.worker.ts', import.meta.url), { type: 'module' });
worker.onmessage = (ev: MessageEvent<DemoMessage>) => {
  const msg = ev.data;
  switch (msg.type) {
    case 'ready': {
      $('engine-version').textContent = msg.version;
      $('engine-model').textContent = msg.model;
      const caption = $('demo-caption');
      caption.textContent =
        `PD gains ×${msg.gainScale} for this idle demo; tracking uses the seed's Table 1 gains. ` +
        `Restarts every ${msg.resetPeriod} s of simulated time.`;
      caption.hidden = false;
      pelvis = Math.max(0, msg.description.bodies.findIndex((b) => b.parent === 0));
      if (view) {
        try {
          character = new CharacterMesh(msg.description);
          view.world.add(character.group);
        } catch (e) {
          showError(`Cannot draw the character: ${e instanceof Error ? e.message : String(e)}`);
        }
      }
      break;
    }
    case 'poses':
      pending = msg.poses;
      $('sim-time').textContent = `${fmt(msg.time, 1)} s`;
      $('pelvis-height').textContent = `${fmt(msg.poses[7 * pelvis + 2], 3)} m`; // z-up
      break;
    case 'rate':
      $('engine-rate').textContent = `${fmt(msg.stepsPerSecond)} steps/s`;
      break;
    case 'error':
      showError(msg.fatal ? `Engine failed: ${msg.message}` : `Engine: ${msg.message}`);
      break;
  }
};
worker.onerror = (ev) => showError(`Engine worker failed: ${ev.message || 'could not start (see the browser console)'}`);

window.addEventListener('pagehide', () => {
  worker.terminate();
  character?.dispose();
  view?.dispose();
});
