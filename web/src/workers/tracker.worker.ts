// Tracker worker: everything heavy the page needs, off the main thread.
//  - load:   parse a dropped motion (or the demo), map it to the character,
//            pose the character for every reference frame (the ghost)
//  - track:  one tracking session with its own pool of sampler workers
//            (nested Web Workers); per frame the body poses of the best saved
//            states (the candidates) and their costs; at the end the result,
//            its body poses, per-frame series and the metrics report
//  - export: the last result as .npz / .json / .bvh bytes
//  - scene:  a preset or a dropped terrain mesh → the scene load and track
//            then carry (scene-request.ts) and its triangles for the view
//  - model:  an SMPL-format body model + betas → the shape's joints (for
//            load and track), its character and its skinned mesh data
// In: TrackerRequest; out: TrackerMessage. Arrays travel as transferables.
import demoBvhUrl from '@motion-data/Boxing_Toes.bvh?url';

import { Scene, type CharacterDescription, type Core, type Sim } from '../engine/core';
import { loadCoreBrowser } from '../engine/load-browser';
import { globalMpjpePerFrame, type RunOutcome, type TrackingReport } from '../metrics/index';
import { demoMotion } from '../motion/demo';
import { fkAll } from '../motion/fk';
import { readMotion, type MotionFormat, type ReadOptions, type ReferenceMotion } from '../motion/index';
import { APP_NOISE_SEED, perturbMotion, type PerturbLevel } from '../motion/perturb';
import { motionNotes, plausibilityWarnings, readChoice } from '../motion/plausibility';
import { smoothIf, type SmoothMode } from '../motion/smooth';
import { readSmplModel, shapedVertices, skinWeights, smplJoints, type SmplModel } from '../motion/smpl-model';
import { evaluateTracking, inputBalance, firstFall, lowestPoints, referenceOnFloor } from '../tracking/evaluate';
import { encodeResult, physicalToReference } from '../tracking/export';
import { spawnBrowserWorker } from '../tracking/pool-browser';
import type { FloorRule, TrackingReference } from '../tracking/reference';
import { DEFAULT_MODE, underMode, type ModeName } from '../tracking/modes';
import { sceneReference, trackMotion } from '../tracking/session';
import type { SceneInput } from '../scene/index';
import { resolveScene, type SceneReply, type SceneSource } from './scene-request';
import { priorDistribution } from '../prior/distribution';
import { spawnPriorWorker } from '../prior/load-browser';
import { floatsHash, resultHash, type PhysicalMotion, type TrackSettings } from '../tracking/tracker';
import { costHistogram } from '../view/cost-scale';
import type { BodyMeshData } from '../view/skinned-body';

/**
 * read: how a file is read (BVH up axis, units, calibration frames); absent: the defaults.
 * noise: the demo with perturb's estimator-like noise of that level (motion/perturb.ts, seed APP_NOISE_SEED); absent: clean.
 */
export type MotionSource = { kind: 'demo'; noise?: PerturbLevel } | { kind: 'file'; name: string; bytes: Uint8Array; read?: ReadOptions };

/** What the app calls a source: the file's name, 'demo' or 'demo (noise 2)'. */
const sourceName = (s: MotionSource): string => (s.kind === 'file' ? s.name : s.noise ? `demo (noise ${s.noise})` : 'demo');

/** joints: 72 SMPL T-pose joints of a shape-specific character; null or absent for the default one */
export type TrackerRequest =
  /** scene: the scene the reference is lifted onto (and tracked in); null or absent: the flat ground */
  /** floor: where the reference stands (absent: the default rule), as the run will put it */
  /** smooth: whether the motion is cleaned first (motion/smooth.ts; absent: off), as the run will clean it */
  | { type: 'load'; id: number; source: MotionSource; joints?: number[] | null; scene?: SceneInput | null; floor?: FloorRule; smooth?: SmoothMode }
  /** candidates: how many of the lowest-cost saved states to pose and send per frame (default 0) */
  /** prior false: sample a Gaussian around the reference instead of the learned prior (the default, as in the CLI) */
  /** mode: the control mode (tracking/modes.ts; absent: the default), applied under `settings` as `mocon track --mode` does */
  | {
    type: 'track'; source: MotionSource; settings: Partial<TrackSettings>; workers: number; candidates?: number; joints?: number[] | null; prior?: boolean;
    scene?: SceneInput | null; refine?: boolean; mode?: ModeName; smooth?: SmoothMode;
  }
  /** bytes null: new betas for the model loaded last */
  | { type: 'model'; id: number; name: string; bytes: Uint8Array | null; betas: number[] }
  | { type: 'scene'; id: number; source: SceneSource }
  | { type: 'cancel' }
  | { type: 'export'; format: MotionFormat };

