// Scenes for the tracker, the CLI and the app: a preset name or a dropped
// mesh becomes a flat scene description (what workers and links carry), and
// a scene plus the motion's extent becomes the SDF the reference is lifted
// onto and the refinement's interaction term reads.
import { buildSdf, Scene, type Core, type SceneSdf, type TriangleMesh } from '../engine/core';
import { readSceneMesh } from './mesh-file';
import { isPresetName, presetDescription, PRESET_NAMES } from './presets';

export { SceneFileError, readSceneMesh, SCENE_MESH_EXTENSIONS } from './mesh-file';
export { BOX, PRESET_NAMES, SLOPE, STAIRS, isPresetName, presetDescription, type PresetName } from './presets';

/** A scene as the tracker takes it: a name for reports and its flat description (mc_scene_create). */
export interface SceneInput {
  name: string;
  description: Float64Array;
}

/** Height-field spacing of dropped terrain meshes: 5 cm, coarser only when the mesh spans more than 1023 samples. */
export const TERRAIN_SPACING = 0.05;
const MAX_TERRAIN_SAMPLES = 1024;

/** A dropped terrain mesh (.obj, .glb, .gltf) as a height-field scene. */
export async function sceneFromMeshFile(core: Core, bytes: Uint8Array, file: string): Promise<SceneInput> {
  return terrainScene(core, await readSceneMesh(bytes, file), file);
}

/**
 * A terrain mesh already read (readSceneMesh) as a height-field scene. Apart
 * from sceneFromMeshFile for the app: its page parses the file with the
 * three.js it already holds, and the tracker worker, without three.js, samples it.
 */
export function terrainScene(core: Core, mesh: TriangleMesh, file: string): SceneInput {
  let extent = 0;
  for (let a = 0; a < 2; a++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = a; i < mesh.vertices.length; i += 3) {
      lo = Math.min(lo, mesh.vertices[i]);
      hi = Math.max(hi, mesh.vertices[i]);
    }
    extent = Math.max(extent, hi - lo);
  }
  const spacing = Math.max(TERRAIN_SPACING, extent / (MAX_TERRAIN_SAMPLES - 1) * 1.001);
  const scene = Scene.fromTerrain(core, mesh, spacing);
  try {
    return { name: file, description: scene.description() };
  } finally {
    scene.free();
  }
}

/** `stairs`, `box`, `slope`, or a mesh file read with `read`. */
export async function sceneFromArg(core: Core, arg: string, read: (path: string) => Uint8Array): Promise<SceneInput> {
  if (isPresetName(arg)) return { name: arg, description: presetDescription(arg) };
  if (!/\.(obj|glb|gltf)$/i.test(arg)) {
    throw new Error(`--scene must be one of ${PRESET_NAMES.join(', ')} or a .obj/.glb/.gltf file, got '${arg}'`);
  }
  let bytes: Uint8Array;
  try {
    bytes = read(arg);
  } catch (e) {
    throw new Error(`cannot read ${arg}: ${(e as Error).message}`);
  }
  return sceneFromMeshFile(core, bytes, arg);
}

/** How the CLI's summary and the app name a scene: the preset, or the mesh file and the height field taken from it. */
export function sceneSummary(scene: SceneInput | null): string {
  if (scene === null) return 'flat ground (z = 0)';
  if (isPresetName(scene.name)) return `${scene.name} preset (docs/scenes.md)`;
  // a dropped mesh is a height field: [floor_z, 0 boxes, 1, cx cy hx hy nrow ncol, heights]
  const [, , , , , hx, , nrow, ncol] = scene.description;
  return `${scene.name} as a ${nrow} × ${ncol} height field, ${((2 * hx) / (ncol - 1) * 100).toFixed(1)} cm apart`;
}

/** SDF resolution and margin for tracking (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.6: 256 samples along the longest axis). */
export const SCENE_SDF_RESOLUTION = 256;
export const SCENE_SDF_MARGIN = 0.5;
/** Ground beyond the motion's horizontal extent, on every side, metres. */
const GROUND_BEYOND = 1.5;

/**
 * The x-y rectangle [x0, y0, x1, y1] of points stored `stride` numbers apart
 * (x and y first), each moved by `shift` when given: what a motion's pelvis
 * covers, for sceneSdf.
 */
export function xyExtent(points: ArrayLike<number>, stride: number, shift?: ArrayLike<number>): [number, number, number, number] {
  const b: [number, number, number, number] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let o = 0; o + 1 < points.length; o += stride) {
    for (let a = 0; a < 2; a++) {
      const x = shift ? points[o + a] + shift[a] : points[o + a];
      b[a] = Math.min(b[a], x);
      b[a + 2] = Math.max(b[a + 2], x);
    }
  }
  return b;
}

/** The SDF of a scene over the x-y rectangle [x0, y0, x1, y1] a motion covers (plus GROUND_BEYOND). */
export function sceneSdf(core: Core, scene: Scene, xy: [number, number, number, number]): SceneSdf {
  const centre: [number, number] = [(xy[0] + xy[2]) / 2, (xy[1] + xy[3]) / 2];
  const half = Math.max(xy[2] - xy[0], xy[3] - xy[1]) / 2 + GROUND_BEYOND;
  const mesh = scene.mesh(centre, half);
  return buildSdf(core, mesh.vertices, mesh.triangles, SCENE_SDF_RESOLUTION, SCENE_SDF_MARGIN);
}
