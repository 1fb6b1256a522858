// Shared pieces of the browser suites: the CLI's hash for the same inputs,
// console/page errors, and PNG statistics decoded by the page itself.
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import type { Page } from '@playwright/test';

export interface TrackInputs {
  samples: string;
  saved: string;
  seed: string;
  frames: string;
}

/** `mocon track demo …` with these settings: the result hash it prints. */
export function cliDemoHash(s: TrackInputs): string {
  const out = join(mkdtempSync(join(tmpdir(), 'mocon-e2e-')), 'cli.npz');
  const r = spawnSync('node', [resolve('bin/mocon.js'), 'track', 'demo', '--out', out, '--quiet',
    '--samples', s.samples, '--saved', s.saved, '--seed', s.seed, '--frames', s.frames], { encoding: 'utf8' });
  const m = /result hash ([0-9a-f]{64})/.exec(r.stderr);
  if (!m) throw new Error(`the CLI printed no hash (exit ${r.status}): ${r.stderr}`);
  return m[1];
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

/**
 * Decodes a PNG with the page's own image decoder: mean per-channel variance
 * of its RGB values, and the fraction of clearly blue (character) pixels.
 */
export async function pngStats(page: Page, png: Buffer): Promise<{ variance: number; characterFraction: number; width: number; height: number }> {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.naturalWidth, img.naturalHeight);
    const ctx = c.getContext('2d')!;
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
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
      const n = px.length / 4;
      variance += s2 / n - (s / n) ** 2;
    }
    return { variance: variance / 3, characterFraction: blue / (px.length / 4), width: c.width, height: c.height };
  }, png.toString('base64'));
}
