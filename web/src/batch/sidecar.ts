// The record a batch keeps next to each output (`NAME.meta.json`), atomic
// writes, and the rule that decides whether an item is complete:
//   output and sidecar both present, the sidecar says 'tracked', its input
//   sha256 and its key (tracker settings + engine, compared as ./job-key.ts
//   says) equal this run's, and the output's sha256 equals the one the
//   sidecar recorded.
// Everything a batch writes goes to `NAME.tmp-HOST-PID` first and is renamed
// when complete (atomic on one file system), so a killed process never
// leaves a partial file under a final name.
import { closeSync, existsSync, fsyncSync, openSync, readdirSync, readFileSync, renameSync, unlinkSync, writeSync } from 'node:fs';
import { hostname } from 'node:os';
import { join } from 'node:path';

import { canonicalJson, keyDifferences, wasmSha256, type EngineKey } from './job-key';
import { sha256Hex } from './manifest';
import type { MotionFigures } from '../tracking/summary';

export const SIDECAR_FORMAT = 'mocon-batch/1';
export const OUTPUT_SUFFIX = '.npz';
export const SIDECAR_SUFFIX = '.meta.json';

// the batch's importers (cli/, report) take the key rules through this module
export { canonicalJson, wasmSha256 };

/** What the result depends on besides the input bytes. */
export interface RunKey {
  /** the tracker's settings, the cost weights and the sampling distribution */
  settings: Record<string, unknown>;
  /** the engine (job-key.ts) and the prior (null: none) */
  engine: EngineKey & { prior: string | null };
}

export interface ItemMetrics {
  mpjpeMm: number;
  paMpjpeMm: number;
  globalMpjpeMm: number;
  accelErrorMmPerFrame2: number | null;
  /** mean joint-angle error of the body joints (degrees) */
  jointAngleDeg: number | null;
  /** the one success rule (web/src/metrics/success.ts), as the sidecar's `success` */
  runSuccess: boolean;
  output: MotionMetrics;
  input: MotionMetrics;
}

/** one motion's plausibility figures, as `mocon track` prints them */
export type MotionMetrics = MotionFigures;

export interface Sidecar extends RunKey {
  format: typeof SIDECAR_FORMAT;
  /** the item: path relative to the manifest's root */
  input: string;
  inputSha256: string;
  /** 'tracked': an output exists (success may still be false); 'error': no output, see error */
  status: 'tracked' | 'error';
  error: string | null;
  /** file name of the output in the batch directory (null on error) */
  output: string | null;
  outputSha256: string | null;
  /** the tracker tracked every frame (no failed frame) */
  success: boolean;
  resultHash: string | null;
  referenceHash: string | null;
  frames: number;
  failedFrames: number[];
  /** tracker time; wallSeconds covers reading, pool start, metrics and writing too */
  seconds: number;
  wallSeconds: number;
  /** CPU time of the whole process (all threads) over the item: frames per CPU-second is the per-core figure */
  cpuSeconds: number;
  samplesEvaluated: number;
  retries: number;
  workers: number;
  metrics: ItemMetrics | null;
  metricsError: string | null;
  shard: string;
  host: string;
  pid: number;
  startedAt: string;
  finishedAt: string;
}

// --- atomic files ------------------------------------------------------------------

const host = hostname().replace(/[^A-Za-z0-9_.-]/g, '_');
const TMP = /\.tmp-(.+)-(\d+)$/;

/** `NAME.tmp-HOST-PID`: the host too, since in containers every process may be pid 1. */
export const tmpName = (path: string): string => `${path}.tmp-${host}-${process.pid}`;

/** Writes to a temporary name, flushes it to disk, renames it into place. */
export function writeFileAtomic(path: string, data: Uint8Array | string): void {
  const tmp = tmpName(path);
  const fd = openSync(tmp, 'w');
  try {
    const bytes = typeof data === 'string' ? Buffer.from(data) : data;
    let off = 0;
    while (off < bytes.length) off += writeSync(fd, bytes, off, bytes.length - off);
    fsyncSync(fd);
  } finally {
    closeSync(fd);
  }
  renameSync(tmp, path);
}

