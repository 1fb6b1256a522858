// npm run bench: throughput figures as ratios measured in one run, written to
// docs/benchmarks.md together with the command that made them. Absolute
// numbers on this shared machine are noisy; the ratios are what we track.
//   npm run bench                 everything but the profile (whose section is kept)
//   npm run bench -- --profile    only the profile of real tracking (scripts/bench-profile.ts), into its section
//   npm run bench -- --browser    only Chromium against Node on one run (scripts/bench-browser.ts), into its section
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { resolve } from 'node:path';

import { loadCoreNode, repoRoot } from '../web/src/engine/load-node';
import type { Core } from '../web/src/engine/core';
import { demoMotion } from '../web/src/motion/demo';
import { SamplerPool } from '../web/src/tracking/pool';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { makeReference } from '../web/src/tracking/reference';
import { DEFAULT_WEIGHTS, track } from '../web/src/tracking/tracker';
import { benchPrior, priorLines } from './bench-prior';
import { benchSdf, sdfLines } from './bench-sdf';
import { browserLines, browserRates } from './bench-browser';
import { bestRate, profileLines, trackingRates, TRACK_COMMAND, type Rate, type TrackRate } from './bench-profile';
import { benchTrackingSection, DEFAULT_EVAL_JSON, replaceSection } from './eval-report';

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

const SAMPLER_COUNT = 2000;

function nativeSamplerRate(): number {
  const tool = resolve(repoRoot, '.cache/build/native/mocon_native');
  return JSON.parse(execFileSync(tool, ['sampler-bench', String(SAMPLER_COUNT)], { encoding: 'utf8' })).samples_per_second;
}

// The same run as mocon_native sampler-bench, through the wasm build.
function wasmSamplerRate(core: Core): { rate: number } {
  const ch = core.buildCharacter();
  const sim = ch.simulate();
  const state = sim.getState();
  sim.free();
  const s = ch.sampler(1, 20);
  const nq = ch.description.nq;
  const quats = new Float64Array(8 * 17 * 4);
  for (let q = 0; q < quats.length; q += 4) quats[q] = 1;
  const qpos = state.subarray(1, 1 + nq);
  s.setReference(qpos, qpos, new Float64Array(ch.description.nv), quats);
  s.setStarts(1, state, new Float64Array(51), new Float64Array(51).fill(0.1));
  s.run(1, 1, 0, 50, 20);
  const t0 = performance.now();
  s.run(1, 1, 0, SAMPLER_COUNT, 20);
  const rate = SAMPLER_COUNT / ((performance.now() - t0) / 1000);
  s.free();
  ch.free();
  return { rate };
}

