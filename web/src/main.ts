// The app: the idle physical character on the ground grid (character-demo
// worker), the current motion as a ghost, tracking in the tracker worker
// (sampler pool nested in it) with its candidates drawn live, then the
// result solid with plots, metrics, export and a shareable link.
// Everything heavy (parsing, posing, tracking, metrics, writing files,
// drawing the 3D view) runs in Workers; this thread only wires the panels
// (web/src/ui) and tells the render worker what to show (web/src/view).
import type { PerturbLevel } from './motion/perturb';
import { isSmplModelFile } from './motion/smpl-model';
import type { MotionFormat } from './motion/types';
import { BodyPanel } from './ui/body-model';
import { $, button, errorText, fmt, input, MessageList, select } from './ui/dom';
import { CostLegend } from './ui/cost-legend';
import { ExportPanel } from './ui/export-panel';
import { renderMetrics } from './ui/metrics-summary';
import { installMotionInput, linkReadOptions, ReadPanel, type DroppedFile } from './ui/motion-input';
import { Plots } from './ui/plots';
import { SettingsForm, trackSettings } from './ui/settings';
import { decodeShare, encodeShare, type ShareRead, type ShareState } from './ui/share-link';
import { ScenePanel } from './ui/scene-panel';
import { Timeline } from './ui/timeline';
import { SCENE_MESH_EXTENSIONS } from './scene/mesh-file';
import { ViewClient } from './view/client';
import { MAX_CANDIDATES, MAX_SAVED_DRAWN, type ViewCommand } from './view/commands';
import { DEFAULT_SETTINGS } from './tracking/tracker';
import { fallNote } from './tracking/evaluate';
import { verdictText } from './tracking/summary';
import { DEFAULT_MODE, fallHint, type ModeName } from './tracking/modes';
import type { CharacterDescription } from './engine/core';
import type { DemoMessage } from './workers/character-demo.worker';
import type { MotionSource, TrackerMessage, TrackerRequest } from './workers/tracker.worker';
import type { SceneSource } from './workers/scene-request';

/** Whether the build holds the learned prior (models/prior.onnx); set by vite.config.ts. */
declare const __MOCON_PRIOR__: boolean;

const engineErrors: string[] = [];
function showEngineError(message: string): void {
  engineErrors.push(message);
  const el = $('engine-error');
  el.textContent = engineErrors.join('\n');
  el.hidden = false;
}
const messages = new MessageList($('messages'));

function createView(): ViewClient | null {
  try {
    // Not started yet: the first render waits for the first motion (startView).
    return new ViewClient($('view'), (message, fatal) => {
      if (!fatal) {
        messages.show(message);
        return;
      }
      button('export-screenshot').disabled = true;
      showEngineError(message);
    });
  } catch (e) {
    showEngineError(`3D view unavailable: ${errorText(e)}. The simulation still runs; WebGL is needed to draw it.`);
    return null;
  }
}

const view = createView();
/** Changes what the 3D view shows (drawn in the render worker). */
const show = (c: ViewCommand, transfer: Transferable[] = []): void => view?.send(c, transfer);
// The view draws once the first motion has loaded or failed to. A frame
// drawn before that shows an empty ground and takes a core (software WebGL
// here) from the tracker worker starting up, so the demo would come later.
const startView = (): void => view?.start();
const scenePanel = new ScenePanel((source) => loadScene(source));
const timeline = new Timeline();
const plots = new Plots($('plots'));
const settingsForm = new SettingsForm(__MOCON_PRIOR__);
const legend = new CostLegend(DEFAULT_SETTINGS.costBound);
const candidatesInput = input('view-candidates');
candidatesInput.max = String(MAX_CANDIDATES);
const candidatesShown = (): number => Math.min(MAX_CANDIDATES, Math.max(0, Math.floor(Number(candidatesInput.value) || 0)));

// ---- the idle character (character-demo worker) ----

