// The one three.js scene of the app: renderer, camera + OrbitControls,
// lights, ground grid, resize handling, an explicit update/render loop and
// disposal of every GPU resource it holds. It renders on demand: only after
// invalidate() (or a camera move), since a render is the costliest thing the
// page's thread does (headless Chromium's software WebGL: tens of ms each).
//
// Frames: three.js is y-up, the simulation (MuJoCo) is z-up, metres. The
// conversion happens here and only here: anything built in simulation
// coordinates goes under `scene.world` (see createSimulationFrame), never
// into the three.js scene directly.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/**
 * The simulation frame inside the three.js scene: a Group rotated −90° about
 * x, so that a point (x, y, z) of MuJoCo (z-up) shows at (x, z, −y) in
 * three.js (y-up). The ground plane z = 0 becomes y = 0; a character facing
 * MuJoCo −y (the SMPL front after the character's pelvis rotation) faces +z,
 * towards the default camera.
 */
export function createSimulationFrame(): THREE.Group {
  const frame = new THREE.Group();
  frame.name = 'simulation (MuJoCo z-up)';
  frame.rotation.x = -Math.PI / 2;
  return frame;
}

export interface SceneOptions {
  /** camera target in three.js coordinates (y-up), default (0, 0.8, 0) */
  target?: THREE.Vector3;
  /** camera position in three.js coordinates, default front-right, 4.2 m from the target */
  cameraPosition?: THREE.Vector3;
  /** ground grid half-extent in metres, default 5 */
  groundHalfSize?: number;
}

/** Called once per animation frame before rendering; t in seconds. */
export type FrameCallback = (t: number, dt: number) => void;

export class SceneView {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera: THREE.PerspectiveCamera;
  readonly controls: OrbitControls;
  /** parent of everything given in simulation coordinates (z-up) */
  readonly world = createSimulationFrame();
  /** number of frames rendered so far */
  frames = 0;
  /** the ground plane and its grids (three.js y = simulation z), moved by setGroundHeight */
  private readonly ground = new THREE.Group();
  private dirty = true;

  private readonly resizeObserver: ResizeObserver;
  private readonly onFrame: FrameCallback[] = [];
  private rafId = 0;
  private lastTime = -1;
  private disposed = false;

  constructor(
    private readonly container: HTMLElement,
    options: SceneOptions = {},
  ) {
    // Throws with the browser's reason if WebGL is unavailable; the caller shows it.
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.domElement.classList.add('scene-canvas');
    container.appendChild(this.renderer.domElement);

    this.scene.background = new THREE.Color(0xeef1f5);
    this.scene.fog = new THREE.Fog(0xeef1f5, 8, 18);

    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
    this.camera.position.copy(options.cameraPosition ?? new THREE.Vector3(1.9, 1.55, 3.7));
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(options.target ?? new THREE.Vector3(0, 0.8, 0));
    this.controls.enableDamping = true;
    this.controls.maxPolarAngle = Math.PI / 2 - 0.02; // stay above the ground
    this.controls.minDistance = 0.5;
    this.controls.maxDistance = 15;
    this.controls.update();
    this.controls.addEventListener('change', () => this.invalidate());

    this.addLights();
    this.addGround(options.groundHalfSize ?? 5);
    this.scene.add(this.ground, this.world);

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  get canvas(): HTMLCanvasElement {
    return this.renderer.domElement;
  }

  /** Registers a callback run at the start of every frame; returns its remover. */
  addFrameCallback(cb: FrameCallback): () => void {
    this.onFrame.push(cb);
    return () => {
      const i = this.onFrame.indexOf(cb);
      if (i >= 0) this.onFrame.splice(i, 1);
    };
  }

  /** Starts the requestAnimationFrame loop (idempotent). */
  start(): void {
    if (this.rafId !== 0 || this.disposed) return;
    const loop = (ms: number): void => {
      this.rafId = requestAnimationFrame(loop);
      this.update(ms / 1000);
    };
    this.rafId = requestAnimationFrame(loop);
  }

  stop(): void {
    if (this.rafId !== 0) cancelAnimationFrame(this.rafId);
    this.rafId = 0;
    this.lastTime = -1;
  }

  /** Something shown changed: render at the next frame. */
  invalidate(): void {
    this.dirty = true;
  }

  /** One frame: callbacks, controls, and a render if something changed. */
  update(t = performance.now() / 1000): void {
    if (this.disposed) return;
    const dt = this.lastTime < 0 ? 0 : t - this.lastTime;
    this.lastTime = t;
    for (const cb of this.onFrame) cb(t, dt);
    this.controls.update(); // damping: dispatches 'change' while the camera still moves
    if (this.dirty) this.renderNow();
  }

  /** Renders now, changed or not (stills: the canvas is read in the same task). Measured as "mocon:render". */
  renderNow(): void {
    if (this.disposed) return;
    this.dirty = false;
    const t0 = performance.now();
    this.renderer.render(this.scene, this.camera);
    performance.measure('mocon:render', { start: t0, end: performance.now() });
    this.frames++;
  }

  /**
   * Compiles the shaders of everything under `root`, hidden parts included,
   * so that showing them later (candidates, the result) does not stall a
   * frame on shader compilation.
   */
  precompile(root: THREE.Object3D): void {
    const hidden: THREE.Object3D[] = [];
    root.traverse((o) => {
      if (!o.visible) {
        hidden.push(o);
        o.visible = true;
      }
    });
    try {
      this.renderer.compile(this.scene, this.camera);
    } finally {
      for (const o of hidden) o.visible = false;
    }
  }

  /** Puts the ground at simulation height z (a dropped terrain's ground lies under its lowest point). */
  setGroundHeight(z: number): void {
    this.ground.position.y = z;
    this.invalidate();
  }

  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false); // the canvas' CSS size follows the container
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.invalidate();
  }

  /** Stops the loop and frees the renderer and every geometry, material and texture in the scene. */
  dispose(): void {
    if (this.disposed) return;
    this.stop();
    this.disposed = true;
    this.resizeObserver.disconnect();
    this.controls.dispose();
    this.scene.traverse((obj) => disposeObject(obj));
    this.scene.clear();
    this.renderer.dispose();
    this.renderer.domElement.remove();
  }

  private addLights(): void {
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(2.5, 5, 3.5);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    const s = sun.shadow.camera;
    s.left = -2.5;
    s.right = 2.5;
    s.top = 2.5;
    s.bottom = -2.5;
    s.near = 0.5;
    s.far = 15;
    sun.shadow.bias = -0.0005;
    this.scene.add(sun);
  }

  // The ground z = 0 of the simulation is y = 0 here: a shadow-receiving
  // plane and a 1 m grid with 10 cm subdivisions, both in three.js' own xz plane.
  private addGround(half: number): void {
    const plane = new THREE.Mesh(
      new THREE.PlaneGeometry(2 * half, 2 * half),
      new THREE.MeshStandardMaterial({ color: 0xdfe3e8, roughness: 1, metalness: 0 }),
    );
    plane.name = 'ground';
    plane.rotation.x = -Math.PI / 2;
    plane.receiveShadow = true;
    this.ground.add(plane);

    const fine = new THREE.GridHelper(2 * half, 20 * half, 0xc6ccd4, 0xc6ccd4);
    fine.position.y = 0.0005;
    const coarse = new THREE.GridHelper(2 * half, 2 * half, 0x8b95a3, 0x8b95a3);
    coarse.position.y = 0.001;
    this.ground.add(fine, coarse);
  }
}

/** Frees the GPU resources of one object (not its children). */
export function disposeObject(obj: THREE.Object3D): void {
  const withGpu = obj as Partial<THREE.Mesh>;
  withGpu.geometry?.dispose();
  const mat = withGpu.material;
  const mats = mat === undefined ? [] : Array.isArray(mat) ? mat : [mat];
  for (const m of mats) {
    for (const v of Object.values(m)) if (v instanceof THREE.Texture) v.dispose();
    m.dispose();
  }
}
