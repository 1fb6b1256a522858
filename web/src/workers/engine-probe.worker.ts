// Placeholder worker for the start page: loads the core, steps MuJoCo's
// humanoid in slices and reports the step rate. Messages out:
//   { type: 'ready', version, model }   { type: 'rate', stepsPerSecond, time }
//   { type: 'error', message }
import humanoidXml from '@mujoco-models/humanoid/humanoid.xml?raw';

import { loadCoreBrowser } from '../engine/load-browser';

const SLICE_STEPS = 500;

async function run(): Promise<void> {
  const core = await loadCoreBrowser();
  const sim = core.loadXml(humanoidXml);
  postMessage({ type: 'ready', version: core.version(), model: `humanoid.xml (nq ${sim.dims.nq}, nv ${sim.dims.nv})` });
  let steps = 0;
  let t0 = performance.now();
  const slice = (): void => {
    try {
      sim.step(SLICE_STEPS);
    } catch {
      sim.reset(); // humanoid falls and may go unstable: start again
    }
    if (sim.getState()[0] > 5) sim.reset();
    steps += SLICE_STEPS;
    const now = performance.now();
    if (now - t0 >= 500) {
      postMessage({ type: 'rate', stepsPerSecond: (steps * 1000) / (now - t0), time: sim.getState()[0] });
      steps = 0;
      t0 = now;
    }
    setTimeout(slice, 0);
  };
  slice();
}

run().catch((e: unknown) => postMessage({ type: 'error', message: e instanceof Error ? e.message : String(e) }));
