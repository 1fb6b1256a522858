// Real tracking for npm run bench: the CLI's run (`mocon track demo --frames
// 0:59 --mode robust --no-prior --lineage 0.9`) on 1 and 2 workers against
// native bare humanoid.xml steps/s measured just before and after it (the
// ratios the throughput targets are written in), and with --profile where a
// sample's time goes: one frame of that run written out and replayed in the
// native build with MuJoCo's phase timers and in the wasm build, and what the
// TypeScript side costs per frame (messages, start-state copies, merging).
import { execFile, execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { promisify } from 'node:util';

import type { CharacterOptions, Core, CostWeights } from '../web/src/engine/core';
import { RECORD } from '../web/src/engine/core';
import { repoRoot } from '../web/src/engine/load-node';
import { FALL_DROP } from '../web/src/metrics/index';
import { demoMotion } from '../web/src/motion/demo';
import type { ReferenceMotion } from '../web/src/motion/types';
import { steppingSummary, underMode } from '../web/src/tracking/modes';
import type { Spawn, WorkerPort } from '../web/src/tracking/pool';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import type { FrameMessage, FromWorker } from '../web/src/tracking/protocol';
import { trackMotion } from '../web/src/tracking/session';
import { resultHash } from '../web/src/tracking/tracker';

const NATIVE = resolve(repoRoot, '.cache/build/native/mocon_native');
const HUMANOID = resolve(repoRoot, '.cache/third_party/mujoco/model/humanoid/humanoid.xml');
const FRAME_FILE = resolve(repoRoot, '.cache/bench/profile-frame.bin');

/** The run every tracking figure here is of; `--substeps` etc. of the CLI are not part of it. */
export const TRACK_RUN = { frames: [0, 59] as const, mode: 'robust' as const, lineage: 0.9, seed: 1, samples: 1000 };
export const TRACK_COMMAND = `mocon track demo --frames ${TRACK_RUN.frames[0]}:${TRACK_RUN.frames[1]} --mode ${TRACK_RUN.mode} --no-prior --lineage ${TRACK_RUN.lineage}`;
/** the frame of that run written out for the profile (frame t → t + 1 with t + 1 this) */
const PROFILE_FRAME = 30;

/**
 * Native bare humanoid.xml steps per second of wall time and of CPU time.
 * On this machine, shared with other work, the wall clock also counts the
 * time others had the core; CPU time does not, so the ratios are given both ways.
 */
export interface Rate { wall: number; cpu: number }

export function nativeHumanoidRate(steps = 20_000): Rate {
  const r = JSON.parse(execFileSync(NATIVE, ['bench', HUMANOID, String(steps)], { encoding: 'utf8' }));
  return { wall: r.steps_per_second, cpu: r.steps_per_cpu_second };
}

/**
 * Two native humanoid benches at once, each one's steps/s: what this
 * machine gives two busy threads (two vCPUs may share a core, a cache,
 * the host's time), the ceiling of two sampler workers against one.
 */
export async function nativeHumanoidPair(steps = 20_000): Promise<number[]> {
  const run = promisify(execFile);
  const outs = await Promise.all([0, 1].map(() => run(NATIVE, ['bench', HUMANOID, String(steps)], { encoding: 'utf8' })));
  return outs.map((o) => JSON.parse(o.stdout).steps_per_second as number);
}

/** The best of several rates, each way. */
export const bestRate = (rs: Rate[]): Rate => ({ wall: Math.max(...rs.map((r) => r.wall)), cpu: Math.max(...rs.map((r) => r.cpu)) });

/** What the pool's messages cost, seen from the main thread. */
/** One frame's samples as the workers were sent them. */
interface Captured {
  frame: FrameMessage;
  seed: number;
  /** frame t + 1 */
  target: number;
  keep: number;
  count: number;
}

interface Traffic {
  /** frame and range messages */
  frames: number;
  runs: number;
  /** seconds the workers reported (set reference + set starts + run) */
  workerSeconds: number;
  /** seconds spent in postMessage of frame and range messages (structured clone on this thread) */
  postSeconds: number;
  /** doubles carried by frame messages and back by results */
  doublesIn: number;
  doublesOut: number;
  /** the samples of PROFILE_FRAME */
  captured: Captured | null;
  /** start states sent, and those whose pelvis was already past the fall test (what an early stop could skip) */
  starts: number;
  fallenStarts: number;
}

// A Spawn whose ports count the traffic: the run is the CLI's own (same
// session, pool and tracker), only observed.
function observed(spawn: Spawn, t: Traffic): Spawn {
  return () => {
    const port = spawn();
    let last: FrameMessage | null = null;
    const wrapped: WorkerPort = {
      post: (msg) => {
        if (msg.type === 'frame') {
          t.frames++;
          t.doublesIn += msg.states.length + msg.mean.length + msg.std.length;
          const S = msg.states.length / msg.starts;
          for (let i = 0; i < msg.starts; i++) if (msg.states[i * S + 1 + 2] < msg.qpos[2] - FALL_DROP) t.fallenStarts++;
          t.starts += msg.starts;
          last = msg;
        }
        if (msg.type === 'range') {
          t.runs++;
          if (msg.frame === PROFILE_FRAME && last) {
            if (t.captured?.frame !== last) t.captured = { frame: last, seed: msg.seed, target: msg.frame, keep: msg.keep, count: 0 };
            t.captured.count += msg.count;
          }
        }
        const a = performance.now();
        port.post(msg);
        t.postSeconds += (performance.now() - a) / 1000;
      },
      onMessage: (cb) => port.onMessage((m: FromWorker) => {
        if (m.type === 'result') {
          t.workerSeconds += m.seconds;
          t.doublesOut += m.costs.length + m.records.length;
        }
        cb(m);
      }),
      onFailure: (cb) => port.onFailure(cb),
      terminate: () => port.terminate(),
    };
    return wrapped;
  };
}

export interface TrackRate {
  workers: number;
  seconds: number;
  samplesPerSecond: number;
  /** samples per second of this process's CPU time (main thread and workers) */
  samplesPerCpuSecond: number;
  framesPerSecond: number;
  hash: string;
  traffic: Traffic;
}

export function trackControl(): { options: CharacterOptions; weights: CostWeights } {
  const run = underMode(TRACK_RUN.mode, {});
  return { options: run.options, weights: run.weights };
}

export function demo(): ReferenceMotion {
  return demoMotion(readFileSync(resolve(repoRoot, '.cache/motion/Boxing_Toes.bvh'), 'utf8'));
}

export async function trackRate(core: Core, workers: number, options: CharacterOptions = trackControl().options): Promise<TrackRate> {
  const traffic: Traffic = { frames: 0, runs: 0, workerSeconds: 0, postSeconds: 0, doublesIn: 0, doublesOut: 0, captured: null, starts: 0, fallenStarts: 0 };
  const { settings, weights } = underMode(TRACK_RUN.mode, {
    samples: TRACK_RUN.samples, seed: TRACK_RUN.seed, first: TRACK_RUN.frames[0], last: TRACK_RUN.frames[1], lineage: TRACK_RUN.lineage,
  });
  const cpu0 = process.cpuUsage();
  const { result } = await trackMotion(core, demo(), observed(spawnNodeWorker, traffic), workers, settings, { options, weights });
  const cpu = process.cpuUsage(cpu0);
  const seconds = result.stats.seconds;
  return {
    workers, seconds, samplesPerSecond: result.stats.samplesEvaluated / seconds,
    samplesPerCpuSecond: result.stats.samplesEvaluated / ((cpu.user + cpu.system) / 1e6),
    framesPerSecond: (result.frames - 1) / seconds,
    hash: await resultHash(result), traffic,
  };
}

/** Real tracking on 1 and 2 workers, native humanoid steps/s before and after each. */
export async function trackingRates(core: Core, options?: CharacterOptions): Promise<{ one: TrackRate; two: TrackRate; humanoid: Rate[]; pair: number[] }> {
  const humanoid = [nativeHumanoidRate()];
  const one = await trackRate(core, 1, options);
  humanoid.push(nativeHumanoidRate());
  const two = await trackRate(core, 2, options);
  const pair = await nativeHumanoidPair();
  humanoid.push(nativeHumanoidRate());
  return { one, two, humanoid, pair };
}

// The captured frame as mocon_native sampler-profile reads it.
function writeFrame(c: Captured, options: CharacterOptions, weights: CostWeights): { k: number; count: number } {
  const m = c.frame;
  const count = c.count;
  const S = m.states.length / m.starts;
  const head = [m.starts, count, c.seed, c.target, options.gainScale ?? 1, options.substeps ?? 1,
    weights.pose, weights.root, weights.effector, weights.balance, weights.com, m.qpos.length, m.qvel.length, S];
  const parts = [head, m.qposPrev, m.qpos, m.qvel, m.stepQuats, m.states, m.mean, m.std];
  const all = new Float64Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    all.set(p, at);
    at += p.length;
  }
  mkdirSync(resolve(FRAME_FILE, '..'), { recursive: true });
  writeFileSync(FRAME_FILE, new Uint8Array(all.buffer));
  return { k: m.starts, count };
}