function alive(pid: number): boolean {
  try {
    process.kill(pid, 0);
    return true;
  } catch (e) {
    return (e as NodeJS.ErrnoException).code === 'EPERM';
  }
}

/**
 * Removes temporary files this host's dead processes left in dir (a killed
 * run). Other hosts' files are left alone: their process may still run.
 */
export function removeStaleTemporaries(dir: string): string[] {
  const removed: string[] = [];
  for (const f of readdirSync(dir)) {
    const m = TMP.exec(f);
    if (!m || m[1] !== host || Number(m[2]) === process.pid || alive(Number(m[2]))) continue;
    try {
      unlinkSync(join(dir, f));
      removed.push(f);
    } catch (e) {
      if ((e as NodeJS.ErrnoException).code !== 'ENOENT') throw e;
    }
  }
  return removed;
}

export const isTemporary = (file: string): boolean => TMP.test(file);

// --- completeness --------------------------------------------------------------------

/** A sidecar's JSON, checked enough to trust its fields; throws naming file and field. */
export function parseSidecar(text: string, file: string): Sidecar {
  let v: unknown;
  try {
    v = JSON.parse(text);
  } catch (e) {
    throw new Error(`${file}: not valid JSON (${(e as Error).message})`);
  }
  const o = v as Record<string, unknown>;
  if (o === null || typeof o !== 'object' || Array.isArray(o)) throw new Error(`${file}: expected a JSON object`);
  if (o.format !== SIDECAR_FORMAT) throw new Error(`${file}: format: expected '${SIDECAR_FORMAT}', got ${JSON.stringify(o.format)}`);
  const want: [string, string][] = [
    ['input', 'string'], ['inputSha256', 'string'], ['status', 'string'], ['success', 'boolean'], ['frames', 'number'],
    ['seconds', 'number'], ['wallSeconds', 'number'], ['cpuSeconds', 'number'], ['samplesEvaluated', 'number'], ['settings', 'object'], ['engine', 'object'],
  ];
  for (const [k, t] of want) {
    if (typeof o[k] !== t || o[k] === null) throw new Error(`${file}: ${k}: expected a ${t}, got ${JSON.stringify(o[k]) ?? 'nothing'}`);
  }
  if (o.status !== 'tracked' && o.status !== 'error') throw new Error(`${file}: status: expected 'tracked' or 'error', got ${JSON.stringify(o.status)}`);
  if (!Array.isArray(o.failedFrames)) throw new Error(`${file}: failedFrames: expected an array`);
  return o as unknown as Sidecar;
}

export function readSidecar(path: string): Sidecar | null {
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    if ((e as NodeJS.ErrnoException).code === 'ENOENT') return null;
    throw e;
  }
  return parseSidecar(text, path);
}

export type Completeness = { complete: true } | { complete: false; reason: string };

/** Whether an item in dir is complete for these input bytes and this key (see the header). */
export function completeness(dir: string, stem: string, inputSha256: string, key: RunKey): Completeness {
  const scPath = join(dir, stem + SIDECAR_SUFFIX);
  let sc: Sidecar | null;
  try {
    sc = readSidecar(scPath);
  } catch (e) {
    return { complete: false, reason: `unreadable sidecar (${(e as Error).message})` };
  }
  if (sc === null) return { complete: false, reason: existsSync(join(dir, stem + OUTPUT_SUFFIX)) ? 'sidecar missing' : 'new' };
  if (sc.status !== 'tracked') return { complete: false, reason: 'failed before' };
  if (sc.inputSha256 !== inputSha256) return { complete: false, reason: 'input changed' };
  const differ = keyDifferences(sc, key);
  if (differ.length > 0) return { complete: false, reason: `${differ[0]} changed` };
  let out: Buffer;
  try {
    out = readFileSync(join(dir, stem + OUTPUT_SUFFIX));
  } catch {
    return { complete: false, reason: 'output missing' };
  }
  if (sha256Hex(out) !== sc.outputSha256) return { complete: false, reason: 'output does not match its sidecar' };
  return { complete: true };
}
