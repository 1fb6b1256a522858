// The SMPL-format body mesh skinned onto the physical character (linear
// blend skinning by three.js' SkinnedMesh): one Bone per character body,
// placed from the same body world poses as CharacterMesh (Sim.bodyPoses), so
// the mesh moves with exactly the joint rotations of the character it covers.
//
// Bind pose: every body frame is the SMPL T-pose frame (docs/character.md),
// so a vertex v bound to body b sits at pose_b · (v − J_b), J_b being b's SMPL
// joint in the T-pose: each bone's inverse bind matrix is a translation by
// −J_b, and the mesh is bound with an identity bind matrix. Add `group`
// under SceneView.world (simulation coordinates, z-up).
import * as THREE from 'three';

import type { CharacterDescription } from '../engine/core';
import { setQuatWxyz } from './character-mesh';

/** What the tracker worker sends of a body model (web/src/motion/smpl-model.ts). */
export interface BodyMeshData {
  /** V×3 T-pose vertices of the shape, SMPL frame, metres */
  positions: Float32Array;
  /** F×3 triangles */
  faces: Uint32Array;
  /** V×4 SMPL joint indices and their weights (each row sums to 1) */
  skinJoints: Uint16Array;
  skinWeights: Float32Array;
  /** the 24 SMPL T-pose joints of the shape (72) */
  joints: Float64Array;
}

export class SkinnedBody {
  readonly group = new THREE.Group();
  readonly mesh: THREE.SkinnedMesh;
  private readonly bones: THREE.Bone[];

  constructor(desc: CharacterDescription, data: BodyMeshData) {
    this.group.name = 'skinned body';
    const bodyOf = new Map<number, number>();
    desc.bodies.forEach((b, i) => b.smpl >= 0 && bodyOf.set(b.smpl, i));
    this.bones = desc.bodies.map((b) => {
      const bone = new THREE.Bone();
      bone.name = b.name;
      this.group.add(bone); // flat: each bone gets its world pose directly
      return bone;
    });
    const inverses = desc.bodies.map((b) => {
      const j = 3 * Math.max(0, b.smpl);
      return new THREE.Matrix4().makeTranslation(-data.joints[j], -data.joints[j + 1], -data.joints[j + 2]);
    });
    const skinIndex = new Uint16Array(data.skinJoints.length);
    for (let i = 0; i < skinIndex.length; i++) {
      const body = bodyOf.get(data.skinJoints[i]);
      if (body === undefined) throw new Error(`skinned body: SMPL joint ${data.skinJoints[i]} has no body in the character`);
      skinIndex[i] = body;
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(data.positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(data.faces, 1));
    geometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(skinIndex, 4));
    geometry.setAttribute('skinWeight', new THREE.BufferAttribute(data.skinWeights, 4));
    geometry.computeVertexNormals();
    const material = new THREE.MeshStandardMaterial({
      color: 0xc98f7a, roughness: 0.75, metalness: 0, transparent: true, opacity: 0.85, side: THREE.DoubleSide,
    });
    this.mesh = new THREE.SkinnedMesh(geometry, material);
    this.mesh.name = 'skinned body mesh';
    this.mesh.castShadow = true;
    // The bind-pose bounds say nothing about where the bones take the mesh.
    this.mesh.frustumCulled = false;
    this.group.add(this.mesh);
    this.mesh.bind(new THREE.Skeleton(this.bones, inverses), new THREE.Matrix4());
  }

  /** Places every bone from nbody × (x, y, z, qw, qx, qy, qz) world poses (Sim.bodyPoses). */
  setPoses(poses: ArrayLike<number>): void {
    if (poses.length !== 7 * this.bones.length) {
      throw new Error(`skinned body: expected ${7 * this.bones.length} pose values, got ${poses.length}`);
    }
    this.bones.forEach((b, i) => {
      b.position.set(poses[7 * i], poses[7 * i + 1], poses[7 * i + 2]);
      setQuatWxyz(b.quaternion, poses, 7 * i + 3);
    });
  }

  dispose(): void {
    this.group.removeFromParent();
    this.mesh.geometry.dispose();
    (this.mesh.material as THREE.Material).dispose();
    this.mesh.skeleton.dispose();
    this.group.clear();
  }
}