let idleShown = false;
let pendingIdle: Float64Array | null = null; // latest poses, sent at the next frame
let pelvis = 1; // body index of the root link, from the description

// During tracking the latest frame's candidates are drawn at most every
// CANDIDATES_INTERVAL_MS, and no more often than keeps drawing to
// CANDIDATES_RENDER_SHARE of the time: with WebGL in software (no GPU) a
// frame costs the GPU process 100–800 ms of CPU here, which the samplers
// would go without (on the demo's frames 0:20, Chromium on 2 cores tracked
// 0.68 of Node's frames/s when it drew every two frame times, 0.79 at this
// share; docs/benchmarks.md has the longer run). With a GPU a frame takes a
// few ms and the 200 ms bound is the one that holds.
const CANDIDATES_INTERVAL_MS = 200;
const CANDIDATES_RENDER_SHARE = 0.1;
let pendingCandidates: Extract<TrackerMessage, { type: 'candidates' }> | null = null;
let candidatesShownAt = -Infinity;

function drawCandidates(now: number): void {
  const interval = Math.max(CANDIDATES_INTERVAL_MS, (view?.lastFrameMs ?? 0) / CANDIDATES_RENDER_SHARE);
  if (pendingCandidates === null || now - candidatesShownAt < interval) return;
  const m = pendingCandidates;
  pendingCandidates = null;
  candidatesShownAt = now;
  timeline.seek(m.frame);
  legend.show(m, candidatesShown()); // before the arrays move to the render worker
  show({ type: 'candidates', frame: m.frame, poses: m.poses, costs: m.costs, bodies: candidatesShown() }, [m.poses.buffer, m.costs.buffer]);
}

// The first interactive frame: the first render showing the loaded motion
// (the demo, or a link's clip) with Track available. Marked from navigation
// start, when the render worker reports that frame, as the performance mark
// "mocon:first-interactive" (the e2e budget is 3 s).
let firstInteractive = false;
function noteFirstInteractive(): void {
  if (firstInteractive || current.frames === 0) return;
  firstInteractive = true;
  view?.afterDrawn(() => ($('first-frame').textContent = `${fmt(performance.mark('mocon:first-interactive').startTime)} ms`));
}

view?.addFrameCallback((_t, dt) => {
  const t0 = performance.now();
  timeline.tick(dt);
  drawCandidates(t0);
  noteFirstInteractive();
  if (pendingIdle !== null && idleShown) {
    show({ type: 'idle-poses', poses: pendingIdle }, [pendingIdle.buffer]);
    pendingIdle = null;
  }
  performance.measure('mocon:frame-update', { start: t0, end: performance.now() });
});

// The idle simulation runs only while its character is on show: during
// tracking it would take a core from the sampler workers (2 here).
let demoWorker: Worker | null = null;
function startIdleDemo(): void {
  if (demoWorker) return;
  demoWorker = new Worker(new URL('./workers/character-demo.worker.ts', import.meta.url), { type: 'module' });
  demoWorker.onmessage = onDemoMessage;
  demoWorker.onerror = (ev) => showEngineError(`Engine worker failed: ${ev.message || 'could not start (see the browser console)'}`);
}
function stopIdleDemo(): void {
  demoWorker?.terminate();
  demoWorker = null;
}