async function poolRate(workers: number, core: Core, frames: number, samples: number): Promise<{ samplesPerSecond: number; framesPerSecond: number }> {
  const ch = core.buildCharacter();
  const sim = ch.simulate();
  const ref = makeReference(demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8')), ch, sim);
  sim.free();
  ch.free();
  const pool = await SamplerPool.create(workers, spawnNodeWorker, {
    type: 'init', joints: null, options: {}, maxStarts: 20, maxKeep: 20, weights: DEFAULT_WEIGHTS,
  });
  try {
    // retries off: every frame evaluates exactly `samples`
    const r = await track(ref, pool, { samples, saved: 20, seed: 1, first: 0, last: frames, retries: 0 });
    return { samplesPerSecond: r.stats.samplesEvaluated / r.stats.seconds, framesPerSecond: (r.frames - 1) / r.stats.seconds };
  } finally {
    pool.close();
  }
}

// The success table of the last `npm run eval` in the default mode (DEFAULT_EVAL_JSON), as eval.md has it.
function trackingSection(): string {
  try {
    return benchTrackingSection(readFileSync(resolve(repoRoot, DEFAULT_EVAL_JSON), 'utf8'));
  } catch (err) {
    return benchTrackingSection(err instanceof Error ? err : new Error(String(err)));
  }
}

// Sections made by an option of their own (their runs take minutes), kept
// as they are by a run without it.
const SECTIONS = {
  profile: { flag: '--profile', begin: '<!-- profile:begin', end: '<!-- profile:end -->' },
  browser: { flag: '--browser', begin: '<!-- browser:begin', end: '<!-- browser:end -->' },
} as const;
type SectionName = keyof typeof SECTIONS;

function keptSection(path: string, name: SectionName): string[] {
  if (!existsSync(path)) return [];
  const md = readFileSync(path, 'utf8');
  const { begin, end } = SECTIONS[name];
  const a = md.indexOf(begin);
  const b = md.indexOf(end, a);
  return a >= 0 && b > a ? [md.slice(a, b + end.length), ''] : [];
}

async function sectionLines(core: Core, name: SectionName): Promise<string[]> {
  const command = `npm run bench -- ${SECTIONS[name].flag}`;
  if (name === 'profile') return profileLines(core, command);
  const body = browserLines(await browserRates(core));
  return [`${SECTIONS.browser.begin} (scripts/bench.ts ${SECTIONS.browser.flag}) -->`, ...body.slice(0, 1), '', `Made by \`${command}\` on ${new Date().toISOString().slice(0, 10)}.`, ...body.slice(1), SECTIONS.browser.end];
}

async function sectionOnly(core: Core, path: string, name: SectionName): Promise<void> {
  const section = (await sectionLines(core, name)).join('\n');
  const md = existsSync(path) ? readFileSync(path, 'utf8') : '# Benchmarks\n';
  writeFileSync(path, replaceSection(md, SECTIONS[name].begin, SECTIONS[name].end, section));
  console.log(section);
  console.log(`written to ${path}`);
}

const trackRow = (r: TrackRate, humanoid: Rate): string =>
  `| ${r.workers} | ${fmt(r.samplesPerSecond)} | ${r.framesPerSecond.toFixed(2)} | ${(r.samplesPerSecond / humanoid.wall).toFixed(3)} | ${(r.samplesPerCpuSecond / humanoid.cpu).toFixed(3)} | \`${r.hash.slice(0, 12)}\` |`;

async function main(): Promise<void> {
  const core = await loadCoreNode();
  const path = resolve(repoRoot, 'docs/benchmarks.md');
  for (const name of Object.keys(SECTIONS) as SectionName[]) {
    if (process.argv.includes(SECTIONS[name].flag)) return sectionOnly(core, path, name);
  }
  const humanoid = resolve(repoRoot, '.cache/third_party/mujoco/model/humanoid/humanoid.xml');
  const bare = await bareStepping(core, 'MuJoCo `humanoid.xml`, bare `mj_step`', humanoid);
  // character stepping and the sampler in the same rounds, so their ratios
  // compare like with like on a machine whose speed drifts
  const character: Row = { what: 'default character, PD control step (1/240 s)', native: 0, wasm: 0 };
  let nativeSampler = 0;
  let wasmSampler = 0;
  let memoryBytes = 0;
  for (let r = 0; r < ROUNDS; r++) {
    character.native = Math.max(character.native, nativeCharacterRate());
    character.wasm = Math.max(character.wasm, wasmCharacterRate(core));
    nativeSampler = Math.max(nativeSampler, nativeSamplerRate());
    wasmSampler = Math.max(wasmSampler, wasmSamplerRate(core).rate);
  }
  const rows: Row[] = [bare, character];
  // what one worker holds: a fresh module instance with one character and one sampler after a frame
  {
    const fresh = await loadCoreNode();
    wasmSamplerRate(fresh);
    memoryBytes = fresh.mod.HEAPU8.byteLength;
  }
  const wasmStepsPerSample = rows[1].wasm / 8;
  // alternating rounds, best of each: this machine is shared and noisy
  let one = { samplesPerSecond: 0, framesPerSecond: 0 };
  let two = { samplesPerSecond: 0, framesPerSecond: 0 };
  for (let r = 0; r < 3; r++) {
    const a = await poolRate(1, core, 10, 1000);
    if (a.samplesPerSecond > one.samplesPerSecond) one = a;
    const b = await poolRate(2, core, 10, 1000);
    if (b.samplesPerSecond > two.samplesPerSecond) two = b;
  }
  const real = await trackingRates(core);
  const humanoidBest = bestRate(real.humanoid);

  const lines = [
    '# Benchmarks',
    '',
    'Made by `npm run bench` (scripts/bench.ts). Figures of one run on this machine;',
    'what the issues hold us to are the ratios, measured in the same run.',
    'Tracking quality (success rates and errors per clip, method and sample budget,',
    'and the lift-leg table) is made by `npm run eval` and lives in [eval.md](eval.md);',
    'its success table is repeated at the end of this file.',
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
    '## Sampler (one 30 Hz frame per sample: 8 PD control steps + cost)',
    '',
    `Rest pose towards the rest pose, ${fmt(SAMPLER_COUNT)} samples per run, one thread (\`mocon_native sampler-bench\` and the same calls through the wasm build).`,
    '',
    '| what | value |',
    '|---|---:|',
    `| native sampler, samples/s | ${fmt(nativeSampler)} |`,
    `| wasm sampler, samples/s | ${fmt(wasmSampler)} |`,
    `| wasm sampler / native sampler | ${(wasmSampler / nativeSampler).toFixed(2)} |`,
    `| wasm bare character control steps/s ÷ 8 (the stepping limit) | ${fmt(wasmStepsPerSample)} |`,
    `| wasm sampler / stepping limit (1 − overhead) | ${(wasmSampler / wasmStepsPerSample).toFixed(2)} |`,
    `| wasm linear memory of one worker (module + character + sampler, after ${fmt(SAMPLER_COUNT)} samples) | ${(memoryBytes / 2 ** 20).toFixed(1)} MB |`,
    '',
    '## Workers (Node worker_threads, the demo clip, N = 1000, K = 20, 10 frames, no retries; best of 3 alternating rounds)',
    '',
    '| workers | samples/s | frames/s |',
    '|---:|---:|---:|',
    `| 1 | ${fmt(one.samplesPerSecond)} | ${one.framesPerSecond.toFixed(2)} |`,
    `| 2 | ${fmt(two.samplesPerSecond)} | ${two.framesPerSecond.toFixed(2)} |`,
    `| 2 workers / 1 worker | ${(two.samplesPerSecond / one.samplesPerSecond).toFixed(2)} | |`,
    '',
    `## Real tracking (\`${TRACK_COMMAND} --workers W\`, in-process: the same session, pool and tracker)`,
    '',
    `Against native bare \`humanoid.xml\` steps/s measured before, between and after the two runs (${real.humanoid.map((r) => fmt(r.wall)).join(' / ')}; per CPU second ${real.humanoid.map((r) => fmt(r.cpu)).join(' / ')}; the best is the divisor). Per CPU second: samples per second of the process's CPU time (main thread and workers) ÷ humanoid steps per CPU second, the ratio that holds when other work shares the machine.`,
    '',
    '| workers | samples/s | frames/s | samples/s ÷ humanoid steps/s | per CPU second, the same ratio | result hash |',
    '|---:|---:|---:|---:|---:|---|',
    trackRow(real.one, humanoidBest),
    trackRow(real.two, humanoidBest),
    `| 2 workers ÷ (2 × 1 worker) | ${(real.two.samplesPerSecond / (2 * real.one.samplesPerSecond)).toFixed(2)} | | | | |`,
    '',
    `Two native humanoid benches run at once reach ${real.pair.map((r) => (r / humanoidBest.wall).toFixed(2)).join(' and ')} of the best one alone: what this machine gives two busy threads, the ceiling of the 2-worker ratio.`,
    '',
    ...keptSection(path, 'profile'),
    ...keptSection(path, 'browser'),
  ];
  lines.push(...sdfLines(await benchSdf(core)));
  lines.push(...priorLines(await benchPrior(core), 1000 * 1000 / real.one.samplesPerSecond));
  lines.push(trackingSection(), '');
  writeFileSync(path, lines.join('\n'));
  console.log(lines.join('\n'));
  console.log(`written to ${path}`);
}

main().catch((e) => {
  console.error(e instanceof Error ? e.message : e);
  process.exit(1);
});
