import { existsSync } from 'node:fs';
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

import { sizeBudget } from './scripts/size-budget.js';

const root = import.meta.dirname;

// The app lives in web/; the wasm core and MuJoCo's sample models are build
// outputs and third-party sources in the git-ignored .cache/, reached through
// aliases so no generated file is ever copied into the source tree.
export default defineConfig({
  root: resolve(root, 'web'),
  base: './', // dist/ works from any static host and any sub-path
  publicDir: false,
  plugins: [sizeBudget()],
  // The learned prior is on by default when it has been trained, as in `mocon track`.
  define: { __MOCON_PRIOR__: JSON.stringify(existsSync(resolve(root, 'models/prior.onnx'))) },
  resolve: {
    alias: {
      '@wasm': resolve(root, '.cache/build/wasm'),
      '@mujoco-models': resolve(root, '.cache/third_party/mujoco/model'),
      '@motion-data': resolve(root, '.cache/motion'),
    },
  },
  server: { fs: { allow: [root] } },
  worker: {
    format: 'es',
    // onnxruntime's JavaScript in a chunk of its own, so the size budget can
    // count it apart from the app's (scripts/size-budget.ts).
    rolldownOptions: { output: { codeSplitting: { groups: [{ name: 'onnxruntime', test: /node_modules[\\/]onnxruntime-/ }] } } },
  },
  build: {
    outDir: resolve(root, 'dist'),
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1000, // the size budget above is the limit that counts
  },
});
