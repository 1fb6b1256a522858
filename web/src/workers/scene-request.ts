// The tracker worker's scene request: a preset or a dropped terrain mesh
// becomes the scene the next load and track requests carry (its flat
// description) and the triangles the page draws. The page parses a dropped
// file (readSceneMesh: three.js's loaders, which the page holds anyway; in
// this worker they would add 65 KB gzipped to the build) and sends its
// triangles; sampling the height field needs the wasm core, which lives here.
import { Scene, type Core, type TriangleMesh } from '../engine/core';
import { presetDescription, terrainScene, type PresetName, type SceneInput } from '../scene/index';

/** What the page asks for: the flat ground, a preset, or the triangles of a dropped mesh file (.obj, .glb, .gltf). */
export type SceneSource = { kind: 'flat' } | { kind: 'preset'; name: PresetName } | { kind: 'mesh'; name: string; mesh: TriangleMesh };

/** The scene to draw: its triangles (world frame, z up) without the ground plane, and the ground's height. */
export interface SceneDrawing {
  vertices: Float32Array;
  triangles: Uint32Array;
  floorZ: number;
}

export type SceneReply =
  /** scene null: the flat ground at z = 0 */
  | { type: 'scene-loaded'; id: number; scene: SceneInput | null; drawing: SceneDrawing | null }
  | { type: 'scene-error'; id: number; message: string };

/** Resolves a scene source; throws EngineError naming the field (a mesh the core cannot sample). */
export function resolveScene(core: Core, source: SceneSource): { scene: SceneInput | null; drawing: SceneDrawing | null } {
  if (source.kind === 'flat') return { scene: null, drawing: null };
  const scene = source.kind === 'preset'
    ? { name: source.name, description: presetDescription(source.name) }
    : terrainScene(core, source.mesh, source.name);
  const s = Scene.create(core, scene.description);
  try {
    // floor half-size 0: no ground triangles, the view draws its own ground at floorZ
    const mesh = s.mesh([0, 0], 0);
    return {
      scene,
      drawing: { vertices: Float32Array.from(mesh.vertices), triangles: Uint32Array.from(mesh.triangles), floorZ: scene.description[0] },
    };
  } finally {
    s.free();
  }
}
