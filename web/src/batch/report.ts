// Merges the sidecars of a batch directory (written by any number of
// processes and machines) into one report: per-item table, success rates,
// frame-weighted mean metrics, throughput.
import { readdirSync } from 'node:fs';
import { join } from 'node:path';

import { successRate, type SuccessRate } from '../metrics/index';
import type { Manifest } from './manifest';
import { canonicalJson, isTemporary, readSidecar, SIDECAR_SUFFIX, type Sidecar } from './sidecar';

export interface BatchReport {
  dir: string;
  items: Sidecar[];
  /** sidecars that could not be read, with the reason */
  unreadable: { file: string; error: string }[];
  /** temporary files: runs in progress, or killed on another host */
  temporaries: number;
  /** distinct (settings, engine) keys among the items: more than one means a mixed directory */
  keys: number;
  tracked: number;
  errors: number;
  /** tracked / items */
  completion: SuccessRate | null;
  /** tracker success (no failed frame) among the tracked */
  success: SuccessRate | null;
  /** the shared metrics' run outcome (PHC fall criterion) among the tracked with metrics */
  frames: number;
  /** seconds of motion at 30 Hz */
  motionSeconds: number;
  /** tracker seconds summed over items, and wall seconds per item summed */
  trackerSeconds: number;
  itemSeconds: number;
  samplesEvaluated: number;
  /** CPU seconds of the processes over the tracked items (all threads) */
  cpuSeconds: number;
  /** frames per CPU-second: the per-core figure, whatever the load and the worker count */
  framesPerCpuSecond: number | null;
  /** per process: frames per tracker second, samples per tracker second */
  framesPerSecond: number | null;
  samplesPerSecond: number | null;
  /** all processes together: frames / (last finish − first start) */
  wallFramesPerSecond: number | null;
  processes: number;
  hosts: number;
  /** frame-weighted means over items with metrics */
  mean: {
    mpjpeMm: number; paMpjpeMm: number; globalMpjpeMm: number;
    penetrationMeanMm: { input: number; output: number }; skatingRatio: { input: number | null; output: number | null };
  } | null;
  /** with a manifest: inputs that have no sidecar yet, and sidecars the manifest does not list */
  pending: string[] | null;
  extra: string[] | null;
}

function weightedMean(items: Sidecar[], f: (s: Sidecar) => number | null): number | null {
  let sum = 0;
  let w = 0;
  for (const s of items) {
    const v = f(s);
    if (v === null || !Number.isFinite(v)) continue;
    sum += v * s.frames;
    w += s.frames;
  }
  return w > 0 ? sum / w : null;
}

const rate = (flags: boolean[]): SuccessRate | null => (flags.length ? successRate(flags) : null);

export function batchReport(dir: string, manifest: Manifest | null = null): BatchReport {
  const files = readdirSync(dir).sort();
  const items: Sidecar[] = [];
  const unreadable: BatchReport['unreadable'] = [];
  for (const f of files) {
    if (!f.endsWith(SIDECAR_SUFFIX) || isTemporary(f)) continue;
    try {
      const s = readSidecar(join(dir, f));
      if (s) items.push(s);
    } catch (e) {
      unreadable.push({ file: f, error: (e as Error).message });
    }
  }
  items.sort((a, b) => (a.input < b.input ? -1 : a.input > b.input ? 1 : 0));
  const tracked = items.filter((s) => s.status === 'tracked');
  const withMetrics = tracked.filter((s) => s.metrics !== null);
  const frames = tracked.reduce((a, s) => a + s.frames, 0);
  const trackerSeconds = tracked.reduce((a, s) => a + s.seconds, 0);
  const samplesEvaluated = tracked.reduce((a, s) => a + s.samplesEvaluated, 0);
  const cpuSeconds = tracked.reduce((a, s) => a + s.cpuSeconds, 0);
  const starts = tracked.map((s) => Date.parse(s.startedAt)).filter(Number.isFinite);
  const ends = tracked.map((s) => Date.parse(s.finishedAt)).filter(Number.isFinite);
  const wall = starts.length ? (Math.max(...ends) - Math.min(...starts)) / 1000 : 0;
  const m = (f: (s: Sidecar) => number | null) => weightedMean(withMetrics, f);
  let pending: string[] | null = null;
  let extra: string[] | null = null;
  if (manifest) {
    const have = new Set(items.map((s) => s.input));
    const listed = new Set(manifest.entries.map((e) => e.rel));
    pending = manifest.entries.filter((e) => !have.has(e.rel)).map((e) => e.rel);
    extra = items.filter((s) => !listed.has(s.input)).map((s) => s.input);
  }
  return {
    dir, items, unreadable,
    temporaries: files.filter(isTemporary).length,
    keys: new Set(items.map((s) => canonicalJson({ settings: s.settings, engine: s.engine }))).size,
    tracked: tracked.length,
    errors: items.length - tracked.length,
    completion: rate(items.map((s) => s.status === 'tracked')),
    success: rate(tracked.map((s) => s.success)),
    frames,
    motionSeconds: frames / 30,
    trackerSeconds,
    itemSeconds: items.reduce((a, s) => a + s.wallSeconds, 0),
    samplesEvaluated,
    cpuSeconds,
    framesPerCpuSecond: cpuSeconds > 0 ? frames / cpuSeconds : null,
    framesPerSecond: trackerSeconds > 0 ? frames / trackerSeconds : null,
    samplesPerSecond: trackerSeconds > 0 ? samplesEvaluated / trackerSeconds : null,
    wallFramesPerSecond: wall > 0 ? frames / wall : null,
    processes: new Set(tracked.map((s) => `${s.host}/${s.pid}/${s.shard}`)).size,
    hosts: new Set(tracked.map((s) => s.host)).size,
    mean: withMetrics.length === 0 ? null : {
      mpjpeMm: m((s) => s.metrics!.mpjpeMm)!,
      paMpjpeMm: m((s) => s.metrics!.paMpjpeMm)!,
      globalMpjpeMm: m((s) => s.metrics!.globalMpjpeMm)!,
      penetrationMeanMm: { input: m((s) => s.metrics!.input.penetrationMeanMm)!, output: m((s) => s.metrics!.output.penetrationMeanMm)! },
      skatingRatio: { input: m((s) => s.metrics!.input.skatingRatio), output: m((s) => s.metrics!.output.skatingRatio) },
    },
    pending, extra,
  };
}

