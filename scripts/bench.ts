// npm run bench: throughput figures as ratios measured in one run, written to
// docs/benchmarks.md together with the command that made them. Absolute
// numbers on this shared machine are noisy; the ratios are what we track.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { resolve } from 'node:path';

import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';
import type { Core } from '../web/src/engine/core';

const ROUNDS = 5; // native and wasm alternate, best round of each is kept
const STEPS = 20_000;

interface Row {
  what: string;
  native: number;
  wasm: number;
}

function nativeStepsPerSecond(modelPath: string): number {
  const tool = resolve(repoRoot, '.cache/build/native/mocon_native');
  const out = JSON.parse(execFileSync(tool, ['bench', modelPath, String(STEPS)], { encoding: 'utf8' }));
  return out.steps_per_second;
}

function wasmStepsPerSecond(core: Core, xml: string): number {
  const sim = core.loadXml(xml);
  sim.step(100);
  sim.reset();
  const t0 = performance.now();
  for (let done = 0; done < STEPS; done += 1000) {
    try {
      sim.step(1000);
    } catch {
      // an instability resets the state, as in the native loop
    }
  }
  const seconds = (performance.now() - t0) / 1000;
  sim.free();
  return STEPS / seconds;
}

function nativeCharacterRate(): number {
  const tool = resolve(repoRoot, '.cache/build/native/mocon_native');
  return JSON.parse(execFileSync(tool, ['character-bench', String(STEPS)], { encoding: 'utf8' })).steps_per_second;
}

// Same loop as mocon_native character-bench: rest pose under PD, restarted
// from the rest state every 240 control steps.
function wasmCharacterRate(core: Core): number {
  const ch = core.buildCharacter();
  const sim = ch.simulate();
  const rest = sim.getState();
  sim.controlStep(240);
  const t0 = performance.now();
  for (let done = 0; done < STEPS; done += 240) {
    sim.setState(rest);
    sim.controlStep(240);
  }
  const seconds = (performance.now() - t0) / 1000;
  sim.free();
  ch.free();
  return STEPS / seconds;
}

function characterStepping(core: Core): Row {
  let native = 0;
  let wasm = 0;
  for (let r = 0; r < ROUNDS; r++) {
    native = Math.max(native, nativeCharacterRate());
    wasm = Math.max(wasm, wasmCharacterRate(core));
  }
  return { what: 'default character, PD control step (1/240 s = 2 MuJoCo steps)', native, wasm };
}

async function bareStepping(core: Core, what: string, modelPath: string): Promise<Row> {
  const xml = readFileSync(modelPath, 'utf8');
  let native = 0;
  let wasm = 0;
  for (let r = 0; r < ROUNDS; r++) {
    native = Math.max(native, nativeStepsPerSecond(modelPath));
    wasm = Math.max(wasm, wasmStepsPerSecond(core, xml));
  }
  return { what, native, wasm };
}

function fmt(n: number): string {
  return Math.round(n).toLocaleString('en-US');
}

async function main(): Promise<void> {
  const core = await loadCoreNode();
  const humanoid = resolve(repoRoot, '.cache/third_party/mujoco/model/humanoid/humanoid.xml');
  const rows: Row[] = [
    await bareStepping(core, 'MuJoCo `humanoid.xml`, bare `mj_step`', humanoid),
    characterStepping(core),
  ];

  const lines = [
    '# Benchmarks',
    '',
    'Made by `npm run bench` (scripts/bench.ts). Figures of one run on this machine;',
    'what the issues hold us to are the ratios, measured in the same run.',
    '',
    `- date: ${new Date().toISOString().slice(0, 10)}`,
    `- machine: ${cpus().length} × ${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}`,
    `- core: ${core.version()}; wasm built with emscripten \`-O3 -msimd128\`, native with g++ \`-O3\``,
    `- method: ${ROUNDS} alternating rounds of ${fmt(STEPS)} steps each for native and wasm; best round kept`,
    '',
    '## Bare stepping',
    '',
    '| what | native steps/s | wasm steps/s (Node) | wasm / native |',
    '|---|---:|---:|---:|',
    ...rows.map((r) => `| ${r.what} | ${fmt(r.native)} | ${fmt(r.wasm)} | ${(r.wasm / r.native).toFixed(2)} |`),
    '',
  ];
  const path = resolve(repoRoot, 'docs/benchmarks.md');
  writeFileSync(path, lines.join('\n'));
  console.log(lines.join('\n'));
  console.log(`written to ${path}`);
}

main().catch((e) => {
  console.error(e instanceof Error ? e.message : e);
  process.exit(1);
});