function onDemoMessage(ev: MessageEvent<DemoMessage>): void {
  const msg = ev.data;
  switch (msg.type) {
    case 'ready': {
      $('engine-version').textContent = msg.version;
      $('engine-model').textContent = msg.model;
      const caption = $('demo-caption');
      caption.textContent =
        `PD gains ×${msg.gainScale} for this idle demo; tracking uses the paper's Table 1 gains (mode "paper") or ×2, with force limits ×2 (mode "robust"). ` +
        `Restarts every ${msg.resetPeriod} s of simulated time.`;
      caption.hidden = false;
      pelvis = Math.max(0, msg.description.bodies.findIndex((b) => b.parent === 0));
      show({ type: 'idle', description: msg.description });
      updateIdleVisible();
      break;
    }
    case 'poses':
      pendingIdle = msg.poses;
      $('sim-time').textContent = `${fmt(msg.time, 1)} s`;
      $('pelvis-height').textContent = `${fmt(msg.poses[7 * pelvis + 2], 3)} m`; // z-up
      break;
    case 'rate':
      $('engine-rate').textContent = `${fmt(msg.stepsPerSecond)} steps/s`;
      break;
    case 'error':
      showEngineError(msg.fatal ? `Engine failed: ${msg.message}` : `Engine: ${msg.message}`);
      break;
  }
}
// The idle demo starts once the first motion has loaded or failed to
// (updateIdleVisible): both workers compile the same wasm core, and on a
// busy machine the motion — the first interactive frame — comes first.

// ---- the current motion and the tracker worker ----

interface CurrentMotion {
  source: MotionSource;
  name: string;
  frames: number;
  /** how a BVH clip was read, what its link carries (null: the demo, other formats) */
  read: ShareRead | null;
}
let current: CurrentMotion = { source: { kind: 'demo' }, name: 'demo', frames: 0, read: null };
/** the character the current reference is drawn with (the tracker worker's last load) */
let description: CharacterDescription | null = null;
let loadId = 0;
let afterLoad: (() => void) | null = null;
let tracking = false;
/** the mode of the run in progress or last run (its summary may suggest the other) */
let runMode: ModeName = DEFAULT_MODE;
let hasResult = false;
let trackerWorker: Worker | null = null;

// The idle default character stands in only while nothing else shows the
// physical character (no result, no candidates, no shape-specific body).
function updateIdleVisible(): void {
  // (its simulation stands on the flat ground: in another scene it would float or sink)
  const on = !hasResult && !tracking && body.active === null && scenePanel.scene === null;
  if (on !== idleShown) show({ type: 'idle-visible', on });
  idleShown = on;
  if (on) startIdleDemo();
  else stopIdleDemo();
}

function tracker(): Worker {
  if (trackerWorker) return trackerWorker;
  const w = new Worker(new URL('./workers/tracker.worker.ts', import.meta.url), { type: 'module' });
  w.onmessage = (e: MessageEvent<TrackerMessage>) => {
    // Each handler is measured (performance 'measure' entries "mocon:<type>"):
    // the page's own work per message must stay far below a long task.
    const t0 = performance.now();
    onTrackerMessage(e.data);
    performance.measure(`mocon:${e.data.type}`, { start: t0, end: performance.now() });
  };
  w.onerror = (e) => {
    e.preventDefault();
    // One message per failed worker: errors still queued after terminate() are stale.
    if (trackerWorker !== w) return;
    messages.show(`Tracker worker failed: ${e.message || 'could not start (see the browser console)'}`);
    w.terminate();
    trackerWorker = null;
    startView();
    if (tracking) endTracking('tracking stopped: the tracker worker failed');
    else updateIdleVisible();
  };
  trackerWorker = w;
  return w;
}
const send = (m: TrackerRequest, transfer: Transferable[] = []): void => tracker().postMessage(m, transfer);

function loadMotion(source: MotionSource, then: (() => void) | null = null): void {
  if (tracking) {
    messages.show(`${source.kind === 'file' ? source.name : 'demo'}: not loaded, a tracking run is in progress (cancel it first)`);
    return;
  }
  afterLoad = then;
  $('motion-status').textContent = `reading ${source.kind === 'file' ? source.name : 'the demo motion'}…`;
  // The worker gets a copy: `current` keeps the bytes for tracking and links.
  const copy: MotionSource = source.kind === 'file' ? { ...source, bytes: source.bytes.slice() } : source;
  send({ type: 'load', id: ++loadId, source: copy, joints: body.active?.joints ?? null, scene: scenePanel.scene, floor: settingsForm.floor(), smooth: settingsForm.smooth() },
    copy.kind === 'file' ? [copy.bytes.buffer] : []);
  pendingSource = source;
}
let pendingSource: MotionSource | null = null;
// The ghost stands where the run will put the reference, cleaned as the run will clean it: a floor rule or a cleaning picked reads the motion again.
for (const id of ['track-floor', 'track-smooth']) $(id).addEventListener('change', () => loadMotion(pendingSource ?? current.source, afterLoad));

