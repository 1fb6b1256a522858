// The key of a resumable job: what a finished output is filed under, so that a
// rerun takes it instead of computing it again. Three jobs keep one:
// `mocon batch` (each output's sidecar, ./sidecar.ts), `mocon pseudo-gt`
// (each unit file's meta, ../prior/pseudo-gt.ts) and the evaluation's run
// cache (scripts/eval-runs.ts). They differ in what their key holds; the
// rules are these, and only here:
//   - an output is reused only if every field of this run's key equals the
//     kept key's, compared as canonical JSON (object keys sorted, undefined
//     left out: a field added as undefined keeps the outputs made before it
//     valid, and so does a field the key no longer has);
//   - the engine part is the same for all: core version, sha256 of the wasm
//     binary the Node tools load, sha256 of the character's MJCF;
//   - a key that names a file does so by the sha256 of its canonical JSON.
import { readFileSync } from 'node:fs';

import { wasmPath } from '../engine/load-node';
import { sha256Hex } from './manifest';

/** JSON with object keys sorted at every level: equal values, equal strings. */
export function canonicalJson(v: unknown): string {
  if (Array.isArray(v)) return `[${v.map(canonicalJson).join(',')}]`;
  if (v !== null && typeof v === 'object') {
    const o = v as Record<string, unknown>;
    return `{${Object.keys(o).sort().filter((k) => o[k] !== undefined).map((k) => `${JSON.stringify(k)}:${canonicalJson(o[k])}`).join(',')}}`;
  }
  return JSON.stringify(v) ?? 'null';
}

/** sha256 of the wasm core the Node tools load. */
export const wasmSha256 = (): string => sha256Hex(readFileSync(wasmPath()));

/** What every job's result depends on in the engine. */
export interface EngineKey {
  /** core.version() */
  version: string;
  wasmSha256: string;
  /** sha256 of the character's MJCF */
  characterSha256: string;
}

/**
 * The top-level fields of this run's key `want` whose canonical JSON is
 * another in the kept key `have` (missing there counts), in want's order.
 * Empty: the kept output is this run's. A kept key that is not an object
 * differs in every field.
 */
export function keyDifferences(have: unknown, want: object): string[] {
  const w = want as Record<string, unknown>;
  if (have === null || typeof have !== 'object' || Array.isArray(have)) return Object.keys(w);
  const h = have as Record<string, unknown>;
  return Object.keys(w).filter((k) => canonicalJson(h[k]) !== canonicalJson(w[k]));
}

/** "a, b differ" / "a differs": a key's differences as a message says them. */
export const differText = (fields: readonly string[]): string => `${fields.join(', ')} differ${fields.length === 1 ? 's' : ''}`;

/** sha256 of a key's canonical JSON, for a file name. */
export const keyHash = (key: unknown): string => sha256Hex(canonicalJson(key));
