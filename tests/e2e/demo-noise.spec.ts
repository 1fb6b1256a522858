// "test with noise": the demo perturbed in the page is the demo `mocon
// perturb demo` writes (same reference hash), its run is `mocon track`'s of
// that file (same result hash), and the link carries the level (noise=).
// By default ("Clean input: when shaky") the page cleans it as `mocon track`
// does by default (--smooth auto: same hashes); "off" tracks it as it is, as
// `mocon track --smooth off` does, the ghost showing the motion tracked; the
// link carries the choice (smooth=).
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
function cliNoisyDemo(level: number, smooth?: 'off' | 'on'): CliSummary {
  const dir = mkdtempSync(join(tmpdir(), 'mocon-e2e-noise-'));
  const noisy = join(dir, 'demo-noisy.json');
  cli('perturb', 'demo', noisy, '--level', String(level), '--seed', '1');
  const out = cli('track', noisy, '--out', join(dir, 'out.npz'), '--quiet', '--json',
    '--samples', settings.samples, '--saved', settings.saved, '--seed', settings.seed, '--frames', settings.frames, ...(smooth ? ['--smooth', smooth] : []));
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

test('noise 2 not cleaned: the reference and the run of mocon track --smooth off; the link keeps the choice', async ({ page, context }) => {
  test.setTimeout(240_000);
  const cleaned = cliNoisyDemo(2);
  const expected = cliNoisyDemo(2, 'off');
  expect(expected.referenceHash).not.toBe(cleaned.referenceHash);
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-smooth')).toHaveValue('auto');
  await page.selectOption('#demo-noise', '2');
  await expect(page.locator('#reference-hash')).toHaveText(cleaned.referenceHash, { timeout: 20_000 });
  await expect(page.locator('#motion-notes-list')).toContainText('cleaned before tracking');
  // switching the cleaning off reads the motion again: the ghost is the noisy motion
  await page.selectOption('#track-smooth', 'off');
  await expect(page.locator('#reference-hash')).toHaveText(expected.referenceHash, { timeout: 20_000 });
  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expectResultHash(page, expected.resultHash);
  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('smooth=off');
  expect(problems).toEqual([]);
  await expectLinkReproduces(context, link, expected.resultHash, async (fresh) => {
    await expect(fresh.locator('#track-smooth')).toHaveValue('off');
  });
});