// A scene is asked of the tracker worker (it parses meshes and builds the
// scene in the core); only a built scene replaces the current one, then the
// motion is loaded again so its ghost stands on the new ground.
let sceneId = 0;
let pendingScene: { source: SceneSource; then: () => void } | null = null;
// (a motion still loading is the one to load again, with what was to follow it, e.g. a link's run)
function loadScene(source: SceneSource, then: () => void = () => loadMotion(pendingSource ?? current.source, afterLoad)): void {
  const name = source.kind === 'flat' ? 'flat ground' : source.name;
  if (tracking) {
    messages.show(`${name}: scene not changed, a tracking run is in progress (cancel it first)`);
    return;
  }
  $('scene-status').textContent = `building ${name}…`;
  // The worker gets a copy: the panel keeps the mesh so it can be picked again.
  const copy: SceneSource = source.kind === 'mesh'
    ? { kind: 'mesh', name: source.name, mesh: { vertices: source.mesh.vertices.slice(), triangles: source.mesh.triangles.slice() } }
    : source;
  send({ type: 'scene', id: ++sceneId, source: copy }, copy.kind === 'mesh' ? [copy.mesh.vertices.buffer, copy.mesh.triangles.buffer] : []);
  pendingScene = { source, then };
}

/** A dropped or picked terrain mesh: parsed in the render worker (three.js's loaders), a failed parse changes nothing. */
function loadSceneFile(f: DroppedFile): void {
  if (view === null) {
    messages.show(`Scene not loaded, the current scene (${scenePanel.label}) stays: ${f.name}: scene files are read by the 3D view, which is unavailable`);
    return;
  }
  view.readSceneFile(f.name, f.bytes).then(
    (mesh) => loadScene({ kind: 'mesh', name: f.name, mesh }),
    (e: unknown) => messages.show(`Scene not loaded, the current scene (${scenePanel.label}) stays: ${errorText(e)}`),
  );
}

let modelId = 0;
/** bytes null: new betas for the model the worker holds. */
function loadBodyModel(name: string, bytes: Uint8Array | null): void {
  if (tracking) {
    messages.show(`${name}: body model not loaded, a tracking run is in progress (cancel it first)`);
    return;
  }
  let betas: number[];
  try {
    betas = body.readBetas();
  } catch (e) {
    messages.show(`${name}: body model not loaded: ${errorText(e)}`);
    return;
  }
  $('motion-status').textContent = `reading the body model ${name}…`;
  const copy = bytes?.slice() ?? null;
  send({ type: 'model', id: ++modelId, name, bytes: copy, betas }, copy ? [copy.buffer] : []);
}

