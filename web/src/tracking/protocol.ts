// Messages between the tracker and its sampler workers (Web Workers in the
// browser, worker_threads in Node). The pool's callers hand it whole
// requests (RunMessage, OptimizeMessage); on the wire a frame's reference and
// start states go to each worker once (FrameMessage), and its batches of
// samples follow as small RangeMessages naming that frame. The pool keeps the
// frame until its batches are done, so a replaced worker is sent it again and
// can take over any batch.
import type { CharacterOptions, CostWeights } from '../engine/core';

export interface InitMessage {
  type: 'init';
  /** 72 SMPL joints, or null for the built-in neutral skeleton */
  joints: number[] | null;
  options: CharacterOptions;
  maxStarts: number;
  maxKeep: number;
  weights: CostWeights;
  /** flat scene description (mc_scene_create, docs/scenes.md); absent or null: the flat ground */
  scene?: number[] | null;
}

/** What every request on one frame carries: the reference of frame t → t + 1. */
export interface FrameRequest {
  id: number;
  seed: number;
  frame: number;
  qposPrev: Float64Array;
  qpos: Float64Array;
  qvel: Float64Array;
  stepQuats: Float64Array;
  /** whether the reference has the left and the right foot planted at the frame to reach (contacts.ts; the stance term) */
  planted: readonly [number, number];
}

export interface RunMessage extends FrameRequest {
  type: 'run';
  starts: number;
  states: Float64Array;
  mean: Float64Array;
  std: Float64Array;
  first: number;
  count: number;
  keep: number;
}

/** What a worker samples from: the frame's reference and start states (a RunMessage without its range). */
export interface FrameMessage {
  type: 'frame';
  /** the pool's number for this frame, named by its ranges */
  frameId: number;
  qposPrev: Float64Array;
  qpos: Float64Array;
  qvel: Float64Array;
  stepQuats: Float64Array;
  planted: readonly [number, number];
  starts: number;
  states: Float64Array;
  mean: Float64Array;
  std: Float64Array;
}

/** A batch of the frame the worker was last sent: sample ids [first, first + count). */
export interface RangeMessage {
  type: 'range';
  id: number;
  frameId: number;
  seed: number;
  frame: number;
  first: number;
  count: number;
  keep: number;
}

/** CMA-ES (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.2) from one start state on one frame: Sampler.optimize. */
export interface OptimizeMessage extends FrameRequest {
  type: 'optimize';
  /** one start state */
  state: Float64Array;
  generations: number;
  population: number;
  sigma0: number;
}

/** What goes over the wire; an optimize message replaces the worker's frame. */
export type ToWorker = InitMessage | FrameMessage | RangeMessage | OptimizeMessage;

export type FromWorker =
  | { type: 'ready'; version: string; recordSize: number; stateSize: number }
  | { type: 'result'; id: number; costs: Float64Array; records: Float64Array; seconds: number }
  | { type: 'optimized'; id: number; mean: Float64Array; std: Float64Array; record: Float64Array; evaluations: number; seconds: number }
  | { type: 'error'; id: number | null; message: string };
