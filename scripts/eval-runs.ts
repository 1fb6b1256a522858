// The evaluation's run cache (`npm run eval -- --runs DIR`): every finished
// run is kept in DIR under the sha256 of everything its bits depend on, and a
// later evaluation whose run has the same key takes it from there instead of
// tracking it again. The paper's lift-leg protocol (Table 5) is 100 seeds per method,
// hours on a 2-core machine; with a run cache it can be stopped (Ctrl-C, a
// reboot, the end of a working day) and continued, and a report of the first
// k seeds is `--seeds k` over the same DIR.
//
// A run's bits depend on the engine (wasm, the character's MJCF), the
// tracker's TypeScript (selection, rollback, the prior's glue), the
// reference motion, the settings and the model: the key holds the batch's
// run key (the same rule `mocon batch` uses to skip complete items) plus the
// rest. Any change to web/src outside the front end (ui/, view/) is a new
// key: stale runs are redone, never reused. Keys are compared and hashed as
// every resumable job's are (web/src/batch/job-key.ts).
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';

import { differText, keyDifferences, keyHash } from '../web/src/batch/job-key';
import { writeFileAtomic } from '../web/src/batch/sidecar';
import { sha256Hex } from '../web/src/batch/manifest';
import type { RunKey } from '../web/src/batch/sidecar';
import type { CharacterOptions } from '../web/src/engine/core';
import type { ReferenceMotion } from '../web/src/motion/types';
import { specPathOf } from '../web/src/prior/load-node';
import type { MethodName } from '../web/src/tracking/methods';
import { RUN_FIELDS, type Run } from './eval-report';

export const RUN_FORMAT = 'mocon-eval-run/1';

/** A path as messages show it: relative to base when inside it, else absolute. */
export function shownPath(path: string, base: string): string {
  const rel = relative(base, path);
  return rel && !rel.startsWith('..') ? rel : path;
}

/** The --runs argument: a directory, or a path where one can be made. */
export function runsDirArg(v: string): string {
  if (v.trim() === '') throw new Error(`--runs: expected a directory, got ''`);
  const dir = resolve(v);
  if (existsSync(dir) && !statSync(dir).isDirectory()) throw new Error(`--runs: expected a directory, got the file ${v}`);
  return dir;
}

export interface RunCacheKey {
  format: typeof RUN_FORMAT;
  clip: string;
  method: MethodName;
  /** the batch's key: tracker settings (samples and seed among them), weights, distribution, engine */
  run: RunKey;
  character: CharacterOptions;
  /** sha256 of the reference motion's fps, trans and poses */
  reference: string;
  /** sha256 of the prior's .onnx and .json (prior method only) */
  prior: string | null;
  /** the prior's defensive share (methods.ts); absent at 0 (earlier runs stay in the cache) */
  defensive?: number;
  /** sha256 of web/src's TypeScript but the front end's (sourcesSha256) */
  sources: string;
}

/**
 * sha256 over the .ts files under dir (web/src), by sorted relative path and
 * content, leaving out the front end's ui/ and view/: the Node evaluation
 * never loads them, and work on the app should not throw away hours of runs.
 */
export function sourcesSha256(dir: string): string {
  const files = (readdirSync(dir, { recursive: true }) as string[]).map((f) => f.split('\\').join('/'))
    .filter((f) => f.endsWith('.ts') && !/^(ui|view)\//.test(f)).sort();
  return sha256Hex(files.map((f) => `${f}\0${readFileSync(join(dir, f), 'utf8')}\0`).join(''));
}

export function referenceSha256(m: ReferenceMotion): string {
  const bytes = (a: Float64Array): Uint8Array => new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
  return sha256Hex(Buffer.concat([Buffer.from(`${m.fps}\0${m.frames}\0`), bytes(m.trans), bytes(m.poses)]));
}

export const priorSha256 = (onnxPath: string): string =>
  sha256Hex(Buffer.concat([readFileSync(onnxPath), Buffer.from('\0'), readFileSync(specPathOf(onnxPath))]));

/** File of a run in the cache: readable names, the key's hash to tell settings apart. */
export function runFile(dir: string, key: RunCacheKey): string {
  const s = key.run.settings as { samples: number; seed: number };
  return join(dir, `${key.clip}-${key.method}-${s.samples}-seed${s.seed}-${keyHash(key).slice(0, 16)}.json`);
}

/** The reason a lookup gives when the run was never kept (anything else: the kept file was unusable). */
export const NOT_CACHED = 'not in the run cache';

export type CacheLookup = { run: Run } | { run: null; reason: string };

/**
 * The run kept for key, or why there is none. A file that cannot be read, is
 * not a run record or holds another key is reported and redone, like a batch
 * item whose sidecar does not match (docs/batch.md).
 */
export function cachedRun(dir: string, key: RunCacheKey): CacheLookup {
  const path = runFile(dir, key);
  if (!existsSync(path)) return { run: null, reason: NOT_CACHED };
  const where = shownPath(path, process.cwd());
  let record: { format?: unknown; key?: unknown; run?: Partial<Run> };
  try {
    record = JSON.parse(readFileSync(path, 'utf8'));
  } catch (e) {
    return { run: null, reason: `${where}: expected a JSON run record (${(e as Error).message})` };
  }
  if (record?.format !== RUN_FORMAT) return { run: null, reason: `${where}: format: expected '${RUN_FORMAT}'` };
  const differs = keyDifferences(record.key, key);
  if (differs.length > 0) return { run: null, reason: `${where}: key: not this run's (${differText(differs)})` };
  const r = record.run;
  const s = key.run.settings as { samples: number; seed: number };
  const expected = `${where}: run: expected the fields of a run of ${key.clip} ${key.method} N=${s.samples} seed ${s.seed}`;
  if (!r || typeof r !== 'object') return { run: null, reason: expected };
  const missing = Object.keys(RUN_FIELDS).filter((f) => !(f in r));
  if (missing.length) return { run: null, reason: `${expected} (it lacks ${missing.join(', ')})` };
  const fieldsOk = r.clip === key.clip && r.method === key.method && r.samples === s.samples && r.seed === s.seed &&
    typeof r.success === 'boolean' && typeof r.hash === 'string' && typeof r.mpjpeMm === 'number' && Array.isArray(r.failedFrames) &&
    typeof r.output === 'object' && typeof r.input === 'object';
  if (!fieldsOk) return { run: null, reason: expected };
  return { run: r as Run };
}

export function keepRun(dir: string, key: RunCacheKey, run: Run): void {
  mkdirSync(dir, { recursive: true });
  writeFileAtomic(runFile(dir, key), JSON.stringify({ format: RUN_FORMAT, key, run }, null, 1) + '\n');
}