function onTrackerMessage(m: TrackerMessage): void {
  switch (m.type) {
    case 'loaded': {
      if (m.id !== loadId || pendingSource === null) return; // superseded by a later drop
      current = { source: pendingSource, name: m.name, frames: m.frames, read: m.read };
      pendingSource = null;
      $('motion-name').textContent = m.name;
      $('motion-frames').textContent = String(m.frames);
      $('motion-source-frames').textContent = String(m.sourceFrames);
      $('motion-source-fps').textContent = fmt(m.sourceFps, m.sourceFps % 1 ? 2 : 0);
      $('motion-status').textContent = '';
      readPanel.show(m.notes, m.warnings);
      $('reference-hash').textContent = m.referenceHash;
      clearResult();
      description = m.description;
      startView();
      show({ type: 'reference', description: m.description, poses: m.poses }, [m.poses.buffer]);
      timeline.setLength(m.frames);
      timeline.start();
      updateShareLink();
      const then = afterLoad;
      afterLoad = null;
      then?.();
      return;
    }
    case 'load-error':
      if (m.id !== loadId) return;
      startView();
      updateIdleVisible();
      pendingSource = null;
      afterLoad = null;
      $('motion-status').textContent = '';
      messages.show(`Not loaded, the current motion (${current.name}) stays: ${m.message}`);
      return;
    case 'progress': {
      const progress = $('track-progress') as HTMLProgressElement;
      progress.max = m.total;
      progress.value = m.done;
      $('track-status').textContent =
        `${m.done}/${m.total} frames · ${fmt(m.framesPerSecond, 2)} frames/s · ETA ${fmt(m.etaSeconds)} s · best cost ${fmt(m.bestCost, 2)}`;
      return;
    }
    case 'candidates':
      timeline.pause();
      pendingCandidates = m; // drawn by the next animation frame (drawCandidates)
      return;
    case 'done': {
      // first: with a result shown, ending the run must not start the idle demo's worker
      hasResult = true;
      const hint = m.success || m.cancelled ? '' : fallHint(runMode, m.fellAt);
      const givenUp = m.failedFrames.length ? ` (frames given up: ${m.failedFrames.join(', ')}${fallNote(m.fellAt)})` : '';
      endTracking(
        `${verdictText(m)}${givenUp}: ` +
          `${m.frames} frames in ${fmt(m.seconds, 1)} s, ${fmt(m.samplesPerSecond)} samples/s` + (hint ? `. Mode: ${hint}` : ''),
      );
      $('track-hash').textContent = m.hash;
      $('track-hash').title = `reference hash ${m.referenceHash}`;
      if (m.referencePoses && description) show({ type: 'reference', description, poses: m.referencePoses }, [m.referencePoses.buffer]); // the refined reference
      show({ type: 'result', poses: m.poses, first: m.first }, [m.poses.buffer]);
      timeline.setLength(m.frames, m.failedFrames);
      $('results').hidden = false;
      plots.show(m.series, m.frames, m.failedFrames);
      renderMetrics($('metrics') as HTMLTableElement, m.report);
      $('results-scene-note').hidden = scenePanel.scene === null;
      exportPanel.setAvailable(true);
      timeline.start();
      return;
    }
    case 'file':
      exportPanel.save(m.name, m.bytes);
      return;
    case 'model-loaded': {
      if (m.id !== modelId) return;
      $('motion-status').textContent = '';
      body.show({ name: m.name, betas: m.betas, joints: Array.from(m.joints) }, m.vertices, m.mesh !== null);
      show({ type: 'skin', skin: m.mesh && { name: m.name, description: m.description, mesh: m.mesh } });
      show({ type: 'skin-visible', on: body.meshOn });
      updateIdleVisible();
      loadMotion(current.source); // the reference and ghost of the new body; the motion stays
      return;
    }
    case 'model-error':
      if (m.id !== modelId) return;
      $('motion-status').textContent = '';
      messages.show(`Body model not loaded, the current body (${body.active?.name ?? 'default'}) stays: ${m.message}`);
      return;
    case 'scene-loaded': {
      if (m.id !== sceneId || pendingScene === null) return; // superseded by a later pick
      const { source, then } = pendingScene;
      pendingScene = null;
      scenePanel.applied(source, m.scene);
      show({ type: 'scene', drawing: m.drawing });
      applyGhostBeside();
      updateIdleVisible();
      updateShareLink();
      then();
      return;
    }
    case 'scene-error':
      if (m.id !== sceneId || pendingScene === null) return;
      pendingScene = null;
      scenePanel.refresh();
      messages.show(`Scene not loaded, the current scene (${scenePanel.label}) stays: ${m.message}`);
      return;
    case 'error':
      if (tracking) endTracking(`Tracking failed: ${m.message}`);
      messages.show(tracking ? `Tracking failed: ${m.message}` : m.message);
      return;
  }
}

