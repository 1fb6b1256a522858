import { resolve } from 'node:path';
import { defineConfig } from 'vite';

const root = import.meta.dirname;

// The app lives in web/; the wasm core and MuJoCo's sample models are build
// outputs and third-party sources in the git-ignored .cache/, reached through
// aliases so no generated file is ever copied into the source tree.
export default defineConfig({
  root: resolve(root, 'web'),
  base: './', // dist/ works from any static host and any sub-path
  publicDir: false,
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
  },
});