interface NativeProfile {
  samples_per_second: number;
  samples_per_cpu_second: number;
  profiled_seconds: number;
  samples: number;
  mean_cost: number;
  finite: number;
  phases: Record<'draw' | 'load' | 'pd' | 'step' | 'cost' | 'keep', number>;
  mujoco: Record<'step' | 'forward' | 'kinematics' | 'inertia' | 'collision' | 'make_constraint' | 'project_constraint' | 'velocity' | 'actuation' | 'acceleration' | 'solve', number>;
  contacts: { world: number; self: number; self_pairs: Record<string, number> };
}

const nativeProfile = (args: string[] = []): NativeProfile =>
  JSON.parse(execFileSync(NATIVE, ['sampler-profile', FRAME_FILE, ...args], { encoding: 'utf8' }));

/** The captured frame's samples through the wasm build, and what one run message's start states cost it. */
function wasmFrame(core: Core, c: Captured, options: CharacterOptions, weights: CostWeights): { rate: number; setStartsMs: number; cloneMs: number; mergeMs: number } {
  const m = c.frame;
  const { count, keep } = c;
  const ch = core.buildCharacter(undefined, options);
  const s = ch.sampler(m.starts, keep);
  ch.free();
  s.setWeights(weights);
  s.setReference(m.qposPrev, m.qpos, m.qvel, m.stepQuats);
  const t0 = performance.now();
  const reps = 20;
  for (let i = 0; i < reps; i++) s.setStarts(m.starts, m.states, m.mean, m.std);
  const setStartsMs = (performance.now() - t0) / reps;
  let rate = 0;
  let records: Float64Array = new Float64Array(0);
  for (let r = 0; r < 3; r++) {
    const a = performance.now();
    const out = s.run(c.seed, c.target, 0, count, keep);
    rate = Math.max(rate, count / ((performance.now() - a) / 1000));
    records = out.records;
  }
  s.free();
  const c0 = performance.now();
  for (let i = 0; i < reps; i++) structuredClone(m);
  const cloneMs = (performance.now() - c0) / reps;
  // the tracker's merge: all kept records of the frame sorted, the best K copied out
  const rs = records.length / Math.max(1, Math.min(count, keep));
  const pooled: Float64Array[] = [];
  for (let i = 0; i < records.length / rs; i++) pooled.push(records.subarray(i * rs, (i + 1) * rs));
  const g0 = performance.now();
  for (let i = 0; i < reps; i++) {
    const p = [...pooled].sort((a, b) => a[RECORD.cost] - b[RECORD.cost] || a[RECORD.sample] - b[RECORD.sample]);
    p.slice(0, keep).map((r) => r.slice());
  }
  const mergeMs = (performance.now() - g0) / reps;
  return { rate, setStartsMs, cloneMs, mergeMs };
}

