// The drawing side of the view: every three.js object of the app (the scene,
// the motion stage, the scene's triangles, the idle character) and the
// render loop, run in the render worker on the page's OffscreenCanvas. With
// WebGL in software (no GPU, headless Chromium) a frame drawn on the page's
// thread held it for 150–800 ms (the compositor reads the canvas back
// there); drawn here, the page's thread only forwards commands.
//
// It renders on demand: at most once per animation frame, only when a
// command changed what is shown, and reports each render (ViewEvent
// 'rendered') so the page knows what is on screen.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

import type { CharacterDescription } from '../engine/core';
import { readSceneMesh } from '../scene/mesh-file';
import { errorText } from '../ui/dom';
import { awaited, MAX_CANDIDATES, type ViewCommand, type ViewEvent } from './commands';
import { CharacterMesh } from './character-mesh';
import { framing, inView, referenceBounds } from './framing';
import { PointerProxy } from './pointer-proxy';
import { DEFAULT_CAMERA, SceneView } from './scene';
import { SceneMesh } from './scene-mesh';
import { SkinnedBody } from './skinned-body';
import { MotionStage } from './stage';

/** How far the camera may orbit out (framing a large reference raises it), and its default distance to the target, m. */
const MAX_DISTANCE = 15;
const DEFAULT_DISTANCE = Math.hypot(...DEFAULT_CAMERA.position.map((v, i) => v - DEFAULT_CAMERA.target[i]));

// Workers get animation frames in Chromium and Firefox; elsewhere a 60 Hz timer.
const nextFrame: (cb: () => void) => void = typeof requestAnimationFrame === 'function'
  ? (cb) => requestAnimationFrame(cb)
  : (cb) => setTimeout(cb, 16);

export class ViewHost {
  private view: SceneView | null = null;
  private controls: OrbitControls | null = null;
  /** the page's canvas as the controls see it: its size, its forwarded events, its cursor */
  private readonly element = new PointerProxy((cursor) => this.emit({ type: 'cursor', cursor }));
  private readonly stage = new MotionStage();
  private readonly sceneMesh = new SceneMesh();
  private idle: CharacterMesh | null = null;
  private idleVisible = false;
  private started = false;
  private frameQueued = false;
  /** awaited commands received so far (reported with each render) */
  private seq = 0;

  constructor(private readonly emit: (e: ViewEvent, transfer?: Transferable[]) => void) {}

  handle(c: ViewCommand): void {
    if (awaited(c)) this.seq++;
    try {
      this.apply(c);
    } catch (e) {
      this.emit({ type: 'error', message: errorText(e), fatal: false });
    }
    if (this.view?.changed) this.queueFrame();
    // nothing to draw for it: what the page sent so far is on screen
    else if (!this.frameQueued) this.emit({ type: 'settled', seq: this.seq });
  }

  private apply(c: ViewCommand): void {
    if (c.type === 'init') {
      this.init(c);
      return;
    }
    if (c.type === 'read-scene-file') {
      readSceneMesh(c.bytes, c.name).then(
        (mesh) => this.emit({ type: 'scene-file', id: c.id, mesh, message: '' }, [mesh.vertices.buffer, mesh.triangles.buffer]),
        (e: unknown) => this.emit({ type: 'scene-file', id: c.id, mesh: null, message: errorText(e) }),
      );
      return;
    }
    const view = this.view;
    if (view === null) return; // no WebGL: reported at init, nothing to draw
    const stage = this.stage;
    switch (c.type) {
      case 'start':
        this.started = true;
        break;
      case 'resize':
        this.element.setSize(c.width, c.height);
        view.resize(c.width, c.height, c.pixelRatio);
        break;
      case 'input':
        this.element.dispatch(c.event); // the controls' 'change' redraws
        return;
      case 'reference':
        stage.setReference(c.description, c.poses);
        view.precompile(stage.group);
        this.frameReference(view, c.poses, c.description);
        break;
      case 'result':
        stage.setResult(c.poses, c.first);
        break;
      case 'clear-result':
        stage.clearResult();
        break;
      case 'frame':
        stage.showFrame(c.f);
        break;
      case 'candidates':
        stage.showCandidates(c.frame, c.poses, c.costs, Math.min(MAX_CANDIDATES, c.bodies));
        break;
      case 'clear-candidates':
        stage.clearCandidates();
        break;
      case 'ghost-beside':
        stage.setGhostBeside(c.on);
        break;
      case 'skin': {
        stage.setSkin(null); // a mesh that cannot be drawn leaves none
        const skin = c.skin;
        if (skin) stage.setSkin(drawable(`${skin.name}: the skinned mesh cannot be drawn`, () => new SkinnedBody(skin.description, skin.mesh)));
        view.precompile(stage.group);
        break;
      }
      case 'skin-visible':
        stage.setSkinVisible(c.on);
        break;
      case 'scene':
        this.sceneMesh.show(c.drawing);
        view.setGroundHeight(c.drawing?.floorZ ?? 0);
        break;
      case 'idle':
        this.idle?.dispose();
        this.idle = null;
        this.idle = drawable('Cannot draw the character', () => new CharacterMesh(c.description));
        view.world.add(this.idle.group);
        this.updateIdle();
        break;
      case 'idle-poses':
        if (this.idle === null || !this.idleVisible) return; // hidden: no render needed
        this.idle.setPoses(c.poses);
        break;
      case 'idle-visible':
        this.idleVisible = c.on;
        this.updateIdle();
        break;
      case 'screenshot':
        this.screenshot(view, c.id);
        return;
    }
    view.invalidate();
  }

