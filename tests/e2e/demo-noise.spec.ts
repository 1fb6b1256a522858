// "test with noise": the demo perturbed in the page is the demo `mocon
// perturb demo` writes (same reference hash), its run is `mocon track`'s of
// that file (same result hash), and the link carries the level (noise=).
// "Clean input" cleans it as `mocon track --smooth` does (same hashes), the
// ghost showing the cleaned motion, and the link carries it (smooth=).
import { spawnSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { expect, test } from '@playwright/test';

import { expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems, type CliSummary } from './helpers';

const settings = { samples: '32', saved: '4', seed: '2', frames: '0:5' };

function cli(...args: string[]): string {
  const r = spawnSync('node', [resolve('bin/mocon.js'), ...args], { encoding: 'utf8', maxBuffer: 64 * 1024 * 1024 });
  if (r.status !== 0 && r.status !== 3) throw new Error(`mocon ${args[0]} failed (exit ${r.status}): ${r.stderr}`);
  return r.stdout;
}

/** `mocon perturb demo` at this level (the app's seed, 1), then `mocon track` of the file with the settings. */
function cliNoisyDemo(level: number, smooth = 'off'): CliSummary {
  const dir = mkdtempSync(join(tmpdir(), 'mocon-e2e-noise-'));
  const noisy = join(dir, 'demo-noisy.json');
  cli('perturb', 'demo', noisy, '--level', String(level), '--seed', '1');
  const out = cli('track', noisy, '--out', join(dir, 'out.npz'), '--quiet', '--json',
    '--samples', settings.samples, '--saved', settings.saved, '--seed', settings.seed, '--frames', settings.frames, '--smooth', smooth);
  return JSON.parse(out.trim().split('\n').pop()!) as CliSummary;
}

test('noise 2: the reference and the run of mocon perturb demo + mocon track; the link keeps the level', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliNoisyDemo(2);
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#demo-noise')).toHaveValue('0');
  const clean = await page.locator('#reference-hash').textContent();
  expect(await page.locator('#share-url').inputValue()).not.toContain('noise=');
  await page.selectOption('#demo-noise', '2');
  await expect(page.locator('#motion-name')).toHaveText('demo (noise 2)', { timeout: 20_000 });
  await expect(page.locator('#reference-hash')).toHaveText(expected.referenceHash);
  expect(expected.referenceHash).not.toBe(clean);
  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expectResultHash(page, expected.resultHash);
  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('noise=2');
  expect(problems).toEqual([]);
  await expectLinkReproduces(context, link, expected.resultHash, async (fresh) => {
    await expect(fresh.locator('#demo-noise')).toHaveValue('2');
    await expect(fresh.locator('#motion-name')).toHaveText('demo (noise 2)', { timeout: 20_000 });
  });
});

test('noise 2 cleaned: the reference and the run of mocon track --smooth on; the link keeps the cleaning', async ({ page, context }) => {
  test.setTimeout(240_000);
  const noisy = cliNoisyDemo(2);
  const expected = cliNoisyDemo(2, 'on');
  expect(expected.referenceHash).not.toBe(noisy.referenceHash);
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-smooth')).toHaveValue('off');
  await page.selectOption('#demo-noise', '2');
  await expect(page.locator('#reference-hash')).toHaveText(noisy.referenceHash, { timeout: 20_000 });
  // picking the cleaning reads the motion again: the ghost is the cleaned motion
  await page.selectOption('#track-smooth', 'on');
  await expect(page.locator('#reference-hash')).toHaveText(expected.referenceHash, { timeout: 20_000 });
  await expect(page.locator('#motion-notes-list')).toContainText('cleaned before tracking');
  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expectResultHash(page, expected.resultHash);
  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('smooth=on');
  expect(problems).toEqual([]);
  await expectLinkReproduces(context, link, expected.resultHash, async (fresh) => {
    await expect(fresh.locator('#track-smooth')).toHaveValue('on');
  });
});