const pct = (x: number, total: number): string => `${((100 * x) / total).toFixed(1)} %`;
const us = (seconds: number, samples: number): string => ((1e6 * seconds) / samples).toFixed(0);
const fmt = (n: number): string => Math.round(n).toLocaleString('en-US');

/** Native variants of the profiled frame: options of mocon_native sampler-profile. */
// Each variant is the tracked character's options (nativeArgs) with these on top.
const VARIANTS: { what: string; args: string[] }[] = [
  { what: "2 MuJoCo steps of 1/480 s per control step (Table 2's, the default before 2026-12-20)", args: ['--substeps', '2'] },
  { what: "Kd as MuJoCo's joint damping (a second factorisation a step; the default before 2026-12-25)", args: ['--no-damping-in-mass'] },
  { what: "PGS 10 iterations (Table 2's; the default before 2026-12-25)", args: ['--iterations', '10'] },
  { what: "Kd as MuJoCo's joint damping, PGS 10 iterations (the character before 2026-12-25)", args: ['--no-damping-in-mass', '--iterations', '10'] },
  { what: 'PGS tolerance 1e-4', args: ['--tolerance', '1e-4'] },
  { what: 'no self-contacts (the body against the floor only)', args: ['--no-self-contacts'] },
];

const VARIANT_ROUNDS = 5;

