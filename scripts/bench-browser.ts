// Chromium against Node for npm run bench -- --browser: the same run
// (robust mode, prior off, lineage 0.9, the demo's first frames) tracked by
// the page with 1 and 2 sampler workers while its 3D view renders, and by
// Node on 2 workers; frames/s of each and whether the result hashes agree.
// The page decides its worker count from navigator.hardwareConcurrency
// (web/src/main.ts, samplerWorkers: as many as cores up to 2, then one core
// left to the page); here it is set per run so both counts are measured on
// this machine. Debian's Chromium through playwright-core,
// the production build served by `vite preview` on a port of its own.
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { resolve } from 'node:path';

import { chromium, type Browser } from 'playwright-core';

import type { Core } from '../web/src/engine/core';
import { repoRoot } from '../web/src/engine/load-node';
import { underMode } from '../web/src/tracking/modes';
import { spawnNodeWorker } from '../web/src/tracking/pool-node';
import { trackMotion } from '../web/src/tracking/session';
import { resultHash } from '../web/src/tracking/tracker';
import { demo, TRACK_RUN } from './bench-profile';

const PORT = 4273;
const DIST = resolve(repoRoot, '.cache/bench/dist');
// the run of the other tracking figures (bench-profile.ts): 2 s of the demo, long
// enough that the renders at its start and end are not most of the page's work
const RUN = { samples: TRACK_RUN.samples, saved: 400, seed: TRACK_RUN.seed, frames: TRACK_RUN.frames, lineage: TRACK_RUN.lineage };
export const BROWSER_RUN = `the demo, frames ${RUN.frames[0]}:${RUN.frames[1]}, robust mode, N = ${RUN.samples}, K = ${RUN.saved}, prior off, lineage ${RUN.lineage}, seed ${RUN.seed}`;

export interface BrowserRate {
  /** sampler workers the page started, or Node's */
  workers: number;
  host: 'chromium' | 'node';
  seconds: number;
  framesPerSecond: number;
  hash: string;
  /** the page's long tasks during the run (Chromium only): how many, the longest, ms */
  longTasks?: { count: number; maxMs: number };
  /** renders of the 3D view during the run (Chromium only) */
  renders?: number;
}