const f1 = (v: number | null | undefined, d = 1): string => (v === null || v === undefined || !Number.isFinite(v) ? '–' : v.toFixed(d));
const pct = (r: SuccessRate | null): string =>
  r === null ? '–' : `${r.successes}/${r.trials} (${(100 * r.rate).toFixed(1)} %, 95 % CI ${(100 * r.ci95.low).toFixed(0)}–${(100 * r.ci95.high).toFixed(0)} %)`;
const esc = (s: string): string => s.replace(/\|/g, '\\|').replace(/\n/g, ' ');

/** The report as Markdown: summary lines, then one table row per item. */
export function formatReport(r: BatchReport): string {
  const L: string[] = [];
  L.push(`# Batch report: ${r.dir}`, '');
  L.push(`- items: ${r.items.length} — tracked ${pct(r.completion)}, errors ${r.errors}`);
  L.push(`- success (the one rule: no fall, joints within 0.5 m, never 30 frames off track; docs/metrics.md): ${pct(r.success)}`);
  L.push(`- motion: ${r.frames} frames = ${(r.motionSeconds / 60).toFixed(1)} min at 30 Hz`);
  L.push(`- throughput per process: ${f1(r.framesPerSecond, 2)} frames/s, ${f1(r.samplesPerSecond, 0)} samples/s (tracker time ${r.trackerSeconds.toFixed(1)} s; per item incl. reading, start-up, metrics and writing ${r.itemSeconds.toFixed(1)} s)`);
  L.push(`- per core: ${f1(r.framesPerCpuSecond, 2)} frames per CPU-second (${r.cpuSeconds.toFixed(1)} CPU-s, all threads of the processes, over the tracked items)`);
  L.push(`- throughput, all ${r.processes} process${r.processes === 1 ? '' : 'es'} on ${r.hosts} host${r.hosts === 1 ? '' : 's'} together: ${f1(r.wallFramesPerSecond, 2)} frames/s (first start to last finish)`);
  if (r.mean) {
    L.push(`- mean over frames: MPJPE ${f1(r.mean.mpjpeMm)} mm, PA-MPJPE ${f1(r.mean.paMpjpeMm)} mm, global MPJPE ${f1(r.mean.globalMpjpeMm)} mm; ` +
      `penetration ${f1(r.mean.penetrationMeanMm.input)} → ${f1(r.mean.penetrationMeanMm.output)} mm, skating ${f1(r.mean.skatingRatio.input, 3)} → ${f1(r.mean.skatingRatio.output, 3)} (input → output)`);
  }
  if (r.keys > 1) L.push(`- WARNING: ${r.keys} different settings/engine versions in this directory (see each sidecar's settings and engine)`);
  if (r.temporaries) L.push(`- ${r.temporaries} temporary file${r.temporaries === 1 ? '' : 's'} (a run in progress, or killed on another host; a rerun there removes its own)`);
  for (const u of r.unreadable) L.push(`- unreadable sidecar ${u.file}: ${u.error}`);
  if (r.pending) L.push(`- not done yet (no sidecar): ${r.pending.length}${r.pending.length ? ': ' + r.pending.slice(0, 20).join(', ') + (r.pending.length > 20 ? ', …' : '') : ''}`);
  if (r.extra?.length) L.push(`- not in the manifest: ${r.extra.length}: ${r.extra.slice(0, 20).join(', ')}${r.extra.length > 20 ? ', …' : ''}`);
  L.push('');
  L.push('| input | status | frames | failed frames | MPJPE mm | PA-MPJPE mm | penetration mm in → out | skating in → out | tracker s | frames/s | result hash |');
  L.push('|---|---|--:|--:|--:|--:|--:|--:|--:|--:|---|');
  for (const s of r.items) {
    const m = s.metrics;
    const status = s.status === 'error' ? `error: ${esc(s.error ?? '')}` : s.success ? 'success' : 'tracked, failures';
    L.push(`| ${esc(s.input)} | ${status} | ${s.frames} | ${s.failedFrames.length} | ${f1(m?.mpjpeMm)} | ${f1(m?.paMpjpeMm)} | ` +
      `${m ? `${f1(m.input.penetrationMeanMm)} → ${f1(m.output.penetrationMeanMm)}` : '–'} | ` +
      `${m ? `${f1(m.input.skatingRatio, 3)} → ${f1(m.output.skatingRatio, 3)}` : '–'} | ${s.status === 'tracked' ? s.seconds.toFixed(1) : '–'} | ` +
      `${s.status === 'tracked' && s.seconds > 0 ? (s.frames / s.seconds).toFixed(2) : '–'} | ${s.resultHash ? s.resultHash.slice(0, 12) : '–'} |`);
  }
  return L.join('\n') + '\n';
}