function clearResult(): void {
  show({ type: 'clear-result' });
  hasResult = false;
  updateIdleVisible();
  plots.clear();
  $('results').hidden = true;
  exportPanel.setAvailable(false);
  $('track-hash').textContent = '–';
}

function endTracking(status: string): void {
  tracking = false;
  pendingCandidates = null;
  body.setEnabled(true);
  readPanel.setEnabled(true);
  scenePanel.setEnabled(true);
  updateIdleVisible();
  show({ type: 'clear-candidates' });
  legend.hide();
  $('track-status').textContent = status;
  button('track-start').disabled = false;
  button('track-cancel').disabled = true;
  settingsForm.setEnabled(true);
}

// On 2 cores both sample: measured in Chromium on a 2-core machine while
// the view renders (npm run bench -- --browser, docs/benchmarks.md), 2
// workers tracked 1.09-1.26x the frames/s of 1 (two runs), the view drew
// fewer frames (12 and 10 against 14 and 20) and the page's longest task
// was 67 ms. With more cores one is left to the page (its thread, and the
// GPU process that draws).
function samplerWorkers(): number {
  const cores = navigator.hardwareConcurrency || 2;
  return Math.max(1, Math.min(4, cores <= 2 ? cores : cores - 1));
}

function startTracking(): void {
  if (tracking) return;
  let settings;
  try {
    settings = settingsForm.read();
  } catch (e) {
    $('track-status').textContent = errorText(e);
    return;
  }
  clearResult();
  tracking = true;
  runMode = settings.mode;
  body.setEnabled(false);
  readPanel.setEnabled(false);
  scenePanel.setEnabled(false);
  updateIdleVisible();
  button('track-start').disabled = true;
  button('track-cancel').disabled = false;
  settingsForm.setEnabled(false);
  $('track-status').textContent = 'starting…';
  ($('track-progress') as HTMLProgressElement).value = 0;
  const source = current.source.kind === 'file'
    ? { ...current.source, bytes: current.source.bytes.slice() }
    : current.source;
  const request = {
    type: 'track' as const, source, settings: trackSettings(settings), prior: settings.prior, refine: settings.refine, mode: settings.mode, smooth: settings.smooth, candidates: MAX_SAVED_DRAWN,
    joints: body.active?.joints ?? null, workers: samplerWorkers(), scene: scenePanel.scene,
  };
  send(request, source.kind === 'file' ? [source.bytes.buffer] : []);
  updateShareLink();
}

($('track-form') as HTMLFormElement).addEventListener('submit', (ev) => {
  ev.preventDefault();
  startTracking();
});
button('track-cancel').addEventListener('click', () => send({ type: 'cancel' }));

const exportPanel = new ExportPanel((format: MotionFormat) => send({ type: 'export', format }), view && (() => view.screenshot()), (msg) => messages.show(msg));

// ---- timeline, view toggles ----

timeline.onFrame((f) => {
  show({ type: 'frame', f });
  plots.setFrame(f);
});
const ghostBeside = input('ghost-beside');
// In a scene the ghost is overlaid: moved beside, it would float over or sink into the scene's steps.
function applyGhostBeside(): void {
  show({ type: 'ghost-beside', on: ghostBeside.checked && scenePanel.scene === null });
}
ghostBeside.addEventListener('change', applyGhostBeside);
applyGhostBeside();

// ---- motion input ----

