// Shared pieces of the browser suites: the CLI's summary and hash for the same inputs,
// filling the track form, a shared link reopened in a fresh page,
// console/page errors, and PNG statistics decoded by the page itself.
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { expect, type BrowserContext, type Page } from '@playwright/test';

import type { RunSummary } from '../../web/src/tracking/summary';

export interface TrackInputs {
  samples: string;
  saved: string;
  seed: string;
  frames: string;
}

/** What `mocon track demo … --json` prints on stdout (web/src/cli/track.ts): the run's summary and how it ran. */
export type CliSummary = RunSummary & {
  mode: string;
  sampling: string;
  settings: { samples: number; saved: number; seed: number; first: number; last: number | null; lineage: number; floor: string };
  resultHash: string;
  referenceHash: string;
};

/**
 * `mocon track demo --quiet --json --out TMP` with these options and no
 * others (the CLI's defaults for the rest): its JSON summary. A run that
 * fails still prints one (exit 3); anything else is an error.
 */
export function cliDemoRun(options: string[]): CliSummary {
  const out = join(mkdtempSync(join(tmpdir(), 'mocon-e2e-')), 'cli.npz');
  const r = spawnSync('node', [resolve('bin/mocon.js'), 'track', 'demo', '--out', out, '--quiet', '--json', ...options],
    { encoding: 'utf8', maxBuffer: 64 * 1024 * 1024 });
  const line = r.stdout.trim().split('\n').pop() ?? '';
  if (!line.startsWith('{') || (r.status !== 0 && r.status !== 3)) throw new Error(`the CLI printed no summary (exit ${r.status}): ${r.stderr}`);
  const summary = JSON.parse(line) as CliSummary;
  if (!/^[0-9a-f]{64}$/.test(summary.resultHash)) throw new Error(`the CLI's summary has no result hash: ${line}`);
  return summary;
}

/** `mocon track demo …` with these settings (and `extra` options, e.g. a scene): the result hash it prints. */
export function cliDemoHash(s: TrackInputs, extra: string[] = []): string {
  return cliDemoRun(['--samples', s.samples, '--saved', s.saved, '--seed', s.seed, '--frames', s.frames, ...extra]).resultHash;
}

/** Fills the track form's samples, saved states, seed and frames. */
export async function fillTrackForm(page: Page, s: TrackInputs): Promise<void> {
  await page.fill('#track-samples', s.samples);
  await page.fill('#track-saved', s.saved);
  await page.fill('#track-seed', s.seed);
  await page.fill('#track-frames', s.frames);
}

/** Waits (up to `timeout` ms) for the run's result hash and checks it is `expected`. */
export async function expectResultHash(page: Page, expected: string, timeout = 120_000): Promise<void> {
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout });
  expect(await page.locator('#track-hash').textContent()).toBe(expected);
}

/**
 * Opens the page's shared link in a fresh page: `restored` checks the form
 * it shows, then the run the link starts must give `expected`, with no
 * console or page error.
 */
export async function expectLinkReproduces(
  context: BrowserContext, link: string, expected: string, restored: (fresh: Page) => Promise<void>,
): Promise<void> {
  const fresh = await context.newPage();
  const problems = watchProblems(fresh);
  await fresh.goto(link);
  await restored(fresh);
  await expectResultHash(fresh, expected);
  expect(problems).toEqual([]);
}

/** Collects console errors and uncaught page errors from now on. */
export function watchProblems(page: Page): string[] {
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(e.message));
  return problems;
}

interface PngStats { variance: number; characterFraction: number; width: number; height: number }

/**
 * Decodes PNGs with the page's own image decoder and measures them: for one,
 * the mean per-channel variance of its RGB values and the fraction of
 * clearly blue (character) pixels; for two of the same size, the fraction of
 * pixels whose colour differs by more than `threshold` in some channel.
 */