/** Per-frame series of a result, index = result frame. */
export interface ResultSeries {
  cost: Float64Array;
  /** pelvis height above the floor, m */
  rootHeight: Float64Array;
  /** frames × 3: contacts of the left foot, right foot, other bodies */
  contacts: Float64Array;
  /** global MPJPE against the reference, mm */
  jointError: Float64Array;
  /** height of the lowest body point above the floor, mm (negative: below it), of the input and of the output */
  lowestInput: Float64Array;
  lowestOutput: Float64Array;
  /** distance of the input's needed centre of pressure from the support, m (Infinity: no support; NaN: a hop) */
  balanceInput: Float64Array;
}

export type TrackerMessage =
  | {
    type: 'loaded'; id: number; name: string; sourceFps: number; sourceFrames: number;
    /** 30 Hz reference frames */
    frames: number; nbody: number; description: CharacterDescription;
    /** frames × nbody × 7 body poses of the character posed at the reference (world, z-up) */
    poses: Float64Array; referenceHash: string;
    /** how the file was read (motionNotes) and what looks wrong with it, each with its fix (plausibilityWarnings) */
    notes: string[]; warnings: string[];
    /** a BVH's reading as a link writes it (readChoice); null for other formats and the demo */
    read: ReturnType<typeof readChoice>;
  }
  | { type: 'load-error'; id: number; message: string }
  | { type: 'progress'; done: number; total: number; framesPerSecond: number; etaSeconds: number; bestCost: number; retries: number; samplesPerSecond: number }
  /**
   * The frame just tracked. frame: the reference frame its rollouts reached;
   * samples: rollouts evaluated, their costs as a histogram (cost-scale.ts)
   * and the count of unstable ones; saved: the K states kept, of which the
   * `count` lowest-cost ones are sent as body poses (count × nbody × 7) with
   * their costs, best first.
   */
  | {
    type: 'candidates'; frame: number; samples: number; histogram: Uint32Array; unstable: number;
    saved: number; count: number; poses: Float64Array; costs: Float64Array;
  }
  | {
    type: 'done'; hash: string; referenceHash: string; success: boolean; cancelled: boolean; frames: number; failedFrames: number[];
    /** the one success rule's verdict on the run (web/src/metrics/success.ts) */
    outcome: RunOutcome | null;
    /** first result frame whose pelvis fell below the reference's by the fall drop (firstFall); null: it did not fall */
    fellAt: number | null;
    seconds: number; samplesPerSecond: number; qpos: Float64Array; nq: number;
    /** first reference frame of the result */
    first: number;
    /** frames × nbody × 7 body poses of the result */
    poses: Float64Array;
    /** when the run refined its reference first: the refined reference posed (frames × nbody × 7, the new ghost); else null */
    referencePoses: Float64Array | null;
    series: ResultSeries;
    /** null when the result is too short to measure */
    report: TrackingReport | null;
  }
  | { type: 'file'; format: MotionFormat; name: string; bytes: Uint8Array }
  | {
    type: 'model-loaded'; id: number; name: string; betas: number[]; numBetas: number; vertices: number;
    /** the shape's 24 SMPL T-pose joints (72), what load and track take */
    joints: Float64Array;
    description: CharacterDescription;
    /** null when the file has no weights and triangles (a shape, no mesh) */
    mesh: BodyMeshData | null;
  }
  | { type: 'model-error'; id: number; message: string }
  | SceneReply
  | { type: 'error'; message: string };

let abort: AbortController | null = null;
let corePromise: Promise<Core> | null = null;
let last: { result: PhysicalMotion; reference: TrackingReference; name: string; scene: SceneInput | null } | null = null;
let bodyModel: SmplModel | null = null;
const post = (m: TrackerMessage, transfer: Transferable[] = []): void => postMessage(m, { transfer });
const message = (e: unknown): string => (e instanceof Error ? e.message : String(e));

function core(): Promise<Core> {
  corePromise ??= loadCoreBrowser();
  return corePromise;
}

async function readSource(source: MotionSource): Promise<ReferenceMotion> {
  if (source.kind === 'file') return readMotion(source.bytes, source.name, source.read);
  const res = await fetch(demoBvhUrl);
  if (!res.ok) throw new Error(`cannot fetch the demo motion: HTTP ${res.status}`);
  const demo = demoMotion(await res.text());
  return source.noise ? perturbMotion(demo, { level: source.noise, seed: APP_NOISE_SEED }).motion : demo;
}

/** The motion a source gives the tracker: read, then cleaned as `smooth` says (mocon track --smooth). */
async function loadSource(source: MotionSource, smooth: SmoothMode = 'off'): Promise<ReferenceMotion> {
  return smoothIf(await readSource(source), smooth);
}

