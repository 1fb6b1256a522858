// The size budget of `npm run build`: the app's own JavaScript at
// most 300 KB gzipped; the wasm files and onnxruntime's JavaScript are
// counted apart (they are the engine and the prior's runtime, not the app).
// A Vite plugin reports the three figures at the end of every build and fails
// the build when the app's own JavaScript is over budget.
import { gzipSync } from 'node:zlib';

import type { Plugin } from 'vite';

/** Gzipped size budget of the app's own JavaScript, KB. */
export const OWN_JS_BUDGET_KB = 300;

export type SizeClass = 'own' | 'wasm' | 'onnxruntime' | 'other';

/**
 * What a build output counts as. onnxruntime's JavaScript is its own chunk
 * (the `onnxruntime` group in vite.config.ts), so it is told apart by name.
 */
export function sizeClass(fileName: string): SizeClass {
  if (fileName.endsWith('.wasm')) return 'wasm';
  if (!/\.m?js$/.test(fileName)) return 'other';
  return /(^|\/)(onnxruntime|ort)[.-]/i.test(fileName) ? 'onnxruntime' : 'own';
}

export interface SizeReport {
  /** gzipped bytes per class */
  gzip: Record<SizeClass, number>;
  /** gzipped bytes of each file of the app's own JavaScript, largest first */
  own: { file: string; gzip: number }[];
  overBudget: boolean;
}

export function sizeReport(files: { name: string; bytes: Uint8Array }[]): SizeReport {
  const gzip: Record<SizeClass, number> = { own: 0, wasm: 0, onnxruntime: 0, other: 0 };
  const own: { file: string; gzip: number }[] = [];
  for (const f of files) {
    const cls = sizeClass(f.name);
    const gz = gzipSync(f.bytes, { level: 9 }).length;
    gzip[cls] += gz;
    if (cls === 'own') own.push({ file: f.name, gzip: gz });
  }
  own.sort((a, b) => b.gzip - a.gzip);
  return { gzip, own, overBudget: gzip.own > OWN_JS_BUDGET_KB * 1024 };
}

const kb = (n: number): string => (n / 1024).toFixed(1);

/** The one line the build prints (tests read it back). */
export function sizeLine(r: SizeReport): string {
  return `size budget: app JavaScript ${kb(r.gzip.own)} KB gzipped (budget ${OWN_JS_BUDGET_KB} KB); ` +
    `wasm ${kb(r.gzip.wasm)} KB gzipped; onnxruntime ${kb(r.gzip.onnxruntime)} KB gzipped`;
}

/** Reports the sizes of the whole bundle (workers arrive in it as assets). */
export function sizeBudget(): Plugin {
  return {
    name: 'mocon-size-budget',
    apply: 'build',
    generateBundle(_options, bundle) {
      const files = Object.values(bundle).map((f) => ({
        name: f.fileName,
        bytes: f.type === 'chunk' ? Buffer.from(f.code) : typeof f.source === 'string' ? Buffer.from(f.source) : f.source,
      }));
      const r = sizeReport(files);
      const line = sizeLine(r);
      // console.log, not this.info: the line shows even with --logLevel warn.
      console.log(`${line}\n${r.own.map((f) => `  ${f.file} ${kb(f.gzip)} KB`).join('\n')}`);
      if (r.overBudget) this.error(`${line}: over budget`);
    },
  };
}
