// `mocon batch MANIFEST --out DIR [--shard i/n] [track options]`: tracks
// every input of a manifest (or of shard i of n) with the same engine and
// settings as `mocon track`. Idempotent and crash-safe: each output is
// renamed into place when complete, with a sidecar that says what it was
// made from (web/src/batch/sidecar.ts); a rerun skips what is complete; a
// bad input is recorded as failed and the batch goes on. No scheduler: n
// processes (or the pods of a Kubernetes Indexed Job) each take one shard.
import { mkdirSync, readFileSync, unlinkSync } from 'node:fs';
import { hostname } from 'node:os';
import { basename, join, resolve } from 'node:path';

import type { Command } from 'commander';

import { inShard, parseShard, readManifest, sha256Hex, outputStem, type ManifestEntry, type Shard } from '../batch/manifest';
import {
  completeness, OUTPUT_SUFFIX, removeStaleTemporaries, SIDECAR_FORMAT, SIDECAR_SUFFIX, wasmSha256, writeFileAtomic,
  type ItemMetrics, type RunKey, type Sidecar,
} from '../batch/sidecar';
import type { Core, Sim } from '../engine/core';
import type { ModeControl } from '../tracking/modes';
import { loadCoreNode, wasmPath } from '../engine/load-node';
import { evaluateTracking } from '../tracking/evaluate';
import { motionFigures, verdictText } from '../tracking/summary';
import { floatsHash, resultHash, type TrackSettings } from '../tracking/tracker';
import { encodeResult } from '../tracking/export';
import { PRESET_NAMES, sceneFromArg, sceneSummary, type SceneInput } from '../scene/index';
import { trackerOptions, trackSettings, trackWithProgress } from './track';
import { runKey } from '../batch/run-key';
import { readKey, readOptions, readReport, smoothMode, trackInput, type MotionCliOptions } from './motion-options';

export interface BatchOptions extends MotionCliOptions {
  out: string; shard?: string; samples: string; saved?: string; seed: string; workers?: string; frames?: string; mode?: string;
  quiet?: boolean; list?: boolean;
  /** --scene: one scene for every input (docs/scenes.md); absent: the flat ground */
  scene?: string;
  /** --refine: refine each input's tracked frames kinematically first (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.5), as `mocon track --refine` */
  refine?: boolean;
}

export interface BatchSummary {
  shard: Shard;
  items: number;
  tracked: number;
  skipped: number;
  failed: number;
  /** set when a signal stopped the batch before its end */
  stopped: NodeJS.Signals | null;
}

/**
 * The sampler workers load the wasm file when each clip's pool starts: if it
 * was rebuilt since the batch began, the results are not the engine the
 * sidecars name, so the batch stops (nothing of the clip is written).
 */
function checkEngine(key: RunKey): void {
  if (wasmSha256() !== key.engine.wasmSha256) {
    throw new Error(`${wasmPath()} changed while the batch ran (rebuilt?): stopping; rerun to redo the rest with the new engine`);
  }
}



const message = (e: unknown): string => (e instanceof Error ? e.message : String(e));

