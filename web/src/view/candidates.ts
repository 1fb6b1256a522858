// What the sampler did on the frame just tracked: the lowest-cost rollouts'
// end states as translucent bodies coloured by cost (the top N), and every
// saved state sent (the start states of the next frame) as thin stick
// figures in the same colours. The top N of the rollouts *are* the first N
// saved states: the tracker keeps the K lowest costs of the frame.
//
// Drawn with one InstancedMesh per geom of the character and one
// LineSegments, so the number of draw calls does not grow with N or K.
// Simulation coordinates (z-up): add `group` under SceneView.world.
import * as THREE from 'three';

import type { CharacterDescription } from '../engine/core';
import { geomGeometry, setQuatWxyz } from './character-mesh';
import { costHsl } from './cost-scale';

export class CandidateView {
  readonly group = new THREE.Group();
  private readonly geoms: { mesh: THREE.InstancedMesh; body: number; local: THREE.Matrix4 }[] = [];
  private readonly lines: THREE.LineSegments;
  private readonly linePos: Float32Array;
  private readonly lineCol: Float32Array;
  private readonly links: [number, number][];
  private readonly nbody: number;
  private readonly material: THREE.MeshStandardMaterial;

  constructor(desc: CharacterDescription, readonly maxBodies: number, readonly maxLines: number) {
    this.group.name = 'candidates';
    this.nbody = desc.bodies.length;
    this.material = new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.6, transparent: true, opacity: 0.28, depthWrite: false });
    for (const g of desc.geoms) {
      const geometry = geomGeometry(g);
      if (geometry === null) continue;
      const mesh = new THREE.InstancedMesh(geometry, this.material, maxBodies);
      mesh.count = 0;
      // made now, not lazily by setColorAt: its shader variant is compiled with the rest (SceneView.precompile)
      mesh.instanceColor = new THREE.InstancedBufferAttribute(new Float32Array(3 * maxBodies), 3);
      mesh.frustumCulled = false; // instances move far from the geometry's own bounds
      const local = new THREE.Matrix4().compose(
        new THREE.Vector3().fromArray(g.pos), setQuatWxyz(new THREE.Quaternion(), g.quat, 0), new THREE.Vector3(1, 1, 1));
      this.geoms.push({ mesh, body: g.body, local });
      this.group.add(mesh);
    }
    // pelvis-to-child links of the tree (not to the world body)
    this.links = desc.bodies.flatMap((b, i) => (b.parent > 0 ? [[b.parent, i] as [number, number]] : []));
    this.linePos = new Float32Array(maxLines * this.links.length * 6);
    this.lineCol = new Float32Array(this.linePos.length);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.linePos, 3).setUsage(THREE.DynamicDrawUsage));
    geometry.setAttribute('color', new THREE.BufferAttribute(this.lineCol, 3).setUsage(THREE.DynamicDrawUsage));
    geometry.setDrawRange(0, 0);
    this.lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.7 }));
    this.lines.frustumCulled = false;
    this.group.add(this.lines);
  }

  /**
   * poses: count × nbody × 7 body poses of saved states, best first, with
   * their costs; the first `bodies` of them are drawn as bodies, all as lines.
   */
  show(poses: Float64Array, costs: Float64Array, bodies: number): void {
    const nb = 7 * this.nbody;
    const count = Math.min(costs.length, poses.length / nb);
    const nBodies = Math.min(bodies, count, this.maxBodies);
    const nLines = Math.min(count, this.maxLines);
    const color = new THREE.Color();
    const world = new THREE.Matrix4();
    const m = new THREE.Matrix4();
    const q = new THREE.Quaternion();
    const p = new THREE.Vector3();
    const one = new THREE.Vector3(1, 1, 1);
    for (const g of this.geoms) g.mesh.count = nBodies;
    for (let i = 0; i < nBodies; i++) {
      color.setHSL(...costHsl(costs[i]));
      for (const g of this.geoms) {
        const o = i * nb + 7 * g.body;
        world.compose(p.set(poses[o], poses[o + 1], poses[o + 2]), setQuatWxyz(q, poses, o + 3), one);
        g.mesh.setMatrixAt(i, m.multiplyMatrices(world, g.local));
        g.mesh.setColorAt(i, color);
      }
    }
    for (const g of this.geoms) {
      g.mesh.instanceMatrix.needsUpdate = true;
      g.mesh.instanceColor!.needsUpdate = true;
    }
    let v = 0;
    for (let i = 0; i < nLines; i++) {
      color.setHSL(...costHsl(costs[i]));
      for (const [a, b] of this.links) {
        for (const body of [a, b]) {
          const o = i * nb + 7 * body;
          this.linePos.set([poses[o], poses[o + 1], poses[o + 2]], 3 * v);
          this.lineCol.set([color.r, color.g, color.b], 3 * v);
          v++;
        }
      }
    }
    const geo = this.lines.geometry;
    geo.setDrawRange(0, v);
    geo.attributes.position.needsUpdate = true;
    geo.attributes.color.needsUpdate = true;
    this.group.visible = count > 0;
  }

  clear(): void {
    this.group.visible = false;
  }

  dispose(): void {
    this.group.removeFromParent();
    for (const g of this.geoms) {
      g.mesh.geometry.dispose();
      g.mesh.dispose();
    }
    this.material.dispose();
    this.lines.geometry.dispose();
    (this.lines.material as THREE.Material).dispose();
    this.group.clear();
  }
}
