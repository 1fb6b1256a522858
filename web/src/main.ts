// Start page: the default physical character standing on the ground, simulated
// live in a Worker (workers/character-demo.worker.ts) and drawn here, with the
// engine version and the step rate in a small panel.
import { CharacterMesh } from './view/character-mesh';
import { SceneView } from './view/scene';
import type { DemoMessage } from './workers/character-demo.worker';
import type { TrackerMessage, TrackerRequest } from './workers/tracker.worker';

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

// ---- tracking the demo motion (tracker worker with its own sampler pool) ----

const trackForm = $('track-form') as HTMLFormElement;
const input = (id: string): HTMLInputElement => $(id) as HTMLInputElement;
let tracker: Worker | null = null;

function parseFrameRange(v: string): [number, number] {
  const m = /^\s*(\d+)\s*:\s*(\d+)\s*$/.exec(v);
  if (!m || Number(m[2]) <= Number(m[1])) throw new Error(`Frames must look like A:B with B > A (e.g. 0:89), got '${v}'`);
  return [Number(m[1]), Number(m[2])];
}

trackForm.addEventListener('submit', (ev) => {
  ev.preventDefault();
  let frames: [number, number];
  try {
    frames = parseFrameRange(input('track-frames').value);
  } catch (e) {
    $('track-status').textContent = (e as Error).message;
    return;
  }
  const settings = {
    samples: Number(input('track-samples').value), saved: Number(input('track-saved').value),
    seed: Number(input('track-seed').value), first: frames[0], last: frames[1],
  };
  tracker?.terminate();
  tracker = new Worker(new URL('./workers/tracker.worker.ts', import.meta.url), { type: 'module' });
  ($('track-start') as HTMLButtonElement).disabled = true;
  ($('track-cancel') as HTMLButtonElement).disabled = false;
  $('track-status').textContent = 'starting…';
  $('track-hash').textContent = '–';
  tracker.onmessage = (e: MessageEvent<TrackerMessage>) => {
    const m = e.data;
    const progress = $('track-progress') as HTMLProgressElement;
    if (m.type === 'progress') {
      progress.max = m.total;
      progress.value = m.done;
      $('track-status').textContent =
        `${m.done}/${m.total} frames · ${fmt(m.framesPerSecond, 2)} frames/s · ETA ${fmt(m.etaSeconds)} s · best cost ${fmt(m.bestCost, 2)}`;
      return;
    }
    ($('track-start') as HTMLButtonElement).disabled = false;
    ($('track-cancel') as HTMLButtonElement).disabled = true;
    if (m.type === 'error') {
      $('track-status').textContent = `Tracking failed: ${m.message}`;
      return;
    }
    $('track-hash').textContent = m.hash;
    $('track-hash').title = `reference hash ${m.referenceHash}`;
    $('track-status').textContent =
      `${m.cancelled ? 'cancelled' : m.success ? 'success' : `failed at frames ${m.failedFrames.join(', ')}`}: ` +
      `${m.frames} frames in ${fmt(m.seconds, 1)} s, ${fmt(m.samplesPerSecond)} samples/s`;
  };
  tracker.onerror = (e) => {
    $('track-status').textContent = `Tracker worker failed: ${e.message}`;
    ($('track-start') as HTMLButtonElement).disabled = false;
  };
  const request: TrackerRequest = { type: 'track', source: { kind: 'demo' }, settings, workers: Math.max(1, Math.min(4, navigator.hardwareConcurrency || 2)) };
  tracker.postMessage(request);
});

$('track-cancel').addEventListener('click', () => {
  const request: TrackerRequest = { type: 'cancel' };
  tracker?.postMessage(request);
});
