// What the scene shows of a motion: the reference as a translucent ghost,
// the tracked result solid, and during tracking the candidate states of the
// current frame (translucent, coloured by cost, best first). All poses are
// nbody × 7 (x, y, z, qw, qx, qy, qz) in simulation coordinates; add `group`
// under SceneView.world.
import * as THREE from 'three';

import type { CharacterDescription } from '../engine/core';
import { CandidateView } from './candidates';
import { MAX_CANDIDATES, MAX_SAVED_DRAWN } from './commands';
import { CharacterMesh } from './character-mesh';
import type { SkinnedBody } from './skinned-body';

/** Offset of the ghost in "beside" mode (m, simulation x). */
const BESIDE = 1.0;
const GHOST_COLOR = 0xf0a030;

export class MotionStage {
  readonly group = new THREE.Group();
  private ghost: CharacterMesh | null = null;
  private result: CharacterMesh | null = null;
  private candidates: CandidateView | null = null;
  private nb = 0;
  private description: CharacterDescription | null = null;
  private referencePoses: Float64Array | null = null;
  private resultPoses: Float64Array | null = null;
  private resultFirst = 0;
  private skin: SkinnedBody | null = null;

  constructor() {
    this.group.name = 'motion stage';
  }

  get hasResult(): boolean {
    return this.resultPoses !== null;
  }

  /** A new reference (clears result and candidates). */
  setReference(desc: CharacterDescription, poses: Float64Array): void {
    this.clearResult();
    this.description = desc;
    this.nb = 7 * desc.bodies.length;
    this.referencePoses = poses;
    this.ghost?.dispose();
    this.ghost = new CharacterMesh(desc, { color: GHOST_COLOR, opacity: 0.35 });
    this.ghost.group.name = 'reference ghost';
    this.group.add(this.ghost.group);
    this.ghost.group.position.x = this.ghostOffset;
    this.candidates?.dispose();
    this.candidates = new CandidateView(desc, MAX_CANDIDATES, MAX_SAVED_DRAWN);
    this.candidates.clear();
    this.group.add(this.candidates.group);
    this.result?.dispose();
    this.result = new CharacterMesh(desc, { color: 0x4f7cac });
    this.result.group.name = 'tracked result';
    this.result.group.visible = false;
    this.group.add(this.result.group);
  }

  setResult(poses: Float64Array, first: number): void {
    if (this.description === null) throw new Error('a result needs its reference first');
    this.clearCandidates();
    this.resultPoses = poses;
    this.resultFirst = first;
    if (this.result) this.result.group.visible = true;
  }

  clearResult(): void {
    this.resultPoses = null;
    if (this.result) this.result.group.visible = false;
    this.clearCandidates();
  }

  setGhostBeside(beside: boolean): void {
    this.ghostOffset = beside ? BESIDE : 0;
    if (this.ghost) this.ghost.group.position.x = this.ghostOffset;
    if (this.skin && !this.resultPoses) this.skin.group.position.x = this.ghostOffset;
  }

  /**
   * The skinned body mesh (owned by the stage from now on; null removes it).
   * It covers the result when there is one, else the reference ghost.
   */
  setSkin(skin: SkinnedBody | null): void {
    this.skin?.dispose();
    this.skin = skin;
    if (skin) this.group.add(skin.group);
  }

  setSkinVisible(on: boolean): void {
    if (this.skin) this.skin.group.visible = on;
  }

  private ghostOffset = 0;

  /** Shows frame f: of the result when there is one, else of the reference. */
  showFrame(f: number): void {
    if (this.referencePoses === null) return;
    const refFrame = this.resultPoses ? f + this.resultFirst : f;
    this.ghostAt(refFrame);
    if (this.resultPoses && this.result) {
      const frames = this.resultPoses.length / this.nb;
      const i = Math.min(frames - 1, Math.max(0, f));
      const pose = this.resultPoses.subarray(i * this.nb, (i + 1) * this.nb);
      this.result.setPoses(pose);
      if (this.skin) {
        this.skin.group.position.x = 0;
        this.skin.setPoses(pose);
      }
    }
  }

  /**
   * The reference frame the candidates reached; the body poses and costs of
   * the saved states sent (best first); how many of them to draw as bodies.
   */
  showCandidates(frame: number, poses: Float64Array, costs: Float64Array, bodies: number): void {
    if (this.description === null || this.candidates === null) return;
    this.ghostAt(frame);
    this.candidates.show(poses, costs, bodies);
  }

  clearCandidates(): void {
    this.candidates?.clear();
  }

  dispose(): void {
    this.setSkin(null);
    this.candidates?.dispose();
    this.candidates = null;
    this.result?.dispose();
    this.result = null;
    this.ghost?.dispose();
    this.ghost = null;
    this.group.removeFromParent();
  }

  private ghostAt(frame: number): void {
    if (!this.ghost || !this.referencePoses) return;
    const frames = this.referencePoses.length / this.nb;
    const i = Math.min(frames - 1, Math.max(0, frame));
    const pose = this.referencePoses.subarray(i * this.nb, (i + 1) * this.nb);
    this.ghost.setPoses(pose);
    if (this.skin && !this.resultPoses) {
      this.skin.group.position.x = this.ghostOffset;
      this.skin.setPoses(pose);
    }
  }
}
