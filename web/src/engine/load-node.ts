// Loads the wasm core in Node (CLI, tests, benchmarks, worker_threads).
// The ES module is built for web/worker only, so Node passes the bytes in.
import { readFile } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

import { createCore, type Core, type CoreFactory } from './core';

export const repoRoot = resolve(dirname(fileURLToPath(import.meta.url)), '../../..');

/** Directory holding mocon_core.js/.wasm (scripts/build-wasm.sh writes it). */
export function wasmDir(): string {
  return process.env.MOCON_WASM_DIR ?? resolve(repoRoot, '.cache/build/wasm');
}

/** The wasm binary of the core in `dir`. */
export const wasmPath = (dir = wasmDir()): string => resolve(dir, 'mocon_core.wasm');

export async function loadCoreNode(dir = wasmDir()): Promise<Core> {
  const js = resolve(dir, 'mocon_core.js');
  const wasm = wasmPath(dir);
  if (!existsSync(js) || !existsSync(wasm)) {
    throw new Error(`wasm core not built: ${js} / ${wasm} missing (run: npm run build:wasm)`);
  }
  const factory = (await import(pathToFileURL(js).href)).default as CoreFactory;
  return createCore(factory, await readFile(wasm));
}
