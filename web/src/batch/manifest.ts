// Batch manifests and shards: which input files a batch covers, which of them
// shard i of n takes, and the stable output name of each. Everything here is
// a pure function of the manifest's text and the relative paths, so n
// machines agree on the split without talking to each other.
import { createHash } from 'node:crypto';
import { readFileSync, statSync } from 'node:fs';
import { dirname, relative, resolve, sep } from 'node:path';

import { globSync, isDynamicPattern } from 'tinyglobby';

export interface ManifestEntry {
  /** path relative to the manifest's root, '/'-separated, normalised: the item's identity */
  rel: string;
  /** absolute path on this machine */
  abs: string;
  /** where it came from, for messages: 'list.txt:3' or the glob */
  origin: string;
}

export interface Manifest {
  /** the manifest file, or the glob given instead of one */
  source: string;
  /** directory the relative paths are relative to */
  root: string;
  entries: ManifestEntry[];
}

/** '/'-separated path relative to root (root itself is not an entry). */
export function relativeKey(root: string, abs: string): string {
  const rel = relative(root, abs).split(sep).join('/');
  if (rel === '') throw new Error(`${abs}: is the manifest's own directory, not a file`);
  return rel;
}

/** A glob split into the directory it starts in and the pattern below it. */
export function globBase(pattern: string): { base: string; rest: string } {
  const parts = pattern.split('/');
  let i = 0;
  while (i < parts.length - 1 && !isDynamicPattern(parts[i])) i++;
  const base = parts.slice(0, i).join('/');
  return { base: base === '' && pattern.startsWith('/') ? '/' : base || '.', rest: parts.slice(i).join('/') };
}

function expandGlob(pattern: string, root: string, origin: string): string[] {
  const { base, rest } = globBase(pattern);
  const cwd = resolve(root, base);
  // tinyglobby leaves out paths that come back below cwd through '..', so
  // every glob is run from its own static base.
  return globSync(rest, { cwd, absolute: true, onlyFiles: true, expandDirectories: false, dot: false })
    .map((p) => resolve(p))
    .sort()
    .filter((p) => p !== origin);
}

function addEntry(map: Map<string, ManifestEntry>, root: string, abs: string, origin: string): void {
  const rel = relativeKey(root, abs);
  if (!map.has(rel)) map.set(rel, { rel, abs, origin });
}

/** Parses a manifest's text: one path or glob per line, '#' comments, relative to root. */
export function parseManifest(text: string, file: string, root = dirname(resolve(file))): Manifest {
  const map = new Map<string, ManifestEntry>();
  const self = resolve(file);
  text.replace(/^\uFEFF/, '').split('\n').forEach((raw, i) => {
    const line = raw.replace(/\r$/, '').trim();
    if (line === '' || line.startsWith('#')) return;
    const origin = `${file}:${i + 1}`;
    if (isDynamicPattern(line)) {
      const found = expandGlob(line, root, self);
      if (found.length === 0) throw new Error(`${origin}: the glob '${line}' matches no file (relative to ${root})`);
      for (const abs of found) addEntry(map, root, abs, origin);
    } else {
      addEntry(map, root, resolve(root, line), origin);
    }
  });
  if (map.size === 0) throw new Error(`${file}: the manifest lists no input file (one path or glob per line; '#' starts a comment)`);
  return { source: file, root, entries: [...map.values()].sort((a, b) => (a.rel < b.rel ? -1 : a.rel > b.rel ? 1 : 0)) };
}

/**
 * A manifest file, or a glob in its place (`'data/**\/*.bvh'`): then the
 * paths are relative to the glob's static base (`data`), so machines that
 * mount the data set in different places still agree on names and shards.
 */
