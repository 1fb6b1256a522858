// Tracking in the browser (tracker worker + nested sampler workers) gives the
// same result hash as the Node CLI for the same inputs.
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { expect, test } from '@playwright/test';

const settings = { samples: '48', saved: '6', seed: '11', frames: '0:5' };

function cliHash(): string {
  const out = join(mkdtempSync(join(tmpdir(), 'mocon-e2e-')), 'cli.npz');
  const r = spawnSync('node', [resolve('bin/mocon.js'), 'track', 'demo', '--out', out, '--quiet',
    '--samples', settings.samples, '--saved', settings.saved, '--seed', settings.seed, '--frames', settings.frames], { encoding: 'utf8' });
  const m = /result hash ([0-9a-f]{64})/.exec(r.stderr);
  if (!m) throw new Error(`the CLI printed no hash (exit ${r.status}): ${r.stderr}`);
  return m[1];
}

test('a short demo track in the browser matches the Node CLI bit for bit', async ({ page }) => {
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });

  await page.goto('/');
  await page.fill('#track-samples', settings.samples);
  await page.fill('#track-saved', settings.saved);
  await page.fill('#track-seed', settings.seed);
  await page.fill('#track-frames', settings.frames);
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 60_000 });
  await expect(page.locator('#track-status')).toHaveText(/success: 6 frames/);
  expect(problems).toEqual([]);
  expect(await page.locator('#track-hash').textContent()).toBe(cliHash());
});
