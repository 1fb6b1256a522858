// Framing a reference when it loads (web/src/view/framing.ts): a body at the
// origin under the default camera is left alone; one 40 m away, or one too
// large for the view, is framed, and is then in view from the same direction.
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';

import type { CharacterDescription } from '../../web/src/engine/core';
import { framing, inView, referenceBounds } from '../../web/src/view/framing';
import { DEFAULT_CAMERA } from '../../web/src/view/scene';

/** A world body (0, with the floor geom) and two character bodies. */
const desc = {
  bodies: [{ parent: -1 }, { parent: 0 }, { parent: 1 }],
  geoms: [{ body: 0 }, { body: 1 }, { body: 2 }],
} as unknown as CharacterDescription;

/** Frames of the two character bodies standing at at(f): pelvis 0.9 m, head 1.6 m (world body at the origin). */
function poses(frames: number, at: (f: number) => [number, number]): Float64Array {
  const p = new Float64Array(frames * 3 * 7);
  for (let f = 0; f < frames; f++) {
    const [x, y] = at(f);
    p.set([x, y, 0.9, 1, 0, 0, 0], f * 21 + 7);
    p.set([x, y, 1.6, 1, 0, 0, 0], f * 21 + 14);
  }
  return p;
}

function camera(): { cam: THREE.PerspectiveCamera; target: THREE.Vector3; world: THREE.Group } {
  const cam = new THREE.PerspectiveCamera(DEFAULT_CAMERA.fov, 16 / 9, DEFAULT_CAMERA.near, DEFAULT_CAMERA.far);
  cam.position.set(...DEFAULT_CAMERA.position);
  const target = new THREE.Vector3(...DEFAULT_CAMERA.target);
  cam.lookAt(target);
  cam.updateProjectionMatrix();
  const world = new THREE.Group();
  world.rotation.x = -Math.PI / 2; // simulation z-up under three's y-up, as the scene's world group
  return { cam, target, world };
}

describe('view framing', () => {
  it('a body at the origin is in the default view: left alone; the world body does not count', () => {
    const { cam, world } = camera();
    const box = referenceBounds(poses(10, () => [0, 0]), desc, world)!;
    expect(box.max.y).toBeCloseTo(1.9, 9); // head 1.6 m + margin, three's y is simulation z
    expect(inView(box, cam)).toBe(true);
  });

  it('a body 40 m away, or 30 m of walking, is framed and then in view', () => {
    for (const p of [poses(10, () => [40, 25]), poses(60, (f) => [0.5 * f, 0])]) {
      const { cam, target, world } = camera();
      const box = referenceBounds(p, desc, world)!;
      expect(inView(box, cam)).toBe(false);
      const to = framing(box, cam, target, 4.2);
      const dir = cam.position.clone().sub(target).normalize();
      cam.position.copy(to.position);
      cam.lookAt(to.target);
      expect(inView(box, cam)).toBe(true);
      expect(to.position.clone().sub(to.target).normalize().dot(dir)).toBeCloseTo(1, 9); // same direction
      expect(box.containsPoint(to.target)).toBe(true);
    }
  });
});
