// The page's side of the 3D view: the canvas element, handed to the render
// worker as an OffscreenCanvas (web/src/view/host.ts draws into it, and runs
// the camera controls on the pointer events forwarded from here), resizing,
// and the page's animation-frame loop that drives the timeline. What is shown changes only through send(); the worker
// reports every render, mirrored here as performance measures
// "mocon:render" (in the worker's timing) and on the container's data
// attributes: data-settled ("true" once everything sent is on screen),
// data-frames, data-size (drawing buffer, pixels), data-context-lost.
import type { TriangleMesh } from '../engine/core';
import { awaited, type ViewCommand, type ViewEvent } from './commands';
import { forwardPointerEvents } from './pointer-proxy';

/** Called once per animation frame of the page; t in seconds. */
export type FrameCallback = (t: number, dt: number) => void;

export class ViewClient {
  readonly canvas = document.createElement('canvas');
  private readonly worker: Worker;
  private readonly stopForwarding: () => void;
  private readonly resizeObserver: ResizeObserver;
  private readonly onFrame: FrameCallback[] = [];
  /** awaited commands sent, and the last of them the worker has drawn (or found nothing to draw for) */
  private sent = 0;
  private drawn = 0;
  private readonly waiting: { seq: number; cb: () => void }[] = [];
  /** replies awaited from the worker (screenshots, scene files), by request id */
  private readonly replies = new Map<number, { resolve: (v: never) => void; reject: (e: Error) => void }>();
  private requestId = 0;
  /** the last frame's time from issue to GPU done, ms */
  lastFrameMs = 0;
  private rafId = 0;
  private lastTime = -1;
  private disposed = false;

  /** onError: fatal when the view cannot draw at all; the page keeps working without it. */
  constructor(private readonly container: HTMLElement, private readonly onError: (message: string, fatal: boolean) => void) {
    if (typeof this.canvas.transferControlToOffscreen !== 'function') {
      throw new Error('this browser cannot draw from a Worker (no OffscreenCanvas)');
    }
    this.canvas.classList.add('scene-canvas');
    container.appendChild(this.canvas);

    this.worker = new Worker(new URL('../workers/render.worker.ts', import.meta.url), { type: 'module' });
    this.worker.onmessage = (ev: MessageEvent<ViewEvent>) => this.onEvent(ev.data);
    this.worker.onerror = (ev) => {
      ev.preventDefault();
      this.onError(`3D view worker failed: ${ev.message || 'could not start (see the browser console)'}`, true);
    };
    const offscreen = this.canvas.transferControlToOffscreen();
    this.send({ type: 'init', canvas: offscreen, ...this.size() }, [offscreen]);
    this.stopForwarding = forwardPointerEvents(this.canvas, (event) => this.send({ type: 'input', event }));
    this.resizeObserver = new ResizeObserver(() => this.send({ type: 'resize', ...this.size() }));
    this.resizeObserver.observe(container);
  }

  /** Changes what is shown (drawn at the worker's next animation frame). */
  send(c: ViewCommand, transfer: Transferable[] = []): void {
    if (this.disposed) return;
    if (awaited(c)) {
      this.sent++;
      this.container.dataset.settled = 'false';
    }
    this.worker.postMessage(c, transfer);
  }

  /** Registers a callback run at every animation frame of the page. */
  addFrameCallback(cb: FrameCallback): void {
    this.onFrame.push(cb);
  }

  /** Starts drawing and the page's frame loop (idempotent). */
  start(): void {
    if (this.rafId !== 0 || this.disposed) return;
    this.send({ type: 'start' });
    const loop = (ms: number): void => {
      this.rafId = requestAnimationFrame(loop);
      const t = ms / 1000;
      const dt = this.lastTime < 0 ? 0 : t - this.lastTime;
      this.lastTime = t;
      for (const cb of this.onFrame) cb(t, dt);
    };
    this.rafId = requestAnimationFrame(loop);
  }

  /** Calls cb once everything sent so far is on screen. */
  afterDrawn(cb: () => void): void {
    this.waiting.push({ seq: this.sent, cb });
  }

  /** A PNG of the view as it is now. */
  screenshot(): Promise<Blob> {
    return this.request((id) => this.send({ type: 'screenshot', id }));
  }

  /** A dropped scene mesh file, parsed in the worker; rejects with the reason it cannot be used. */
  readSceneFile(name: string, bytes: Uint8Array): Promise<TriangleMesh> {
    const copy = bytes.slice();
    return this.request((id) => this.send({ type: 'read-scene-file', id, name, bytes: copy }, [copy.buffer]));
  }

  private request<T>(post: (id: number) => void): Promise<T> {
    const id = ++this.requestId;
    return new Promise<T>((resolve, reject) => {
      this.replies.set(id, { resolve: resolve as (v: never) => void, reject });
      post(id);
    });
  }

  private reply(id: number, value: unknown, message: string): void {
    const r = this.replies.get(id);
    this.replies.delete(id);
    if (value) r?.resolve(value as never);
    else r?.reject(new Error(message));
  }

  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    if (this.rafId !== 0) cancelAnimationFrame(this.rafId);
    this.resizeObserver.disconnect();
    this.stopForwarding();
    this.worker.terminate(); // frees its WebGL context and every GPU resource
    this.canvas.remove();
  }

  private onEvent(e: ViewEvent): void {
    switch (e.type) {
      case 'rendered': {
        const d = this.container.dataset;
        d.frames = String(e.frames);
        d.size = `${e.width}x${e.height}`;
        d.contextLost = String(e.contextLost);
        performance.measure('mocon:render', { start: e.start + e.origin - performance.timeOrigin, duration: e.duration });
        this.lastFrameMs = e.duration;
        this.settledTo(e.seq);
        return;
      }
      case 'settled':
        this.settledTo(e.seq);
        return;
      case 'screenshot':
        this.reply(e.id, e.png, e.message);
        return;
      case 'scene-file':
        this.reply(e.id, e.mesh, e.message);
        return;
      case 'camera':
        // for the page's tests: where the view looks and whether it moved to frame the reference
        this.container.dataset.cameraTarget = e.target.map((v) => v.toFixed(2)).join(',');
        this.container.dataset.framed = String(e.framed);
        return;
      case 'cursor':
        this.canvas.style.cursor = e.cursor;
        return;
      case 'error':
        this.onError(e.message, e.fatal);
        return;
    }
  }

  private settledTo(seq: number): void {
    this.drawn = Math.max(this.drawn, seq);
    this.container.dataset.settled = String(this.drawn >= this.sent);
    for (let i = 0; i < this.waiting.length; ) {
      if (this.waiting[i].seq <= this.drawn) this.waiting.splice(i, 1)[0].cb();
      else i++;
    }
  }

  private size(): { width: number; height: number; pixelRatio: number } {
    return { width: Math.max(1, this.container.clientWidth), height: Math.max(1, this.container.clientHeight), pixelRatio: window.devicePixelRatio };
  }
}