export async function runBatch(manifestArg: string, o: BatchOptions, log: (s: string) => void = (s) => process.stderr.write(s + '\n')): Promise<BatchSummary> {
  const shard = parseShard(o.shard);
  const { settings, mode, control, workers } = trackSettings(o, 1);
  // a bad --bvh-up, --units or --smooth stops the batch before anything is written
  readOptions(o);
  smoothMode(o);
  const manifest = readManifest(manifestArg);
  const mine = inShard(manifest.entries, shard);
  const shardName = `${shard.index}/${shard.count}`;
  const dir = resolve(o.out);
  const core = await loadCoreNode();
  // before the output directory is made: a bad scene stops the batch with nothing written
  const scene = o.scene === undefined ? null : await sceneFromArg(core, o.scene, (p) => readFileSync(p));
  mkdirSync(dir, { recursive: true });

  // the mode's gains are in the character's MJCF, so its sha256 in the key covers them
  const character = core.buildCharacter(undefined, control.options);
  const sim = character.simulate();
  const key = await runKey(core, settings, character.mjcf, scene, o.refine === true, control.weights, control.options);
  // how the inputs are read (the BVH rules changed: up axis from the motion, T-pose frames trimmed)
  key.settings.read = readKey(o);
  const summary: BatchSummary = { shard, items: mine.length, tracked: 0, skipped: 0, failed: 0, stopped: null };

  const removed = removeStaleTemporaries(dir);
  log(`batch ${manifest.source}: ${manifest.entries.length} inputs, shard ${shardName} has ${mine.length} | ${core.version()} | ` +
    `${settings.samples} samples, ${settings.saved} saved, seed ${settings.seed}, mode ${mode}, ${workers} worker${workers > 1 ? 's' : ''} | ` +
    `scene: ${sceneSummary(scene)}${o.refine ? ' | refined first' : ''} | out ${dir}` +
    (removed.length ? ` | removed ${removed.length} temporary file${removed.length > 1 ? 's' : ''} of killed runs` : ''));

  const abort = new AbortController();
  const onSignal = (sig: NodeJS.Signals): void => {
    if (summary.stopped) process.exit(sig === 'SIGTERM' ? 143 : 130);
    summary.stopped = sig;
    log(`\n${sig}: stopping; the clip in progress is dropped, nothing partial is written (again to quit at once)`);
    abort.abort();
  };
  process.on('SIGINT', onSignal);
  process.on('SIGTERM', onSignal);
  try {
    for (let k = 0; k < mine.length && !summary.stopped; k++) {
      const e = mine[k];
      const tag = `[${k + 1}/${mine.length}] ${e.rel}`;
      if (o.list) {
        const state = itemState(e, dir, key);
        log(`${tag}: ${state}`);
        continue;
      }
      const r = await runItem(e, dir, key, { core, sim, settings, control, workers, shard: shardName, quiet: o.quiet, signal: abort.signal, label: `${k + 1}/${mine.length}`, scene, refine: o.refine === true, read: o });
      if (r.kind === 'skipped') summary.skipped++;
      else if (r.kind === 'tracked') summary.tracked++;
      else if (r.kind === 'failed') summary.failed++;
      if (r.kind !== 'stopped') log(`${tag}: ${r.line}`);
    }
  } finally {
    process.removeListener('SIGINT', onSignal);
    process.removeListener('SIGTERM', onSignal);
    sim.free();
    character.free();
  }
  log(`shard ${shardName}: ${summary.tracked} tracked, ${summary.skipped} already complete, ${summary.failed} failed` +
    (summary.stopped ? `, stopped by ${summary.stopped} after ${summary.tracked + summary.skipped + summary.failed} of ${mine.length}` : '') +
    ` | report: npx mocon batch-report ${o.out}`);
  return summary;
}

function itemState(e: ManifestEntry, dir: string, key: RunKey): string {
  let bytes: Buffer;
  try {
    bytes = readFileSync(e.abs);
  } catch (err) {
    return `to do (cannot read: ${message(err)})`;
  }
  const c = completeness(dir, outputStem(e.rel), sha256Hex(bytes), key);
  return c.complete ? 'complete' : `to do (${c.reason})`;
}

interface ItemContext {
  core: Core; sim: Sim; settings: Partial<TrackSettings>; control: ModeControl; workers: number; shard: string;
  quiet?: boolean; signal: AbortSignal; label: string; scene: SceneInput | null; refine: boolean; read: MotionCliOptions;
}

type ItemResult = { kind: 'skipped' | 'tracked' | 'failed'; line: string } | { kind: 'stopped' };

