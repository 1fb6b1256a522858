import { resolve } from 'node:path';
import { gzipSync } from 'node:zlib';
import { defineConfig, type Plugin } from 'vite';

const root = import.meta.dirname;

/** Gzipped size budget of the app's own JavaScript (wasm and onnxruntime counted apart). */
const OWN_JS_BUDGET_KB = 300;

// Reports the gzipped sizes of the build and fails it when the app's own
// JavaScript (every emitted .js except onnxruntime's) exceeds the budget.
function sizeBudget(): Plugin {
  return {
    name: 'mocon-size-budget',
    apply: 'build',
    generateBundle(_options, bundle) {
      const kb = (n: number): string => (n / 1024).toFixed(1);
      let own = 0;
      let ort = 0;
      let wasm = 0;
      const rows: string[] = [];
      for (const f of Object.values(bundle)) {
        const bytes = f.type === 'chunk' ? Buffer.from(f.code) : Buffer.from(f.source);
        const gz = gzipSync(bytes, { level: 9 }).length;
        if (f.fileName.endsWith('.wasm')) wasm += gz;
        else if (/onnxruntime|ort[.-]/i.test(f.fileName)) ort += gz;
        else if (f.fileName.endsWith('.js')) {
          own += gz;
          rows.push(`  ${f.fileName} ${kb(gz)} KB`);
        }
      }
      const line = `size budget: app JavaScript ${kb(own)} KB gzipped (budget ${OWN_JS_BUDGET_KB} KB); wasm ${kb(wasm)} KB gzipped; onnxruntime ${kb(ort)} KB gzipped`;
      this.info(`${line}\n${rows.join('\n')}`);
      console.log(line);
      if (own > OWN_JS_BUDGET_KB * 1024) this.error(`${line}: over budget`);
    },
  };
}

// The app lives in web/; the wasm core and MuJoCo's sample models are build
// outputs and third-party sources in the git-ignored .cache/, reached through
// aliases so no generated file is ever copied into the source tree.
export default defineConfig({
  root: resolve(root, 'web'),
  base: './', // dist/ works from any static host and any sub-path
  publicDir: false,
  plugins: [sizeBudget()],
  resolve: {
    alias: {
      '@wasm': resolve(root, '.cache/build/wasm'),
      '@mujoco-models': resolve(root, '.cache/third_party/mujoco/model'),
      '@motion-data': resolve(root, '.cache/motion'),
    },
  },
  server: { fs: { allow: [root] } },
  worker: { format: 'es' },
  build: {
    outDir: resolve(root, 'dist'),
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1000, // the size budget above is the limit that counts
  },
});
