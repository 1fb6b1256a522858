// Messages between the tracker and its sampler workers (Web Workers in the
// browser, worker_threads in Node). Workers hold no per-frame state: every
// run message carries the reference and the start states, so a replaced
// worker can take over any batch.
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

/** CMA-ES (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.2) from one start state on one frame: Sampler.optimize. */
export interface OptimizeMessage extends FrameRequest {
  type: 'optimize';
  /** one start state */
  state: Float64Array;
  generations: number;
  population: number;
  sigma0: number;
}

export type ToWorker = InitMessage | RunMessage | OptimizeMessage;

export type FromWorker =
  | { type: 'ready'; version: string; recordSize: number; stateSize: number }
  | { type: 'result'; id: number; costs: Float64Array; records: Float64Array; seconds: number }
  | { type: 'optimized'; id: number; mean: Float64Array; std: Float64Array; record: Float64Array; evaluations: number; seconds: number }
  | { type: 'error'; id: number | null; message: string };