async function serve(): Promise<ChildProcess> {
  const built = spawnSync('npx', ['vite', 'build', '--outDir', DIST, '--emptyOutDir', '--logLevel', 'warn'], { cwd: repoRoot, encoding: 'utf8' });
  if (built.status !== 0) throw new Error(`vite build failed: ${built.stderr}`);
  // vite's own script under this node, not through npx: killing npx left its
  // vite child serving the port, and the next run (or the browser tests) found it taken
  const vite = resolve(repoRoot, 'node_modules/vite/bin/vite.js');
  const server = spawn(process.execPath, [vite, 'preview', '--outDir', DIST, '--host', '127.0.0.1', '--port', String(PORT), '--strictPort'], { cwd: repoRoot, stdio: 'ignore' });
  for (let i = 0; i < 100; i++) {
    try {
      if ((await fetch(`http://127.0.0.1:${PORT}/`)).ok) return server;
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  server.kill();
  throw new Error(`vite preview did not answer on port ${PORT}`);
}

async function pageRun(browser: Browser, workers: number): Promise<BrowserRate> {
  const context = await browser.newContext({ viewport: { width: 1200, height: 800 } });
  try {
    const page = await context.newPage();
    // samplerWorkers() starts as many workers as there are cores, up to 2
    // as text: tsx compiles functions with name helpers the page does not have
    await page.addInitScript(`
      Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: function () { return ${workers}; } });
      window.longTasks = [];
      new PerformanceObserver(function (list) {
        for (const e of list.getEntries()) window.longTasks.push({ start: e.startTime, duration: e.duration });
      }).observe({ type: 'longtask', buffered: true });
    `);
    await page.goto(`http://127.0.0.1:${PORT}/`);
    await page.locator('#motion-name').filter({ hasText: 'demo' }).waitFor({ timeout: 60_000 });
    await page.selectOption('#track-mode', 'robust');
    await page.fill('#track-samples', String(RUN.samples));
    await page.fill('#track-saved', String(RUN.saved));
    await page.fill('#track-seed', String(RUN.seed));
    await page.fill('#track-frames', `${RUN.frames[0]}:${RUN.frames[1]}`);
    await page.fill('#track-lineage', String(RUN.lineage));
    if (await page.isChecked('#track-prior')) await page.uncheck('#track-prior');
    const t0 = (await page.evaluate('performance.now()')) as number;
    await page.click('#track-start');
    await page.waitForFunction(`/^[0-9a-f]{64}$/.test(document.querySelector('#track-hash')?.textContent ?? '')`, null, { timeout: 1_800_000, polling: 500 });
    const status = (await page.locator('#track-status').textContent()) ?? '';
    const m = /(\d+) frames in ([\d.,]+) s/.exec(status);
    if (!m) throw new Error(`the page's status has no timing: '${status}'`);
    const frames = Number(m[1]);
    const seconds = Number(m[2].replace(/,/g, ''));
    const { tasks, renders, cores } = (await page.evaluate(`({
      tasks: window.longTasks.filter(function (t) { return t.start >= ${t0}; }).map(function (t) { return t.duration; }),
      renders: performance.getEntriesByName('mocon:render').filter(function (e) { return e.startTime >= ${t0}; }).length,
      cores: navigator.hardwareConcurrency,
    })`)) as { tasks: number[]; renders: number; cores: number };
    if (cores !== workers) throw new Error(`the page saw ${cores} cores, not ${workers}`);
    return {
      workers, host: 'chromium', seconds, framesPerSecond: (frames - 1) / seconds, hash: (await page.locator('#track-hash').textContent()) ?? '',
      longTasks: { count: tasks.length, maxMs: Math.max(0, ...tasks) }, renders,
    };
  } finally {
    await context.close();
  }
}

async function nodeRun(core: Core, workers: number): Promise<BrowserRate> {
  const { settings, options, weights } = underMode('robust', {
    samples: RUN.samples, saved: RUN.saved, seed: RUN.seed, first: RUN.frames[0], last: RUN.frames[1], lineage: RUN.lineage,
  });
  const { result } = await trackMotion(core, demo(), spawnNodeWorker, workers, settings, { options, weights });
  return { workers, host: 'node', seconds: result.stats.seconds, framesPerSecond: (result.frames - 1) / result.stats.seconds, hash: await resultHash(result) };
}

const ROUNDS = 3;

/** The faster of two runs of one setting; the hash must be the same. */
function faster(a: BrowserRate | undefined, b: BrowserRate): BrowserRate {
  if (a === undefined) return b;
  if (a.hash !== b.hash) throw new Error(`bench --browser: ${b.host} on ${b.workers} workers gave two hashes (${a.hash.slice(0, 12)}, ${b.hash.slice(0, 12)})`);
  return b.framesPerSecond > a.framesPerSecond ? b : a;
}

/** Chromium with 1 and 2 sampler workers, then Node with 2, in ROUNDS alternating rounds; the best of each. */
export async function browserRates(core: Core): Promise<BrowserRate[]> {
  const server = await serve();
  const browser = await chromium.launch({
    executablePath: process.env.MOCON_CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
  try {
    // this machine's speed drifts by tens of per cent within a minute: rounds in turn, best kept
    let out: BrowserRate[] = [];
    for (let r = 0; r < ROUNDS; r++) {
      const round = [await pageRun(browser, 1), await pageRun(browser, 2), await nodeRun(core, 2)];
      out = round.map((x, i) => faster(out[i], x));
    }
    return out;
  } finally {
    await browser.close();
    server.kill();
  }
}

export function browserLines(rates: BrowserRate[]): string[] {
  const node = rates.find((r) => r.host === 'node')!;
  return [
    `## Chromium against Node (${BROWSER_RUN})`,
    '',
    `The page at 1200 × 800 renders while it tracks (headless Chromium draws WebGL in software, SwiftShader: more CPU than a GPU would take). Best of ${ROUNDS} rounds, the three runs of a round in turn.`,
    '',
    '| where | sampler workers | s | frames/s | ÷ Node on 2 workers | same hash as Node | renders | page long tasks (longest ms) |',
    '|---|---:|---:|---:|---:|---|---:|---|',
    ...rates.map((r) => `| ${r.host === 'node' ? 'Node' : 'Chromium'} | ${r.workers} | ${r.seconds.toFixed(1)} | ${r.framesPerSecond.toFixed(2)} | ${(r.framesPerSecond / node.framesPerSecond).toFixed(2)} | ${r.hash === node.hash ? 'yes' : 'no'} | ${r.renders ?? '–'} | ${r.longTasks ? `${r.longTasks.count} (${r.longTasks.maxMs.toFixed(0)})` : '–'} |`),
    '',
  ];
}
