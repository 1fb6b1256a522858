// The worker side of the sampler protocol, shared by the browser Worker and
// the Node worker thread: one core, one character, one sampler per worker.
import { Scene, TARGET_DOF, type Core, type Sampler } from '../engine/core';
import type { FromWorker, ToWorker } from './protocol';

export function createSamplerHost(
  loadCore: () => Promise<Core>,
  post: (msg: FromWorker, transfer: ArrayBuffer[]) => void,
): (msg: ToWorker) => Promise<void> {
  let sampler: Sampler | null = null;
  let core: Core | null = null;
  // the frame the sampler holds (-1: none) and what setting it up cost: an
  // error, to fail each of its ranges with, and seconds, added to the next result
  let frameId = -1;
  let frameError: string | null = null;
  let frameSeconds = 0;
  return async (msg) => {
    try {
      if (msg.type === 'init') {
        core ??= await loadCore();
        sampler?.free();
        const scene = msg.scene ? Scene.create(core, msg.scene) : undefined;
        const ch = core.buildCharacter(msg.joints ?? undefined, msg.options, scene);
        scene?.free();
        sampler = ch.sampler(msg.maxStarts, msg.maxKeep);
        ch.free();
        sampler.setWeights(msg.weights);
        post({ type: 'ready', version: core.version(), recordSize: sampler.recordSize, stateSize: sampler.stateSize }, []);
        return;
      }
      if (!sampler) throw new Error(`sampler worker: ${msg.type} before init`);
      const t0 = performance.now();
      if (msg.type === 'frame') {
        frameId = msg.frameId;
        frameError = null;
        try {
          sampler.setReference(msg.qposPrev, msg.qpos, msg.qvel, msg.stepQuats, msg.planted);
          sampler.setStarts(msg.starts, msg.states, msg.mean, msg.std);
        } catch (e) {
          frameError = e instanceof Error ? e.message : String(e);
        }
        frameSeconds = (performance.now() - t0) / 1000;
        return;
      }
      if (msg.type === 'range') {
        if (msg.frameId !== frameId) throw new Error(`sampler worker: a batch of frame ${msg.frameId}, which it was not sent`);
        if (frameError !== null) throw new Error(frameError);
        const { costs, records } = sampler.run(msg.seed, msg.frame, msg.first, msg.count, msg.keep);
        const seconds = frameSeconds + (performance.now() - t0) / 1000;
        frameSeconds = 0;
        post({ type: 'result', id: msg.id, costs, records, seconds }, [costs.buffer as ArrayBuffer, records.buffer as ArrayBuffer]);
        return;
      }
      // CMA-ES sets its own reference and start state: the frame is gone
      frameId = -1;
      sampler.setReference(msg.qposPrev, msg.qpos, msg.qvel, msg.stepQuats, msg.planted);
      // the distribution of setStarts is not used by CMA-ES (it starts at mean 0, sigma0)
      sampler.setStarts(1, msg.state, new Float64Array(TARGET_DOF), new Float64Array(TARGET_DOF));
      const r = sampler.optimize(0, msg.seed, msg.frame, msg.generations, msg.population, msg.sigma0);
      const seconds = (performance.now() - t0) / 1000;
      post({ type: 'optimized', id: msg.id, ...r, seconds }, [r.mean.buffer as ArrayBuffer, r.std.buffer as ArrayBuffer, r.record.buffer as ArrayBuffer]);
    } catch (e) {
      // a frame message has no id: its error fails its ranges (frameError)
      if (msg.type !== 'frame') post({ type: 'error', id: msg.type === 'init' ? null : msg.id, message: e instanceof Error ? e.message : String(e) }, []);
    }
  };
}