async function measurePngs(page: Page, pngs: Buffer[], threshold: number): Promise<{ stats: PngStats; diff: number }> {
  return page.evaluate(async ([encoded, t]) => {
    const decoded = await Promise.all((encoded as string[]).map(async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = new OffscreenCanvas(img.naturalWidth, img.naturalHeight);
      const ctx = c.getContext('2d')!;
      ctx.drawImage(img, 0, 0);
      return { px: ctx.getImageData(0, 0, c.width, c.height).data, width: c.width, height: c.height };
    }));
    const { px, width, height } = decoded[0];
    const n = px.length / 4;
    let blue = 0;
    for (let i = 0; i < px.length; i += 4) if (px[i + 2] - px[i] > 50) blue++;
    let variance = 0;
    for (let ch = 0; ch < 3; ch++) {
      let s = 0;
      let s2 = 0;
      for (let i = ch; i < px.length; i += 4) {
        s += px[i];
        s2 += px[i] * px[i];
      }
      variance += s2 / n - (s / n) ** 2;
    }
    let diff = 0;
    const other = decoded[1]?.px;
    if (other) {
      if (other.length !== px.length) throw new Error(`pngDiff: sizes differ (${n} vs ${other.length / 4} pixels)`);
      for (let i = 0; i < px.length; i += 4) {
        if (Math.max(Math.abs(px[i] - other[i]), Math.abs(px[i + 1] - other[i + 1]), Math.abs(px[i + 2] - other[i + 2])) > (t as number)) diff++;
      }
    }
    return { stats: { variance: variance / 3, characterFraction: blue / n, width, height }, diff: diff / n };
  }, [pngs.map((b) => b.toString('base64')), threshold] as const);
}

export async function pngStats(page: Page, png: Buffer): Promise<PngStats> {
  return (await measurePngs(page, [png], 0)).stats;
}

/** Fraction of pixels whose colour differs by more than `threshold` (0–255, max over RGB) between two same-size PNGs. */
export async function pngDiff(page: Page, a: Buffer, b: Buffer, threshold = 24): Promise<number> {
  return (await measurePngs(page, [a, b], threshold)).diff;
}

/** Drops one file on the page the way a browser does: a DragEvent carrying a DataTransfer. */
export async function dropFile(page: Page, name: string, content: string | Uint8Array): Promise<void> {
  const b64 = Buffer.from(content).toString('base64');
  await page.evaluate(([n, data]) => {
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], n, { type: 'application/octet-stream' }));
    for (const type of ['dragenter', 'dragover', 'drop']) {
      document.body.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, [name, b64]);
}

/** The first `frames` frames of a BVH file (its hierarchy unchanged): a short clip for quick tests and links. */
export function bvhHead(bvh: string, frames: number): string {
  const [head, motion] = bvh.split(/^MOTION\s*$/m);
  const lines = motion.trim().split('\n');
  const frameTime = lines.find((l) => l.startsWith('Frame Time'))!;
  const data = lines.filter((l) => /^[-\d]/.test(l.trim())).slice(0, frames);
  return `${head}MOTION\nFrames: ${data.length}\n${frameTime}\n${data.join('\n')}\n`;
}

/**
 * Waits until the render worker has drawn every change the page sent it
 * (the view's data-settled), then two more page frames for the compositor.
 */
export async function viewSettled(page: Page): Promise<void> {
  await expect(page.locator('#view')).toHaveAttribute('data-settled', 'true', { timeout: 20_000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/** Whether the render worker's WebGL context is lost, as it reported with its last frame. */
export async function contextLost(page: Page): Promise<string | null> {
  return page.locator('#view').getAttribute('data-context-lost');
}

/** Hides the panels for a frame so a canvas screenshot shows the scene alone; returns the PNG. */
export async function canvasStill(page: Page, path?: string): Promise<Buffer> {
  const ids = ['panel', 'results', 'timeline', 'cost-legend'];
  await page.evaluate((list) => list.forEach((id) => (document.getElementById(id)!.style.visibility = 'hidden')), ids);
  await viewSettled(page);
  const shot = await page.locator('#view canvas').screenshot({ path });
  await page.evaluate((list) => list.forEach((id) => (document.getElementById(id)!.style.visibility = '')), ids);
  return shot;
}
