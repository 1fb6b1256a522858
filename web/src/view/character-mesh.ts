// three.js meshes of a physical character, built from its description
// (mc_character_json): one Group per body, holding that body's geoms in the
// body frame. setPoses() places every body from its world pose, so the same
// class draws the simulated character, the reference ghost and candidate
// rollouts; only colour and opacity differ.
//
// Everything here is in simulation coordinates (MuJoCo, z-up): add `group`
// under SceneView.world, which converts to three.js' y-up.
import * as THREE from 'three';

import type { CharacterDescription } from '../engine/core';
import { disposeObject } from './scene';

export interface CharacterMeshOptions {
  /** default 0x4f7cac */
  color?: THREE.ColorRepresentation;
  /** 1 = opaque (default); below 1 the meshes are transparent and write no depth */
  opacity?: number;
  /** default true for opaque meshes, false for transparent ones */
  castShadow?: boolean;
}

export type GeomDesc = CharacterDescription['geoms'][number];

export class CharacterMesh {
  /** parent of the body groups; its own transform stays identity */
  readonly group = new THREE.Group();
  /** one group per body of the description, index = MuJoCo body id */
  readonly bodies: THREE.Group[];
  private readonly material: THREE.MeshStandardMaterial;

  constructor(desc: CharacterDescription, options: CharacterMeshOptions = {}) {
    const opacity = options.opacity ?? 1;
    this.material = new THREE.MeshStandardMaterial({
      color: options.color ?? 0x4f7cac,
      roughness: 0.6,
      metalness: 0.05,
      transparent: opacity < 1,
      opacity,
      depthWrite: opacity >= 1,
    });
    const castShadow = options.castShadow ?? opacity >= 1;

    this.group.name = 'character';
    this.bodies = desc.bodies.map((b) => {
      const g = new THREE.Group();
      g.name = b.name;
      this.group.add(g);
      return g;
    });
    for (const geom of desc.geoms) {
      const geometry = geomGeometry(geom);
      if (geometry === null) continue; // the ground plane is the scene's
      if (geom.body < 0 || geom.body >= this.bodies.length) {
        throw new Error(`character description: geom on body ${geom.body}, but there are ${this.bodies.length} bodies`);
      }
      const mesh = new THREE.Mesh(geometry, this.material);
      mesh.position.fromArray(geom.pos);
      setQuatWxyz(mesh.quaternion, geom.quat, 0);
      mesh.castShadow = castShadow;
      mesh.receiveShadow = opacity >= 1;
      this.bodies[geom.body].add(mesh);
    }
  }

  /** Places every body from nbody × (x, y, z, qw, qx, qy, qz) world poses (Sim.bodyPoses). */
  setPoses(poses: ArrayLike<number>): void {
    if (poses.length !== 7 * this.bodies.length) {
      throw new Error(`setPoses: expected ${7 * this.bodies.length} values (${this.bodies.length} bodies × 7), got ${poses.length}`);
    }
    for (let i = 0; i < this.bodies.length; i++) {
      const g = this.bodies[i];
      g.position.set(poses[7 * i], poses[7 * i + 1], poses[7 * i + 2]);
      setQuatWxyz(g.quaternion, poses, 7 * i + 3);
    }
  }

  setColor(color: THREE.ColorRepresentation): void {
    this.material.color.set(color);
  }

  setOpacity(opacity: number): void {
    this.material.opacity = opacity;
    this.material.transparent = opacity < 1;
    this.material.depthWrite = opacity >= 1;
    this.material.needsUpdate = true;
  }

  /** Removes the meshes from their parent and frees their geometries and material. */
  dispose(): void {
    this.group.removeFromParent();
    this.group.traverse((obj) => disposeObject(obj));
    this.group.clear();
  }
}

// MuJoCo geom sizes: sphere [r]; capsule [r, half-length along local z]; box half-extents.
export function geomGeometry(g: GeomDesc): THREE.BufferGeometry | null {
  switch (g.type) {
    case 'sphere':
      return new THREE.SphereGeometry(g.size[0], 24, 16);
    case 'capsule': {
      // CapsuleGeometry runs along y; turn it onto the geom's z.
      const geo = new THREE.CapsuleGeometry(g.size[0], 2 * g.size[1], 8, 20);
      geo.rotateX(Math.PI / 2);
      return geo;
    }
    case 'box':
      return new THREE.BoxGeometry(2 * g.size[0], 2 * g.size[1], 2 * g.size[2]);
    case 'plane':
      return null;
    default:
      throw new Error(`character description: geom type "${g.type}" is not drawable (sphere, capsule, box, plane)`);
  }
}

/** MuJoCo (w, x, y, z) at q[offset] into a three.js quaternion (x, y, z, w). */
export function setQuatWxyz(out: THREE.Quaternion, q: ArrayLike<number>, offset: number): THREE.Quaternion {
  return out.set(q[offset + 1], q[offset + 2], q[offset + 3], q[offset]);
}
