// The camera controls of the render worker: OrbitControls on the stand-in
// element, fed with events as the page forwards them, moves the camera as a
// drag and a wheel on a real canvas would.
import { PerspectiveCamera, Vector3 } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { describe, expect, it } from 'vitest';

import { PointerProxy, type ForwardedEvent } from '../../web/src/view/pointer-proxy';

const base: ForwardedEvent = {
  type: 'pointerdown', pointerId: 1, pointerType: 'mouse', button: 0, clientX: 0, clientY: 0, pageX: 0, pageY: 0,
  ctrlKey: false, metaKey: false, shiftKey: false, deltaY: 0, deltaMode: 0,
};
const at = (type: ForwardedEvent['type'], x: number, y: number, extra: Partial<ForwardedEvent> = {}): ForwardedEvent =>
  ({ ...base, type, clientX: x, clientY: y, pageX: x, pageY: y, ...extra });

function rig(): { camera: PerspectiveCamera; element: PointerProxy; controls: OrbitControls } {
  const element = new PointerProxy();
  element.setSize(800, 600);
  const camera = new PerspectiveCamera(40, 800 / 600, 0.05, 100);
  camera.position.set(0, 1, 4);
  const controls = new OrbitControls(camera, element as unknown as HTMLElement);
  controls.target.set(0, 1, 0);
  controls.update();
  return { camera, element, controls };
}

describe('PointerProxy + OrbitControls', () => {
  it('a left drag orbits the camera around the target, at the same distance', () => {
    const { camera, element, controls } = rig();
    let changes = 0;
    controls.addEventListener('change', () => changes++);
    const before = camera.position.clone();
    element.dispatch(at('pointerdown', 400, 300));
    for (let x = 410; x <= 500; x += 10) element.dispatch(at('pointermove', x, 300));
    element.dispatch(at('pointerup', 500, 300));
    controls.update();
    expect(changes).toBeGreaterThan(0);
    expect(camera.position.distanceTo(before)).toBeGreaterThan(0.5);
    expect(camera.position.distanceTo(controls.target)).toBeCloseTo(before.distanceTo(controls.target), 6);
    // released: later moves do nothing
    const after = camera.position.clone();
    element.dispatch(at('pointermove', 700, 100));
    controls.update();
    expect(camera.position.equals(after)).toBe(true);
  });

  it('the wheel zooms towards the target; a right drag pans', () => {
    const { camera, element, controls } = rig();
    const d0 = camera.position.distanceTo(controls.target);
    element.dispatch(at('wheel', 400, 300, { deltaY: 100 }));
    controls.update();
    expect(camera.position.distanceTo(controls.target)).toBeGreaterThan(d0); // scroll down: out
    const target = controls.target.clone();
    element.dispatch(at('pointerdown', 400, 300, { button: 2 }));
    element.dispatch(at('pointermove', 450, 300, { button: 2 }));
    element.dispatch(at('pointerup', 450, 300, { button: 2 }));
    controls.update();
    expect(controls.target.distanceTo(target)).toBeGreaterThan(0.01);
    expect(new Vector3().subVectors(controls.target, target).y).toBeCloseTo(0, 6); // sideways, camera level
  });

  it('the cursor the controls set reaches the page: grab, grabbing while dragged, grab again', () => {
    const cursors: string[] = [];
    const element = new PointerProxy((c) => cursors.push(c));
    element.setSize(800, 600);
    const controls = new OrbitControls(new PerspectiveCamera(), element as unknown as HTMLElement);
    controls.cursorStyle = 'grab';
    element.dispatch(at('pointerdown', 400, 300));
    element.dispatch(at('pointermove', 420, 300));
    element.dispatch(at('pointerup', 420, 300));
    expect(cursors).toEqual(['grab', 'grabbing', 'grab']);
    expect(element.style.touchAction).toBe('none');
  });

  it('listeners are removed on dispose: events after it move nothing', () => {
    const { camera, element, controls } = rig();
    controls.dispose();
    const before = camera.position.clone();
    element.dispatch(at('pointerdown', 400, 300));
    element.dispatch(at('pointermove', 500, 300));
    controls.update();
    expect(camera.position.equals(before)).toBe(true);
  });
});
