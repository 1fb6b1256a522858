// Framing the reference when a motion loads: a clip recorded far from the
// origin (mocap volumes rarely centre their takes on it) would otherwise
// load off-screen. The camera moves only when part of the reference is out
// of view, keeping its viewing direction, so reloading the same motion (a new
// body, a new scene) leaves a camera the user has placed where it is.
import * as THREE from 'three';

import type { CharacterDescription } from '../engine/core';

/** Room around the bodies' origins for their geometry, m. */
const BODY_MARGIN = 0.3;
/** The framed reference fills this share of the view's smaller angle. */
const FILL = 0.85;
/** A reference whose centre is within this share of the view's half-size from its middle … */
const CENTRE = 0.6;
/** … and whose bounding sphere is at most this many times the view's half-size there is left in place. */
const OVERSIZE = 1.5;

/**
 * Bounds, in the scene's coordinates, of the character's bodies (those with
 * a geom, save MuJoCo's world body: it stays at the origin) over every
 * frame of `poses` (frames × nbody × 7, simulation coordinates), placed by
 * `world` (the simulation frame's group); null when there are none.
 */
export function referenceBounds(poses: Float64Array, desc: CharacterDescription, world: THREE.Object3D): THREE.Box3 | null {
  const nbody = desc.bodies.length;
  const drawn = [...new Set(desc.geoms.map((g) => g.body))].filter((b) => b >= 0 && b < nbody && desc.bodies[b].parent >= 0);
  if (nbody === 0 || drawn.length === 0 || poses.length < 7 * nbody) return null;
  const sim = new THREE.Box3();
  const p = new THREE.Vector3();
  for (let f = 0; f + 7 * nbody <= poses.length; f += 7 * nbody) {
    for (const b of drawn) sim.expandByPoint(p.set(poses[f + 7 * b], poses[f + 7 * b + 1], poses[f + 7 * b + 2]));
  }
  sim.expandByScalar(BODY_MARGIN);
  world.updateMatrixWorld();
  return sim.applyMatrix4(world.matrixWorld);
}

/**
 * Whether the camera shows the box well enough to leave it where it is: the
 * box's centre in the middle of the view (within CENTRE of the half-width
 * and half-height) and the box not larger than the view at that distance.
 * Not "every corner inside": a clip standing at the origin under the default
 * camera stays as it was.
 */
export function inView(box: THREE.Box3, camera: THREE.PerspectiveCamera): boolean {
  camera.updateMatrixWorld();
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const ndc = sphere.center.clone().project(camera);
  const depth = sphere.center.clone().applyMatrix4(camera.matrixWorldInverse).z; // negative: in front
  if (!(depth < 0) || Math.abs(ndc.x) > CENTRE || Math.abs(ndc.y) > CENTRE) return false;
  const half = Math.min(THREE.MathUtils.degToRad(camera.fov) / 2, Math.atan(Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2) * camera.aspect));
  return sphere.radius <= -depth * Math.tan(half) * OVERSIZE;
}

/**
 * Where the camera goes to frame `box`: aimed at its centre from the
 * direction it looks from now (camera − target), at least `minDistance` away.
 */
export function framing(box: THREE.Box3, camera: THREE.PerspectiveCamera, target: THREE.Vector3, minDistance: number): { target: THREE.Vector3; position: THREE.Vector3 } {
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const vFov = THREE.MathUtils.degToRad(camera.fov);
  const hFov = 2 * Math.atan(Math.tan(vFov / 2) * camera.aspect);
  const half = (FILL * Math.min(vFov, hFov)) / 2;
  const distance = Math.max(minDistance, sphere.radius / Math.sin(half));
  const dir = camera.position.clone().sub(target);
  if (dir.lengthSq() === 0) dir.set(0, 0, 1);
  dir.normalize();
  return { target: sphere.center.clone(), position: sphere.center.clone().addScaledVector(dir, distance) };
}