async function runItem(e: ManifestEntry, dir: string, key: RunKey, c: ItemContext): Promise<ItemResult> {
  const t0 = performance.now();
  const cpu0 = process.cpuUsage();
  const cpuSeconds = (): number => {
    const c = process.cpuUsage(cpu0);
    return (c.user + c.system) / 1e6;
  };
  const startedAt = new Date().toISOString();
  const stem = outputStem(e.rel);
  const outPath = join(dir, stem + OUTPUT_SUFFIX);
  const scPath = join(dir, stem + SIDECAR_SUFFIX);
  const base = {
    format: SIDECAR_FORMAT, input: e.rel, ...key, shard: c.shard, host: hostname(), pid: process.pid, startedAt,
  } as const;
  const empty = {
    output: null, outputSha256: null, success: false, resultHash: null, referenceHash: null, frames: 0, failedFrames: [],
    seconds: 0, samplesEvaluated: 0, retries: 0, workers: c.workers, metrics: null, metricsError: null,
  };
  const fail = (inputSha256: string, err: unknown): ItemResult => {
    checkEngine(key);
    // No output may stand beside an error record (e.g. an input that became corrupt).
    unlinkIfPresent(outPath);
    const sc: Sidecar = { ...base, ...empty, inputSha256, status: 'error', error: message(err), wallSeconds: (performance.now() - t0) / 1000, cpuSeconds: cpuSeconds(), finishedAt: new Date().toISOString() };
    writeFileAtomic(scPath, sidecarJson(sc));
    return { kind: 'failed', line: `FAILED: ${sc.error}` };
  };

  let bytes: Buffer;
  try {
    bytes = readFileSync(e.abs);
  } catch (err) {
    return fail('', new Error(`cannot read ${e.abs}: ${message(err)}`));
  }
  const inputSha256 = sha256Hex(bytes);
  const state = completeness(dir, stem, inputSha256, key);
  if (state.complete) return { kind: 'skipped', line: 'complete, skipped' };
  // Drop the old record first: a crash below must not leave it beside a new output.
  unlinkIfPresent(scPath);

  let session;
  try {
    const motion = trackInput(bytes, basename(e.abs), c.read);
    const readLines = readReport(motion);
    if (readLines && !c.quiet) process.stderr.write(`${basename(e.abs)}: ${readLines.replace(/\n/g, `\n${basename(e.abs)}: `)}\n`);
    session = await trackWithProgress(c.core, motion, c.settings, c.workers, { quiet: c.quiet, signal: c.signal, label: c.label, scene: c.scene, refine: c.refine, control: c.control });
  } catch (err) {
    if (c.signal.aborted) return { kind: 'stopped' };
    return fail(inputSha256, err);
  }
  const { result, reference } = session;
  if (result.cancelled) return { kind: 'stopped' };

  checkEngine(key);
  const data = encodeResult(session.result, session.reference, 'npz', c.scene);
  writeFileAtomic(outPath, data);
  let metrics: ItemMetrics | null = null;
  let metricsError: string | null = null;
  try {
    // the plausibility metrics measure against the flat floor z = 0: in a scene they would be wrong
    if (c.scene) throw new Error(`not measured in a scene (${c.scene.name}): the plausibility metrics measure against the flat floor (docs/scenes.md)`);
    const r = evaluateTracking(result, reference, c.sim);
    metrics = {
      mpjpeMm: r.accuracy.mpjpeMm, paMpjpeMm: r.accuracy.paMpjpeMm, globalMpjpeMm: r.accuracy.globalMpjpeMm,
      accelErrorMmPerFrame2: r.accuracy.accelErrorMmPerFrame2, jointAngleDeg: r.accuracy.jointAngleDeg, runSuccess: r.run.success,
      output: motionFigures(r.output), input: motionFigures(r.reference),
    };
  } catch (err) {
    metricsError = message(err);
  }
  const s = result.stats;
  const sc: Sidecar = {
    ...base, inputSha256, status: 'tracked', error: null, output: basename(outPath), outputSha256: sha256Hex(data),
    success: result.success, resultHash: await resultHash(result), referenceHash: await floatsHash(reference.qpos),
    frames: result.frames, failedFrames: result.failedFrames, seconds: s.seconds, wallSeconds: (performance.now() - t0) / 1000,
    samplesEvaluated: s.samplesEvaluated, retries: s.retries, workers: s.workers, metrics, metricsError, cpuSeconds: cpuSeconds(),
    finishedAt: new Date().toISOString(),
  };
  writeFileAtomic(scPath, sidecarJson(sc));
  const why = state.reason === 'new' ? '' : ` (redone: ${state.reason})`;
  return {
    kind: 'tracked',
    line: `${verdictText(result)}: ${result.frames} frames, ` +
      `${s.seconds.toFixed(1)} s, ${(result.frames / s.seconds).toFixed(2)} frames/s` +
      (metrics ? `, MPJPE ${metrics.mpjpeMm.toFixed(1)} mm` : '') + ` | result hash ${sc.resultHash}${why}`,
  };
}

/** Indented JSON with arrays of numbers on one line: small, and readable in a terminal. */
export function sidecarJson(sc: Sidecar): string {
  return JSON.stringify(sc, null, 1).replace(/\[[\d\s,.eE+-]*\]/g, (a) => a.replace(/\s+/g, '')) + '\n';
}

function unlinkIfPresent(path: string): void {
  try {
    unlinkSync(path);
  } catch (e) {
    if ((e as NodeJS.ErrnoException).code !== 'ENOENT') throw e;
  }
}

export function registerBatch(program: Command): void {
  trackerOptions(program
    .command('batch')
    .description('track every motion of a manifest (or of one shard of it) into DIR; reruns skip what is complete')
    .argument('<manifest>', "a file listing inputs (one path or glob per line, relative to the file), or a glob such as 'data/**/*.bvh'")
    .requiredOption('--out <dir>', 'output directory: NAME.npz and NAME.meta.json per input')
    .option('--shard <i/n>', 'take shard i of n (by sha256 of the relative path); auto/n reads i from JOB_COMPLETION_INDEX'))
    .option('--workers <n>', 'worker threads per process (default 1: run one process per core, see docs/batch.md)')
    .option('--frames <A:B>', 'frame range at 30 Hz of every input, inclusive (default: all)')
    .option('--list', 'list the inputs of this shard and whether each is complete; track nothing')
    .option('--quiet', 'no progress bar')
    .option('--refine', 'refine each input\'s tracked frames kinematically before tracking (paper Sec. 1.5; docs/scenes.md)')
    .option('--scene <scene>', `one scene for every input: ${PRESET_NAMES.join(', ')} or a terrain mesh (.obj, .glb, .gltf); default the flat ground`)
    .action(async (manifest: string, o: BatchOptions) => {
      const s = await runBatch(manifest, o);
      if (s.stopped) process.exitCode = s.stopped === 'SIGTERM' ? 143 : 130;
    });
}
