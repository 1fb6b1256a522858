// Tracker worker: runs one tracking session off the main thread, with its own
// pool of sampler workers (nested Web Workers), and reports progress.
// In:  { type: 'track', source, settings, workers } | { type: 'cancel' }
// Out: TrackerMessage
import demoBvhUrl from '@motion-data/Boxing_Toes.bvh?url';

import { loadCoreBrowser } from '../engine/load-browser';
import { demoMotion } from '../motion/demo';
import { readMotion } from '../motion/index';
import { spawnBrowserWorker } from '../tracking/pool-browser';
import { trackMotion } from '../tracking/session';
import { floatsHash, resultHash, type TrackSettings } from '../tracking/tracker';

export type MotionSource = { kind: 'demo' } | { kind: 'file'; name: string; bytes: Uint8Array };

export type TrackerRequest =
  | { type: 'track'; source: MotionSource; settings: Partial<TrackSettings>; workers: number }
  | { type: 'cancel' };

export type TrackerMessage =
  | { type: 'progress'; done: number; total: number; framesPerSecond: number; etaSeconds: number; bestCost: number; retries: number; samplesPerSecond: number }
  | { type: 'done'; hash: string; referenceHash: string; success: boolean; cancelled: boolean; frames: number; failedFrames: number[]; seconds: number; samplesPerSecond: number; qpos: Float64Array; nq: number }
  | { type: 'error'; message: string };

let abort: AbortController | null = null;
const post = (m: TrackerMessage, transfer: Transferable[] = []): void => postMessage(m, { transfer });

async function loadSource(source: MotionSource) {
  if (source.kind === 'file') return readMotion(source.bytes, source.name);
  const res = await fetch(demoBvhUrl);
  if (!res.ok) throw new Error(`cannot fetch the demo motion: HTTP ${res.status}`);
  return demoMotion(await res.text());
}

self.onmessage = async (ev: MessageEvent<TrackerRequest>) => {
  const msg = ev.data;
  if (msg.type === 'cancel') {
    abort?.abort();
    return;
  }
  abort = new AbortController();
  try {
    const core = await loadCoreBrowser();
    const motion = await loadSource(msg.source);
    const { result, reference } = await trackMotion(core, motion, spawnBrowserWorker, msg.workers, msg.settings, {
      signal: abort.signal,
      onProgress: (p) => post({
        type: 'progress', done: p.done, total: p.total, framesPerSecond: p.framesPerSecond, etaSeconds: p.etaSeconds,
        bestCost: p.bestCost, retries: p.retries, samplesPerSecond: p.samplesPerSecond,
      }),
    });
    const hash = await resultHash(result);
    const referenceHash = await floatsHash(reference.qpos);
    const s = result.stats;
    post({
      type: 'done', hash, referenceHash, success: result.success, cancelled: result.cancelled, frames: result.frames,
      failedFrames: result.failedFrames, seconds: s.seconds, samplesPerSecond: s.samplesEvaluated / s.seconds,
      qpos: result.qpos, nq: result.nq,
    }, [result.qpos.buffer]);
  } catch (e) {
    post({ type: 'error', message: e instanceof Error ? e.message : String(e) });
  } finally {
    abort = null;
  }
};
