// The lineage ρ in the app: 0 by default; with the prior off, the run is
// `mocon track --no-prior --lineage 0.9`'s (same result hash, not ρ = 0's),
// and ρ travels in the shared link; beside the prior it is refused with the
// field named, and nothing starts.
import { expect, test } from '@playwright/test';

import { cliDemoHash, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '2', frames: '0:5' };

test('lineage 0.9: = CLI hash with --lineage 0.9, differs from 0, restored from the link; refused beside the prior', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings, ['--no-prior', '--lineage', '0.9']);
  expect(expected).not.toBe(cliDemoHash(settings, ['--no-prior']));
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-lineage')).toHaveValue('0'); // the default, as in the CLI
  await page.fill('#track-samples', settings.samples);
  await page.fill('#track-saved', settings.saved);
  await page.fill('#track-seed', settings.seed);
  await page.fill('#track-frames', settings.frames);
  await page.fill('#track-lineage', '0.9');

  const priorBuilt = await page.locator('#track-prior').isEnabled();
  if (priorBuilt) {
    await page.check('#track-prior');
    await page.click('#track-start');
    await expect(page.locator('#track-status')).toHaveText(/lineage: applies to Gaussian sampling: switch the prior off/);
    await expect(page.locator('#track-hash')).toHaveText('–'); // nothing started
    await page.uncheck('#track-prior');
  }
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await page.locator('#track-hash').textContent()).toBe(expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('lineage=0.9');
  expect(problems).toEqual([]);

  const fresh = await context.newPage();
  const freshProblems = watchProblems(fresh);
  await fresh.goto(link);
  await expect(fresh.locator('#track-lineage')).toHaveValue('0.9');
  await expect(fresh.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await fresh.locator('#track-hash').textContent()).toBe(expected);
  expect(freshProblems).toEqual([]);
});
