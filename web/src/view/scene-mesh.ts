// The scene the character tracks in, drawn from the core's own triangles
// (Scene.mesh: the boxes of a preset, a height field with its walls), so the
// view shows exactly the ground the simulator collides with. Simulation
// coordinates: add `group` under SceneView.world. One geometry at a time;
// the old one is freed when the scene changes.
import * as THREE from 'three';

import type { SceneDrawing } from '../workers/scene-request';
import { disposeObject } from './scene';

const SCENE_COLOR = 0xaab4c3;

export class SceneMesh {
  readonly group = new THREE.Group();
  private mesh: THREE.Mesh | null = null;

  constructor() {
    this.group.name = 'scene';
  }

  /** Shows a scene's triangles; null: the flat ground only. */
  show(drawing: SceneDrawing | null): void {
    this.clear();
    if (drawing === null || drawing.triangles.length === 0) return;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(drawing.vertices, 3));
    geometry.setIndex(new THREE.BufferAttribute(drawing.triangles, 1));
    geometry.computeBoundingSphere();
    // flat shading: box faces and height-field facets keep their own normals
    // (shared corner vertices would smooth a box into a blob)
    // polygon offset: where the scene lies on the ground (a terrain's flat
    // parts at its floor height) the ground's grid is drawn, not z-fighting
    const material = new THREE.MeshStandardMaterial({
      color: SCENE_COLOR, roughness: 0.9, metalness: 0, flatShading: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.mesh = new THREE.Mesh(geometry, material);
    this.mesh.name = 'scene mesh';
    this.mesh.castShadow = true;
    this.mesh.receiveShadow = true;
    this.group.add(this.mesh);
  }

  clear(): void {
    if (this.mesh === null) return;
    this.mesh.removeFromParent();
    disposeObject(this.mesh);
    this.mesh = null;
  }

  dispose(): void {
    this.clear();
    this.group.removeFromParent();
  }
}
