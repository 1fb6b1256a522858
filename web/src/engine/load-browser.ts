// Loads the wasm core inside a browser Worker: the same bytes-in path as Node.
import createMoconCore from '@wasm/mocon_core.js';
import wasmUrl from '@wasm/mocon_core.wasm?url';

import { createCore, type Core } from './core';

export async function loadCoreBrowser(): Promise<Core> {
  const res = await fetch(wasmUrl);
  if (!res.ok) throw new Error(`cannot fetch the wasm core (${wasmUrl}): HTTP ${res.status}`);
  return createCore(createMoconCore, await res.arrayBuffer());
}
