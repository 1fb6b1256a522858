// Idle demo of the start page: builds the default physical character, keeps
// its PD targets at the rest pose and simulates it in real time, posting the
// body poses about 60 times a second and the step rate twice a second.
//
// The Table 1 gains of Neural MoCon (Huang et al., CVPR 2022, supplementary)
// cannot hold a static pose without feedback (the
// character topples after ~1.7 s; balance is the sampler's job), so this demo
// doubles them (gainScale 2: stands, ~3 mm drift) and restarts every 10 s of
// simulated time. The page says so.
import { loadCoreBrowser } from '../engine/load-browser';
import type { CharacterDescription, Sim } from '../engine/core';

const DEMO_GAIN_SCALE = 2;
/** simulated seconds between restarts */
const DEMO_RESET_PERIOD = 10;

const CONTROL_DT = 1 / 240; // one Sim.controlStep
const SLICE_MS = 1000 / 60;
const MAX_STEPS_PER_SLICE = 24; // 0.1 s: after a stall, skip ahead instead of catching up
const RATE_PERIOD_MS = 500;

export type DemoMessage =
  | { type: 'ready'; version: string; model: string; description: CharacterDescription; gainScale: number; resetPeriod: number }
  /** poses: nbody × (x, y, z, qw, qx, qy, qz), world, z-up; time: simulated seconds since the last restart */
  | { type: 'poses'; poses: Float64Array; time: number }
  /** stepsPerSecond: 1/240 s control steps per second of Worker compute (not wall time) */
  | { type: 'rate'; stepsPerSecond: number; realtime: number }
  | { type: 'error'; message: string; fatal: boolean };

const post = (msg: DemoMessage, transfer: Transferable[] = []): void => postMessage(msg, transfer);

async function run(): Promise<void> {
  const core = await loadCoreBrowser();
  const character = core.buildCharacter(undefined, { gainScale: DEMO_GAIN_SCALE });
  const d = character.description;
  const sim = character.simulate();
  const initial = sim.getState();
  post({
    type: 'ready',
    version: core.version(),
    model: `SMPL neutral character, ${d.total_mass} kg, ${sim.dims.nv} DoF`,
    description: d,
    gainScale: DEMO_GAIN_SCALE,
    resetPeriod: DEMO_RESET_PERIOD,
  });
  post({ type: 'poses', poses: sim.bodyPoses(), time: 0 });

  let owed = 0; // simulated seconds the wall clock is ahead of the simulation
  let last = performance.now();
  let rateStart = last;
  let rateSteps = 0;
  let rateBusy = 0;
  const slice = (): void => {
    const now = performance.now();
    owed += (now - last) / 1000;
    last = now;
    const n = Math.min(MAX_STEPS_PER_SLICE, Math.floor(owed / CONTROL_DT));
    owed = n === MAX_STEPS_PER_SLICE ? 0 : owed - n * CONTROL_DT;
    if (n > 0) {
      const t0 = performance.now();
      stepDemo(sim, n, initial);
      rateBusy += performance.now() - t0;
      rateSteps += n;
      const poses = sim.bodyPoses();
      post({ type: 'poses', poses, time: sim.getState()[0] }, [poses.buffer]);
    }
    if (now - rateStart >= RATE_PERIOD_MS && rateBusy > 0) {
      post({ type: 'rate', stepsPerSecond: (rateSteps * 1000) / rateBusy, realtime: (rateSteps * CONTROL_DT * 1000) / (now - rateStart) });
      rateStart = now;
      rateSteps = 0;
      rateBusy = 0;
    }
    setTimeout(slice, Math.max(0, SLICE_MS - (performance.now() - now)));
  };
  slice();
}

// n control steps at the rest targets; restart on schedule or if MuJoCo
// reports an instability (which the page shows: it should never happen here).
function stepDemo(sim: Sim, n: number, initial: Float64Array): void {
  try {
    sim.controlStep(n);
  } catch (e) {
    post({ type: 'error', fatal: false, message: `simulation restarted: ${e instanceof Error ? e.message : String(e)}` });
    sim.setState(initial);
    return;
  }
  if (sim.getState()[0] >= DEMO_RESET_PERIOD) sim.setState(initial);
}

run().catch((e: unknown) => post({ type: 'error', fatal: true, message: e instanceof Error ? e.message : String(e) }));
