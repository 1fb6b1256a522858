// What the page tells the render worker and what it hears back. The page
// (web/src/view/client.ts) keeps the DOM and the timeline; the render worker
// (web/src/view/host.ts) keeps every three.js object, the camera and its
// controls, and draws. Poses are nbody × 7 (x, y, z, qw, qx, qy, qz),
// simulation coordinates, as the engine gives them.
import type { CharacterDescription, TriangleMesh } from '../engine/core';
import type { SceneDrawing } from '../workers/scene-request';
import type { ForwardedEvent } from './pointer-proxy';
import type { BodyMeshData } from './skinned-body';

/** Most lowest-cost rollouts drawn as bodies (the "top N" setting's maximum). */
export const MAX_CANDIDATES = 20;
/** Most saved states the tracker worker poses and sends per frame (drawn as stick figures). */
export const MAX_SAVED_DRAWN = 64;

export type ViewCommand =
  | { type: 'init'; canvas: OffscreenCanvas; width: number; height: number; pixelRatio: number }
  /** draws from now on (the page holds the first frame back until a motion is loaded) */
  | { type: 'start' }
  | { type: 'resize'; width: number; height: number; pixelRatio: number }
  /** a pointer or wheel event on the page's canvas, for the camera controls */
  | { type: 'input'; event: ForwardedEvent }
  /** a new reference ghost (clears result and candidates) */
  | { type: 'reference'; description: CharacterDescription; poses: Float64Array }
  | { type: 'result'; poses: Float64Array; first: number }
  | { type: 'clear-result' }
  /** frame f of the result when there is one, else of the reference */
  | { type: 'frame'; f: number }
  /** the saved states of a tracked frame, best first; the first `bodies` drawn as bodies */
  | { type: 'candidates'; frame: number; poses: Float64Array; costs: Float64Array; bodies: number }
  | { type: 'clear-candidates' }
  | { type: 'ghost-beside'; on: boolean }
  /** the skinned body mesh of a body model (null removes it); name: the model file, for errors */
  | { type: 'skin'; skin: { name: string; description: CharacterDescription; mesh: BodyMeshData } | null }
  | { type: 'skin-visible'; on: boolean }
  /** the scene's triangles (null: flat ground) and the ground height under them */
  | { type: 'scene'; drawing: SceneDrawing | null }
  /** the idle default character of the start page */
  | { type: 'idle'; description: CharacterDescription }
  | { type: 'idle-poses'; poses: Float64Array }
  | { type: 'idle-visible'; on: boolean }
  /** a PNG of the view as it is now */
  | { type: 'screenshot'; id: number }
  /**
   * A dropped scene mesh (.obj, .glb, .gltf) to parse: three.js's loaders
   * live in this worker, and a large file is parsed off the page's thread.
   */
  | { type: 'read-scene-file'; id: number; name: string; bytes: Uint8Array };

/**
 * Whether the page waits for a command to be drawn (ViewEvent seq counts
 * these only): not for the idle demo's poses, a stream that never settles.
 */
export const awaited = (c: ViewCommand): boolean => c.type !== 'idle-poses';

export type ViewEvent =
  /**
   * A frame was drawn. seq: how many commands the host had received then, so
   * the page knows which of its changes are on screen; start/duration in the
   * worker's clock (origin: its performance.timeOrigin).
   */
  | {
    type: 'rendered'; seq: number; start: number; duration: number; origin: number;
    frames: number; width: number; height: number; contextLost: boolean;
  }
  /** the commands up to seq changed nothing on screen (no render needed) */
  | { type: 'settled'; seq: number }
  | { type: 'screenshot'; id: number; png: Blob | null; message: string }
  /** mesh null: the file could not be used, message says why */
  | { type: 'scene-file'; id: number; mesh: TriangleMesh | null; message: string }
  /**
   * Where the camera looks after a reference was shown (target in simulation
   * coordinates, m) and whether it moved to frame it.
   */
  | { type: 'camera'; target: [number, number, number]; distance: number; framed: boolean }
  /** the cursor the camera controls ask for over the canvas */
  | { type: 'cursor'; cursor: string }
  /** fatal: the view cannot draw at all (no WebGL, context lost) */
  | { type: 'error'; message: string; fatal: boolean };
