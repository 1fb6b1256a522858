// The one three.js scene of the app: renderer, camera, lights, ground grid
// and disposal of every GPU resource it holds. It knows no DOM: it draws into
// the render worker's OffscreenCanvas (web/src/view/host.ts). It renders on demand, only after a change,
// since a render is the costliest drawing work (headless Chromium's software
// WebGL: tens of ms each).
//
// Frames: three.js is y-up, the simulation (MuJoCo) is z-up, metres. The
// conversion happens here and only here: anything built in simulation
// coordinates goes under `scene.world` (see createSimulationFrame), never
// into the three.js scene directly.
import * as THREE from 'three';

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

/** The default camera: front-right of the character, 4.2 m from its middle. */
export const DEFAULT_CAMERA = { position: [1.9, 1.55, 3.7] as const, target: [0, 0.8, 0] as const, fov: 40, near: 0.05, far: 100 };

export class SceneView {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera: THREE.PerspectiveCamera;
  /** parent of everything given in simulation coordinates (z-up) */
  readonly world = createSimulationFrame();
  /** number of frames rendered so far */
  frames = 0;
  /** the ground plane and its grids (three.js y = simulation z), moved by setGroundHeight */
  private readonly ground = new THREE.Group();
  private dirty = true;
  private disposed = false;

  /**
   * Draws into `canvas`: in the app an OffscreenCanvas in the render worker
   * (web/src/workers/render.worker.ts), so nothing here touches the DOM.
   */
  constructor(readonly canvas: HTMLCanvasElement | OffscreenCanvas, groundHalfSize = 5) {
    // Throws with the browser's reason if WebGL is unavailable; the caller reports it.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;

    this.scene.background = new THREE.Color(0xeef1f5);
    this.scene.fog = new THREE.Fog(0xeef1f5, 8, 18);

    const c = DEFAULT_CAMERA;
    this.camera = new THREE.PerspectiveCamera(c.fov, 1, c.near, c.far);
    this.camera.position.set(...c.position);
    this.camera.lookAt(...c.target);

    this.addLights();
    this.addGround(groundHalfSize);
    this.scene.add(this.ground, this.world);
  }

  /** Something shown changed: the next renderIfChanged() renders. */
  invalidate(): void {
    this.dirty = true;
  }

  get changed(): boolean {
    return this.dirty && !this.disposed;
  }

  /** Renders if something changed since the last render; returns whether it did. */
  renderIfChanged(): boolean {
    if (!this.changed) return false;
    this.renderNow();
    return true;
  }

  /** Renders now, changed or not (stills: the canvas is read in the same task). */
  renderNow(): void {
    if (this.disposed) return;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    this.frames++;
  }

  get contextLost(): boolean {
    return this.renderer.getContext().isContextLost();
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

  /** The drawing buffer follows the page's element: CSS pixels and the page's pixel ratio. */
  resize(width: number, height: number, pixelRatio: number): void {
    const w = Math.max(1, Math.round(width));
    const h = Math.max(1, Math.round(height));
    this.renderer.setPixelRatio(Math.min(pixelRatio, 2));
    this.renderer.setSize(w, h, false); // no style: the page sizes its element
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.invalidate();
  }

  /** Frees the renderer and every geometry, material and texture in the scene. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.scene.traverse((obj) => disposeObject(obj));
    this.scene.clear();
    this.renderer.dispose();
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