/** Body poses (frames × nbody × 7) of a qpos sequence. */
function posesOf(sim: Sim, qpos: Float64Array, nq: number, frames: number): Float64Array {
  const state = new Float64Array(sim.dims.state);
  const nb = 7 * sim.dims.nbody;
  const out = new Float64Array(frames * nb);
  for (let f = 0; f < frames; f++) {
    state.set(qpos.subarray(f * nq, (f + 1) * nq), 1);
    sim.setState(state);
    out.set(sim.bodyPoses(), f * nb);
  }
  return out;
}

async function load(id: number, source: MotionSource, joints: number[] | null | undefined, sceneInput: SceneInput | null, floor?: FloorRule, smooth?: SmoothMode): Promise<void> {
  const c = await core();
  const motion = await loadSource(source, smooth);
  const character = c.buildCharacter(joints ?? undefined);
  const scene = sceneInput ? Scene.create(c, sceneInput.description) : undefined;
  try {
    const sim = character.simulate();
    try {
      // the ghost stands where the tracker will start: lifted onto the scene as trackMotion lifts it
      const ref = sceneReference(c, motion, character, sim, scene, floor);
      const poses = posesOf(sim, ref.qpos, ref.nq, ref.frames);
      post({
        type: 'loaded', id, name: sourceName(source),
        sourceFps: motion.meta.sourceFps, sourceFrames: motion.meta.sourceFrames,
        frames: ref.frames, nbody: sim.dims.nbody, description: character.description, poses,
        referenceHash: await floatsHash(ref.qpos), notes: motionNotes(motion), warnings: plausibilityWarnings(motion),
        read: source.kind === 'file' ? readChoice(motion) : null,
      }, [poses.buffer]);
    } finally {
      sim.free();
    }
  } finally {
    scene?.free();
    character.free();
  }
}

async function run(msg: Extract<TrackerRequest, { type: 'track' }>): Promise<void> {
  abort = new AbortController();
  last = null;
  const c = await core();
  const motion = await loadSource(msg.source, msg.smooth);
  const run = underMode(msg.mode ?? DEFAULT_MODE, msg.settings);
  const character = c.buildCharacter(msg.joints ?? undefined, run.options);
  const sim = character.simulate();
  const prior = msg.prior === false ? null : spawnPriorWorker();
  try {
    const wanted = Math.max(0, Math.floor(msg.candidates ?? 0));
    const S = sim.dims.state;
    const { result, reference, refinement } = await trackMotion(c, motion, spawnBrowserWorker, msg.workers, run.settings, {
      signal: abort.signal,
      options: run.options,
      weights: run.weights,
      refine: msg.refine,
      joints: msg.joints,
      scene: msg.scene,
      distribution: prior ? priorDistribution(prior.run) : undefined,
      onProgress: (p) => {
        post({
          type: 'progress', done: p.done, total: p.total, framesPerSecond: p.framesPerSecond, etaSeconds: p.etaSeconds,
          bestCost: p.bestCost, retries: p.retries, samplesPerSecond: p.samplesPerSecond,
        });
        if (wanted === 0) return;
        const saved = Math.floor(p.elites.length / S);
        const count = Math.min(wanted, saved);
        const nb = 7 * sim.dims.nbody;
        const poses = new Float64Array(count * nb);
        for (let i = 0; i < count; i++) {
          sim.setState(p.elites.subarray(i * S, (i + 1) * S));
          poses.set(sim.bodyPoses(), i * nb);
        }
        // The saved states are the K lowest costs of the frame, best first.
        const costs = Float64Array.from(p.costs).sort().slice(0, count);
        const { bins: histogram, unstable } = costHistogram(p.costs);
        post({ type: 'candidates', frame: p.frame, samples: p.costs.length, histogram, unstable, saved, count, poses, costs },
          [poses.buffer, costs.buffer, histogram.buffer]);
      },
    });
    const hash = await resultHash(result);
    const referenceHash = await floatsHash(reference.qpos);
    const poses = posesOf(sim, result.qpos, result.nq, result.frames);
    const nb = 7 * sim.dims.nbody;
    const pelvis = Math.max(0, reference.description.bodies.findIndex((b) => b.parent === 0));
    const rootHeight = new Float64Array(result.frames);
    for (let f = 0; f < result.frames; f++) rootHeight[f] = poses[f * nb + 7 * pelvis + 2];
    const out = physicalToReference(result, reference);
    const input = referenceOnFloor(reference, result.first, result.frames);
    const jointError = globalMpjpePerFrame(
      { fps: out.fps, frames: out.frames, joints: fkAll(out) },
      { fps: input.fps, frames: input.frames, joints: fkAll(input) },
    ).map((m) => m * 1000);
    const lowest = lowestPoints(result, reference, sim);
    const balance = inputBalance(result, reference, sim);
    let report: TrackingReport | null = null;
    if (result.frames >= 3) report = evaluateTracking(result, reference, sim, lowest, balance);
    // (the export's file name: demo, demo-noise2, or the file's name without its extension)
    last = { result, reference, name: msg.source.kind === 'demo' ? (msg.source.noise ? `demo-noise${msg.source.noise}` : 'demo') : msg.source.name.replace(/\.[^.]+$/, ''), scene: msg.scene ?? null };
    const s = result.stats;
    const mm = (a: Float64Array): Float64Array => a.map((x) => x * 1000);
    const series: ResultSeries = {
      cost: result.cost.slice(), rootHeight, contacts: result.contacts.slice(), jointError,
      lowestInput: mm(lowest.reference), lowestOutput: mm(lowest.output),
      balanceInput: balance,
    };
    const qpos = result.qpos.slice(); // the worker keeps its own for export
    const referencePoses = refinement ? posesOf(sim, reference.qpos, reference.nq, reference.frames) : null;
    post({
      type: 'done', hash, referenceHash, success: result.success, outcome: result.outcome, cancelled: result.cancelled, frames: result.frames,
      failedFrames: result.failedFrames, fellAt: firstFall(result, reference), seconds: s.seconds, samplesPerSecond: s.samplesEvaluated / s.seconds,
      qpos, nq: result.nq, first: result.first, poses, referencePoses, series, report,
    }, [qpos.buffer, poses.buffer, ...(referencePoses ? [referencePoses.buffer] : []), series.cost.buffer, series.rootHeight.buffer, series.contacts.buffer, series.jointError.buffer,
      series.lowestInput.buffer, series.lowestOutput.buffer]);
  } finally {
    abort = null;
    prior?.close();
    sim.free();
    character.free();
  }
}