export function readManifest(arg: string, cwd = process.cwd()): Manifest {
  const path = resolve(cwd, arg);
  let isFile = false;
  try {
    const st = statSync(path);
    if (st.isDirectory()) throw new Error(`manifest ${arg}: is a directory; give a manifest file, or a glob such as '${arg.replace(/\/$/, '')}/**/*.bvh'`);
    isFile = st.isFile();
  } catch (e) {
    if ((e as NodeJS.ErrnoException).code !== 'ENOENT') throw e;
  }
  if (isFile) return parseManifest(readFileSync(path, 'utf8'), arg);
  if (!isDynamicPattern(arg)) throw new Error(`cannot read manifest ${arg}: no such file (give a file listing one input per line, or a glob)`);
  const root = resolve(cwd, globBase(arg).base);
  const map = new Map<string, ManifestEntry>();
  const found = expandGlob(arg, cwd, '');
  if (found.length === 0) throw new Error(`manifest glob '${arg}' matches no file (relative to ${cwd})`);
  for (const abs of found) addEntry(map, root, abs, arg);
  return { source: arg, root, entries: [...map.values()] };
}

// --- shards ------------------------------------------------------------------

export interface Shard {
  index: number;
  count: number;
}

const MAX_SHARDS = 100_000;

/**
 * `--shard i/n`, or `auto/n`: i from JOB_COMPLETION_INDEX (what a Kubernetes
 * Indexed Job sets in each pod). Absent: the whole manifest (0/1).
 */
export function parseShard(v: string | undefined, env: NodeJS.ProcessEnv = process.env): Shard {
  if (v === undefined) return { index: 0, count: 1 };
  const m = /^(\d+|auto)\/(\d+)$/.exec(v.trim());
  if (!m) throw new Error(`--shard must look like i/n (e.g. 0/3) or auto/n, got '${v}'`);
  const count = Number(m[2]);
  if (!Number.isInteger(count) || count < 1 || count > MAX_SHARDS) throw new Error(`--shard ${v}: n must be an integer in [1, ${MAX_SHARDS}]`);
  let index: number;
  if (m[1] === 'auto') {
    const e = env.JOB_COMPLETION_INDEX;
    if (e === undefined || e === '') throw new Error(`--shard ${v}: JOB_COMPLETION_INDEX is not set (a Kubernetes Indexed Job sets it in each pod; elsewhere give i/n)`);
    if (!/^\d+$/.test(e)) throw new Error(`--shard ${v}: JOB_COMPLETION_INDEX must be a non-negative integer, got '${e}'`);
    index = Number(e);
    if (index >= count) throw new Error(`--shard ${v}: JOB_COMPLETION_INDEX=${e} is not below n = ${count} (set the Job's completions to ${count}, or n to its completions)`);
  } else {
    index = Number(m[1]);
    if (index >= count) throw new Error(`--shard ${v}: i must be in [0, ${count - 1}]`);
  }
  return { index, count };
}

export const sha256Hex = (data: string | Uint8Array): string => createHash('sha256').update(data).digest('hex');

/** The shard of a relative path: the first 64 bits of sha256(path) mod n. */
export function shardOf(rel: string, count: number): number {
  return Number(BigInt('0x' + sha256Hex(rel).slice(0, 16)) % BigInt(count));
}

export function inShard(entries: readonly ManifestEntry[], shard: Shard): ManifestEntry[] {
  return entries.filter((e) => shardOf(e.rel, shard.count) === shard.index);
}

// --- output names --------------------------------------------------------------

const MAX_NAME_BYTES = 200; // file systems allow 255; room for suffixes

/**
 * A file name for a relative path, stable and injective: '%' → '%25',
 * '/' → '%2F', a leading '.' → '%2E' (so '../x' is not a hidden file).
 * Names too long for a file system keep their start and end in a hash.
 */
export function outputStem(rel: string): string {
  const name = rel.replace(/%/g, '%25').replace(/\//g, '%2F').replace(/^\./, '%2E');
  if (Buffer.byteLength(name) <= MAX_NAME_BYTES) return name;
  let head = name.slice(0, 120);
  while (Buffer.byteLength(head) > 120) head = head.slice(0, -1);
  return `${head}…${sha256Hex(rel).slice(0, 16)}`;
}
