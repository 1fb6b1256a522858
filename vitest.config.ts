import { defineConfig } from 'vitest/config';

// Node-side suites (unit tests on the wasm core, motion IO, tracking).
export default defineConfig({
  test: {
    include: ['tests/unit/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
    hookTimeout: 60_000,
  },
});