/**
 * The variants' speed on the profiled frame, each the best of VARIANT_ROUNDS
 * rounds taken in turn (variant 1, 2, …, 1, 2, …): this machine's speed
 * drifts by tens of per cent within a minute, so one variant's rounds in a
 * row would measure the drift.
 */
function variantRates(variants: { what: string; args: string[] }[], tracked: string[]): ({ what: string } & { p: NativeProfile })[] {
  const best: (NativeProfile | null)[] = variants.map(() => null);
  for (let r = 0; r < VARIANT_ROUNDS; r++) {
    variants.forEach((v, i) => {
      const p = nativeProfile([...tracked, ...v.args, '--rounds', '1']);
      const b = best[i];
      best[i] = b === null ? p : {
        ...b,
        samples_per_second: Math.max(b.samples_per_second, p.samples_per_second),
        samples_per_cpu_second: Math.max(b.samples_per_cpu_second, p.samples_per_cpu_second),
      };
    });
  }
  return variants.map((v, i) => ({ what: v.what, p: best[i]! }));
}

/** The tracked character's options as mocon_native sampler-profile arguments. */
function nativeArgs(o: CharacterOptions): string[] {
  return ['--substeps', String(o.substeps ?? 1), '--iterations', String(o.solverIterations ?? 10), o.dampingInMass ? '--damping-in-mass' : '--no-damping-in-mass',
    ...(o.selfContacts === false ? ['--no-self-contacts'] : [])];
}