async function loadModel(msg: Extract<TrackerRequest, { type: 'model' }>): Promise<void> {
  const c = await core();
  const model = msg.bytes ? readSmplModel(msg.bytes, msg.name) : bodyModel;
  if (model === null) throw new Error('body model: no model file is loaded; drop one first');
  const joints = smplJoints(model, msg.betas);
  // Building it checks the skeleton (degenerate bones, not metres) with the core's own message.
  const character = c.buildCharacter(joints);
  try {
    let mesh: BodyMeshData | null = null;
    if (model.mesh) {
      const bound = new Set(character.description.bodies.map((b) => b.smpl).filter((s) => s >= 0));
      const skin = skinWeights(model, bound);
      mesh = {
        positions: Float32Array.from(shapedVertices(model, msg.betas)), faces: model.mesh.faces.slice(),
        skinJoints: skin.joints, skinWeights: skin.weights, joints,
      };
    }
    bodyModel = model; // only a model that worked replaces the previous one
    post({
      type: 'model-loaded', id: msg.id, name: model.file, betas: msg.betas, numBetas: model.numBetas, vertices: model.vertices,
      joints, description: character.description, mesh,
    }, mesh ? [mesh.positions.buffer, mesh.faces.buffer, mesh.skinJoints.buffer, mesh.skinWeights.buffer] : []);
  } finally {
    character.free();
  }
}

function exportResult(format: MotionFormat): void {
  if (last === null) throw new Error('export: there is no tracking result yet; press Track first');
  const { result, reference, name, scene } = last;
  const bytes = encodeResult(result, reference, format, scene);
  post({ type: 'file', format, name: `${name}-physical.${format}`, bytes }, [bytes.buffer]);
}

self.onmessage = async (ev: MessageEvent<TrackerRequest>) => {
  const msg = ev.data;
  switch (msg.type) {
    case 'cancel':
      abort?.abort();
      return;
    case 'load':
      try {
        await load(msg.id, msg.source, msg.joints, msg.scene ?? null, msg.floor, msg.smooth);
      } catch (e) {
        post({ type: 'load-error', id: msg.id, message: message(e) });
      }
      return;
    case 'track':
      try {
        await run(msg);
      } catch (e) {
        post({ type: 'error', message: message(e) });
      }
      return;
    case 'model':
      try {
        await loadModel(msg);
      } catch (e) {
        post({ type: 'model-error', id: msg.id, message: message(e) });
      }
      return;
    case 'scene':
      try {
        const r = resolveScene(await core(), msg.source);
        post({ type: 'scene-loaded', id: msg.id, ...r }, r.drawing ? [r.drawing.vertices.buffer, r.drawing.triangles.buffer] : []);
      } catch (e) {
        post({ type: 'scene-error', id: msg.id, message: message(e) });
      }
      return;
    case 'export':
      try {
        exportResult(msg.format);
      } catch (e) {
        post({ type: 'error', message: message(e) });
      }
  }
};