  private init(c: Extract<ViewCommand, { type: 'init' }>): void {
    if (this.view) throw new Error('the view is already set up');
    let view: SceneView;
    try {
      view = new SceneView(c.canvas);
    } catch (e) {
      this.emit({ type: 'error', message: `3D view unavailable: ${errorText(e)}. The simulation still runs; WebGL is needed to draw it.`, fatal: true });
      return;
    }
    c.canvas.addEventListener('webglcontextlost', (ev) => {
      ev.preventDefault();
      this.emit({ type: 'error', message: 'The 3D view lost its WebGL context (GPU reset or too many pages using WebGL); reload the page.', fatal: true });
    });
    view.world.add(this.stage.group, this.sceneMesh.group);
    this.element.setSize(c.width, c.height);
    view.resize(c.width, c.height, c.pixelRatio);
    this.view = view;

    const controls = new OrbitControls(view.camera, this.element as unknown as HTMLElement);
    controls.target.set(...DEFAULT_CAMERA.target);
    controls.enableDamping = true;
    controls.cursorStyle = 'grab'; // the view can be dragged: "grab", "grabbing" while it is
    controls.maxPolarAngle = Math.PI / 2 - 0.02; // stay above the ground
    controls.minDistance = 0.5;
    controls.maxDistance = MAX_DISTANCE;
    controls.update();
    // damping: update() at every frame moves the camera on after a drag, with a 'change' each time
    controls.addEventListener('change', () => {
      view.invalidate();
      this.queueFrame();
    });
    this.controls = controls;
  }

  /** Moves the camera so the whole reference is in view, when part of it is not (framing.ts); says where it looks. */
  private frameReference(view: SceneView, poses: Float64Array, desc: CharacterDescription): void {
    const controls = this.controls;
    const box = referenceBounds(poses, desc, view.world);
    if (controls === null || box === null) return;
    const framed = !inView(box, view.camera);
    if (framed) {
      const to = framing(box, view.camera, controls.target, DEFAULT_DISTANCE);
      controls.maxDistance = Math.max(MAX_DISTANCE, 1.5 * to.position.distanceTo(to.target));
      controls.target.copy(to.target);
      view.camera.position.copy(to.position);
      controls.update();
    }
    // in simulation coordinates (z-up), as the motion's positions are
    const t = view.world.worldToLocal(controls.target.clone());
    this.emit({ type: 'camera', target: [t.x, t.y, t.z], distance: view.camera.position.distanceTo(controls.target), framed });
  }

  // The idle character stands in only while nothing else shows the physical
  // character; the page decides when (its simulation runs there).
  private updateIdle(): void {
    if (this.idle) this.idle.group.visible = this.idleVisible;
  }

  private queueFrame(): void {
    if (this.frameQueued || !this.started) return;
    this.frameQueued = true;
    nextFrame(() => {
      this.frameQueued = false;
      this.render();
    });
  }

  private render(): void {
    const view = this.view;
    if (view === null) return;
    const start = performance.now();
    this.controls?.update();
    if (!view.renderIfChanged()) return;
    this.report(view, start);
  }

  // Reported once the GPU has finished the frame, not when its commands were
  // issued: with WebGL in software the drawing itself happens later, in the
  // browser's GPU process, and the page's "on screen" (data-settled, the
  // first-interactive mark) must mean the pixels are there.
  private report(view: SceneView, start: number): void {
    const seq = this.seq;
    const frames = view.frames;
    const size = view.renderer.getDrawingBufferSize(tmpSize);
    const { x: width, y: height } = size;
    gpuDone(view.renderer.getContext()).then(() => this.emit({
      type: 'rendered', seq, start, duration: performance.now() - start, origin: performance.timeOrigin,
      frames, width, height, contextLost: view.contextLost,
    }));
  }

  // Rendered and read in the same task: the drawing buffer is still there
  // (no preserveDrawingBuffer needed).
  private screenshot(view: SceneView, id: number): void {
    const start = performance.now();
    view.renderNow();
    this.report(view, start);
    const canvas = view.canvas;
    const png = 'convertToBlob' in canvas
      ? canvas.convertToBlob({ type: 'image/png' })
      : new Promise<Blob | null>((resolve) => canvas.toBlob(resolve, 'image/png'));
    png.then(
      (blob) => this.emit({ type: 'screenshot', id, png: blob, message: blob ? '' : 'the canvas could not be encoded as PNG' }),
      (e: unknown) => this.emit({ type: 'screenshot', id, png: null, message: errorText(e) }),
    );
  }
}

const tmpSize = new THREE.Vector2();

/** make(), or an error saying what could not be drawn and why (reported to the page by handle). */
function drawable<T>(what: string, make: () => T): T {
  try {
    return make();
  } catch (e) {
    throw new Error(`${what}: ${errorText(e)}`);
  }
}

/** Resolves when the GPU has run every command issued so far (WebGL 2 fence; polled, never blocking). */
function gpuDone(gl: WebGLRenderingContext | WebGL2RenderingContext): Promise<void> {
  if (!('fenceSync' in gl)) return Promise.resolve();
  const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  gl.flush();
  if (sync === null) return Promise.resolve(); // context lost
  const started = performance.now();
  return new Promise((resolve) => {
    const poll = (): void => {
      // status only changes between tasks; after 5 s (a stuck GPU process) give up waiting
      if (gl.getSyncParameter(sync, gl.SYNC_STATUS) === gl.SIGNALED || gl.isContextLost() || performance.now() - started > 5000) {
        gl.deleteSync(sync);
        resolve();
      } else setTimeout(poll, 2);
    };
    setTimeout(poll, 0);
  });
}