/** The --profile section of docs/benchmarks.md. */
export async function profileLines(core: Core, command: string): Promise<string[]> {
  const { options, weights } = trackControl();
  // Table 2's two steps and the character before 2026-12-25 first, on one worker, for the ratios of the changes
  const table2 = await trackRate(core, 1, { ...options, substeps: 2 });
  const before = await trackRate(core, 1, { ...options, dampingInMass: false, solverIterations: 10 });
  const { one, two, humanoid, pair } = await trackingRates(core, options);
  const t = one.traffic;
  const frames = one.framesPerSecond * one.seconds;
  const overhead = one.seconds - t.workerSeconds;
  if (!t.captured) throw new Error(`bench --profile: the run did not sample frame ${PROFILE_FRAME}`);
  const { k, count } = writeFrame(t.captured, options, weights);
  const tracked = nativeArgs(options);
  const base = nativeProfile([...tracked, '--rounds', '3']);
  const wasm = wasmFrame(core, t.captured, options, weights);
  const variants = variantRates([{ what: `as tracked (${steppingSummary(options)})`, args: [] }, ...VARIANTS], tracked);
  const h = bestRate(humanoid);
  const ph = base.phases;
  const total = ph.draw + ph.load + ph.pd + ph.step + ph.cost + ph.keep;
  const mj = base.mujoco;
  const integrate = mj.step - mj.forward;
  const selfPairs = Object.entries(base.contacts.self_pairs).sort((a, b) => b[1] - a[1]);
  const msgsPerFrame = (t.frames + t.runs) / frames;
  return [
    '<!-- profile:begin (scripts/bench.ts --profile) -->',
    '## Profile of real tracking',
    '',
    `Made by \`${command}\` on ${new Date().toISOString().slice(0, 10)}: the run of \`${TRACK_COMMAND}\` (N = ${TRACK_RUN.samples}, K = ${k}),`,
    `its frame ${PROFILE_FRAME} written out and replayed (${fmt(count)} samples from its ${k} start states) in the native build with`,
    'MuJoCo\'s phase timers (`mocon_native sampler-profile`) and in the wasm build.',
    '',
    '### Tracking against the bench',
    '',
    '| what | value |',
    '|---|---:|',
    `| native bare \`humanoid.xml\` steps/s (before, between, after the runs; best used) | ${humanoid.map((r) => fmt(r.wall)).join(' / ')} |`,
    `| the same per CPU second | ${humanoid.map((r) => fmt(r.cpu)).join(' / ')} |`,
    `| real tracking, 1 worker, samples/s | ${fmt(one.samplesPerSecond)} |`,
    `| real tracking, 1 worker ÷ humanoid steps/s | ${(one.samplesPerSecond / h.wall).toFixed(3)} |`,
    `| the same per CPU second (samples per CPU second of the process ÷ humanoid steps per CPU second) | ${(one.samplesPerCpuSecond / h.cpu).toFixed(3)} |`,
    `| the same with Table 2's 2 MuJoCo steps per control step (run just before), 1 worker, samples/s | ${fmt(table2.samplesPerSecond)} |`,
    `| 1 step ÷ 2 steps, per CPU second | ${(one.samplesPerCpuSecond / table2.samplesPerCpuSecond).toFixed(2)} |`,
    `| the character before 2026-12-25 (Kd as MuJoCo's joint damping, PGS 10 iterations; run just before), 1 worker, samples/s | ${fmt(before.samplesPerSecond)} |`,
    `| today's ÷ that, per CPU second | ${(one.samplesPerCpuSecond / before.samplesPerCpuSecond).toFixed(2)} |`,
    `| real tracking, 2 workers, samples/s | ${fmt(two.samplesPerSecond)} |`,
    `| 2 workers ÷ (2 × 1 worker) | ${(two.samplesPerSecond / (2 * one.samplesPerSecond)).toFixed(2)} |`,
    `| two native humanoid benches at once, steps/s of each ÷ the best alone (the machine's ceiling for the row above) | ${pair.map((r) => (r / h.wall).toFixed(2)).join(' / ')} |`,
    `| same result on 1 and 2 workers | ${one.hash === two.hash ? 'yes' : `no (${one.hash.slice(0, 12)} / ${two.hash.slice(0, 12)})`} |`,
    `| the profiled frame in the wasm build, samples/s (one thread, no messages) | ${fmt(wasm.rate)} |`,
    `| the profiled frame in the native build, samples/s | ${fmt(base.samples_per_second)} |`,
    `| wasm ÷ native on that frame | ${(wasm.rate / base.samples_per_second).toFixed(2)} |`,
    `| the profiled frame in the native build, samples per CPU second | ${fmt(base.samples_per_cpu_second)} |`,
    '',
    '### Where a sample\'s time goes (native, the profiled frame)',
    '',
    `Per sample, µs, and share of the profiled run (${us(base.profiled_seconds, base.samples)} µs a sample with the timers on, ` +
      `against ${us(1 / base.samples_per_second, 1)} µs without).`,
    '',
    '| phase | µs a sample | share |',
    '|---|---:|---:|',
    `| draw the offset (normals, clamp, quaternions) | ${us(ph.draw, base.samples)} | ${pct(ph.draw, total)} |`,
    `| load the start state | ${us(ph.load, base.samples)} | ${pct(ph.load, total)} |`,
    `| PD targets and torques (8 control steps) | ${us(ph.pd, base.samples)} | ${pct(ph.pd, total)} |`,
    `| \`mj_step\` (${8 * (options.substeps ?? 1)} of them) | ${us(ph.step, base.samples)} | ${pct(ph.step, total)} |`,
    `| &nbsp;&nbsp;kinematics, CoM | ${us(mj.kinematics, base.samples)} | ${pct(mj.kinematics, total)} |`,
    `| &nbsp;&nbsp;inertia: CRB and mass-matrix factorisation | ${us(mj.inertia, base.samples)} | ${pct(mj.inertia, total)} |`,
    `| &nbsp;&nbsp;collision detection | ${us(mj.collision, base.samples)} | ${pct(mj.collision, total)} |`,
    `| &nbsp;&nbsp;making and projecting constraints | ${us(mj.make_constraint + mj.project_constraint, base.samples)} | ${pct(mj.make_constraint + mj.project_constraint, total)} |`,
    `| &nbsp;&nbsp;velocity, actuation, acceleration | ${us(mj.velocity + mj.actuation + mj.acceleration, base.samples)} | ${pct(mj.velocity + mj.actuation + mj.acceleration, total)} |`,
    `| &nbsp;&nbsp;constraint solve (PGS) | ${us(mj.solve, base.samples)} | ${pct(mj.solve, total)} |`,
    `| &nbsp;&nbsp;integration${options.dampingInMass ? '' : " (MuJoCo's implicit damping: a second factorisation)"} and checks | ${us(integrate, base.samples)} | ${pct(integrate, total)} |`,
    `| instability check and tracking cost | ${us(ph.cost, base.samples)} | ${pct(ph.cost, total)} |`,
    `| records and the best-K list | ${us(ph.keep, base.samples)} | ${pct(ph.keep, total)} |`,
    '',
    `Contacts at the end of a sample: ${(base.contacts.world / base.samples).toFixed(1)} with the floor, ${(base.contacts.self / base.samples).toFixed(2)} between the body's own links` +
      (selfPairs.length ? ` (${selfPairs.slice(0, 6).map(([p, n]) => `${p} ${(n / base.samples).toFixed(2)}`).join(', ')})` : '') + '.',
    '',
    '### Per frame in TypeScript (1 worker)',
    '',
    '| what | value |',
    '|---|---:|',
    `| frame, ms (wall) | ${((1000 * one.seconds) / frames).toFixed(0)} |`,
    `| of it in the worker (reference, start states, samples), ms | ${((1000 * t.workerSeconds) / frames).toFixed(0)} |`,
    `| the rest (messages, merging, the tracker), ms | ${((1000 * overhead) / frames).toFixed(1)} (${pct(overhead, one.seconds)}) |`,
    `| messages per frame into the worker (frame + batches) | ${msgsPerFrame.toFixed(1)} |`,
    `| doubles per frame into the workers / back | ${fmt(t.doublesIn / frames)} / ${fmt(t.doublesOut / frames)} |`,
    `| postMessage of those, ms per frame | ${((1000 * t.postSeconds) / frames).toFixed(2)} |`,
    `| structured clone of one frame message (K = ${k}), ms | ${wasm.cloneMs.toFixed(2)} |`,
    `| setStarts of K = ${k} states in the worker, ms | ${wasm.setStartsMs.toFixed(2)} |`,
    `| merge: sort the kept records, copy the best K, ms | ${wasm.mergeMs.toFixed(2)} |`,
    `| start states whose pelvis was already ${FALL_DROP} m below the reference's (an early stop's only candidates) | ${t.fallenStarts} of ${fmt(t.starts)} |`,
    '',
    '### Cheaper steps on the profiled frame (native)',
    '',
    'Speed only; what they do to tracking is in docs/experiments/2026-12-20-cheaper-steps.md and docs/experiments/2026-12-25-kd-in-the-mass.md.',
    '',
    `Best of ${VARIANT_ROUNDS} rounds per variant, the variants taken in turn.`,
    '',
    '| variant | samples/s | samples per CPU second | × as tracked (CPU) | mean cost of the frame\'s samples |',
    '|---|---:|---:|---:|---:|',
    ...variants.map((v) => `| ${v.what} | ${fmt(v.p.samples_per_second)} | ${fmt(v.p.samples_per_cpu_second)} | ${(v.p.samples_per_cpu_second / variants[0].p.samples_per_cpu_second).toFixed(2)} | ${v.p.mean_cost.toFixed(2)} |`),
    '<!-- profile:end -->',
  ];
}