const body = new BodyPanel({
  onBetas: () => body.active && loadBodyModel(body.active.name, null),
  onMesh: (on) => show({ type: 'skin-visible', on }),
  onDefault: () => {
    if (tracking) return;
    body.show(null, 0, false);
    show({ type: 'skin', skin: null });
    updateIdleVisible();
    loadMotion(current.source);
  },
  onError: (msg) => messages.show(msg),
});
// A dropped .npz that holds a body model changes the body, never the motion.
const isSceneMesh = (name: string): boolean => SCENE_MESH_EXTENSIONS.some((e) => name.toLowerCase().endsWith(e));
installMotionInput(document.body, input('file-picker'), (f) => {
  if (isSceneMesh(f.name)) loadSceneFile(f);
  else if (/\.npz$/i.test(f.name) && isSmplModelFile(f.bytes)) loadBodyModel(f.name, f.bytes);
  else loadMotion({ kind: 'file', name: f.name, bytes: f.bytes, read: readPanel.options() });
}, (msg) => messages.show(msg));
// A changed reading reads the current file again (the demo is read as documented).
const readPanel = new ReadPanel(() => {
  if (current.source.kind === 'file') loadMotion({ ...current.source, read: readPanel.options() });
});
installMotionInput(null, body.picker, (f) => loadBodyModel(f.name, f.bytes), (msg) => messages.show(msg), ['.npz']);
installMotionInput(null, scenePanel.picker, loadSceneFile, (msg) => messages.show(msg), SCENE_MESH_EXTENSIONS);
// "test with noise": the demo with perturb's estimator-like noise of the chosen level; a change reloads the demo when it is shown
function demoSource(): MotionSource {
  const level = Number(select('demo-noise').value);
  return level ? { kind: 'demo', noise: level as PerturbLevel } : { kind: 'demo' };
}
button('load-demo').addEventListener('click', () => loadMotion(demoSource()));
$('demo-noise').addEventListener('change', () => {
  if (current.source.kind === 'demo') loadMotion(demoSource());
});

// ---- shareable link ----

function shareState(run: boolean): ShareState {
  const settings = settingsForm.read();
  const s = current.source;
  return {
    source: s.kind === 'demo' ? s : { kind: 'clip', name: s.name, bytes: s.bytes }, settings, scene: scenePanel.preset,
    ...(current.read ? { read: current.read } : {}), run,
  };
}

function updateShareLink(): void {
  const out = input('share-url');
  try {
    out.value = `${location.origin}${location.pathname}${location.search}#${encodeShare(shareState(true))}`;
    $('share-status').textContent = [
      body.active ? 'the link runs the default body: the body model file stays on this machine' : '',
      scenePanel.isFile ? `the link uses the flat ground: the scene mesh ${scenePanel.label} stays on this machine` : '',
    ].filter(Boolean).join('; ');
  } catch (e) {
    out.value = '';
    $('share-status').textContent = errorText(e);
  }
}

button('share-copy').addEventListener('click', async () => {
  updateShareLink();
  const url = input('share-url').value;
  if (!url) return;
  try {
    await navigator.clipboard.writeText(url);
    $('share-status').textContent = 'copied';
  } catch {
    input('share-url').select();
    $('share-status').textContent = 'select and copy the link above';
  }
});
for (const id of ['track-samples', 'track-saved', 'track-seed', 'track-frames', 'track-prior', 'track-refine', 'track-mode', 'track-lineage', 'track-floor', 'track-smooth']) $(id).addEventListener('change', updateShareLink);

function openFromLink(): void {
  let state: ShareState | null = null;
  try {
    state = decodeShare(location.hash, settingsForm.priorAvailable);
  } catch (e) {
    messages.show(`${errorText(e)}. Opened the demo with default settings instead.`);
  }
  if (state === null) {
    loadMotion(demoSource());
    return;
  }
  settingsForm.set(state.settings);
  if (state.source.kind === 'demo') select('demo-noise').value = String(state.source.noise ?? 0);
  if (state.source.kind === 'clip') readPanel.set(state.read);
  const source: MotionSource = state.source.kind === 'demo' ? state.source : { kind: 'file', name: state.source.name, bytes: state.source.bytes, read: linkReadOptions(state.read) };
  const after = state.run ? startTracking : null;
  if (state.scene) loadScene({ kind: 'preset', name: state.scene }, () => loadMotion(source, after));
  else loadMotion(source, after);
}

openFromLink();

window.addEventListener('pagehide', () => {
  stopIdleDemo();
  trackerWorker?.terminate();
  plots.clear();
  view?.dispose();
});
