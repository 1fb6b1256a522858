// Scene meshes the user drops: Wavefront .obj (three.js's OBJLoader) and
// glTF binary .glb / .gltf (GLTFLoader), turned into one triangle mesh in the
// world frame. Both formats are read as y-up (glTF's rule, and what OBJ
// exporters write by default) and turned z-up at this edge: (x, y, z) → (x, −z, y).
import { Matrix4, Mesh, Vector3, type BufferGeometry, type Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';

import type { TriangleMesh } from '../engine/core';

/** A scene file that cannot be used: which file, which field, what was expected. */
export class SceneFileError extends Error {
  constructor(
    readonly file: string,
    readonly field: string,
    readonly expected: string,
    detail?: string,
  ) {
    super(`${file}: ${field}: expected ${expected}${detail ? ` (${detail})` : ''}`);
    this.name = 'SceneFileError';
  }
}

/** Most triangles a scene mesh may have (a terrain scan; far beyond what a height field resolves). */
export const MAX_SCENE_TRIANGLES = 2_000_000;
export const SCENE_MESH_EXTENSIONS = ['.obj', '.glb', '.gltf'] as const;

function extensionOf(file: string): string {
  const dot = file.lastIndexOf('.');
  return dot < 0 ? '' : file.slice(dot).toLowerCase();
}

function parseGltf(bytes: Uint8Array, file: string): Promise<Object3D> {
  const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  return new Promise((resolve, reject) => {
    const fail = (e: unknown): void =>
      reject(new SceneFileError(file, 'glTF', 'a glTF 2.0 file with its buffers embedded', e instanceof Error ? e.message : String(e)));
    try {
      new GLTFLoader().parse(buf, '', (gltf) => resolve(gltf.scene), fail);
    } catch (e) {
      fail(e);
    }
  });
}

/** Appends one geometry's triangles, placed by its world matrix and turned z-up. */
function appendGeometry(file: string, geometry: BufferGeometry, world: Matrix4, v: number[], t: number[]): void {
  const pos = geometry.getAttribute('position');
  if (!pos || pos.itemSize !== 3) throw new SceneFileError(file, 'positions', 'vertex positions with 3 components');
  const base = v.length / 3;
  const p = new Vector3();
  for (let i = 0; i < pos.count; i++) {
    p.fromBufferAttribute(pos, i).applyMatrix4(world);
    if (!Number.isFinite(p.x) || !Number.isFinite(p.y) || !Number.isFinite(p.z)) {
      throw new SceneFileError(file, `vertex ${i}`, 'finite coordinates', `got ${pos.getX(i)}, ${pos.getY(i)}, ${pos.getZ(i)}`);
    }
    v.push(p.x, -p.z, p.y);
  }
  const index = geometry.getIndex();
  const n = index ? index.count : pos.count;
  if (n % 3 !== 0) throw new SceneFileError(file, 'faces', 'triangles (a multiple of 3 indices)', `got ${n}`);
  for (let i = 0; i < n; i++) {
    const k = index ? index.getX(i) : i;
    if (!(k >= 0 && k < pos.count)) throw new SceneFileError(file, `face index ${i}`, `a vertex 0..${pos.count - 1}`, `got ${k}`);
    t.push(base + k);
  }
}

/** Reads a scene mesh (.obj, .glb, .gltf) into world-frame triangles (z up). */
export async function readSceneMesh(bytes: Uint8Array, file: string): Promise<TriangleMesh> {
  const ext = extensionOf(file);
  let root: Object3D;
  if (ext === '.obj') {
    let text: string;
    try {
      text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
    } catch {
      throw new SceneFileError(file, 'text', 'UTF-8 text (Wavefront OBJ)');
    }
    root = new OBJLoader().parse(text);
  } else if (ext === '.glb' || ext === '.gltf') {
    root = await parseGltf(bytes, file);
  } else {
    throw new SceneFileError(file, 'file name', `one of ${SCENE_MESH_EXTENSIONS.join(', ')}`, `got '${ext || 'no extension'}'`);
  }
  root.updateMatrixWorld(true);
  const v: number[] = [];
  const t: number[] = [];
  root.traverse((o) => {
    if (o instanceof Mesh) appendGeometry(file, o.geometry as BufferGeometry, o.matrixWorld, v, t);
  });
  if (t.length === 0) throw new SceneFileError(file, 'faces', 'at least one triangle', 'the file has no triangle meshes');
  if (t.length / 3 > MAX_SCENE_TRIANGLES) {
    throw new SceneFileError(file, 'faces', `at most ${MAX_SCENE_TRIANGLES.toLocaleString('en-US')} triangles`, `got ${(t.length / 3).toLocaleString('en-US')}`);
  }
  return { vertices: Float64Array.from(v), triangles: Int32Array.from(t) };
}
