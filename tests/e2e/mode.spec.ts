// The control mode in the app: choosing "robust" sets its 400 saved states
// (the field stays editable), the run is `mocon track --mode robust`'s (same
// result hash, not the paper mode's), and the mode travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '2', frames: '0:5' };

test('robust mode: = CLI hash with --mode robust, differs from paper, restored from the link', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings, ['--mode', 'robust', '--no-prior']);
  expect(expected).not.toBe(cliDemoHash(settings, ['--no-prior']));
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-mode')).toHaveValue('paper'); // the default, as in the CLI
  await expect(page.locator('#track-saved')).toHaveValue('20');
  await page.selectOption('#track-mode', 'robust');
  await expect(page.locator('#track-saved')).toHaveValue('400');
  await expect(page.locator('#track-mode')).toHaveAttribute('title', /^robust \(Table 1 gains × 2, 400 saved states, .*only a fall fails a frame\)$/);
  await page.fill('#track-samples', settings.samples);
  await page.fill('#track-saved', settings.saved);
  await page.fill('#track-seed', settings.seed);
  await page.fill('#track-frames', settings.frames);
  if (await page.locator('#track-prior').isEnabled()) await page.uncheck('#track-prior');
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await page.locator('#track-hash').textContent()).toBe(expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('mode=robust');
  expect(problems).toEqual([]);

  const fresh = await context.newPage();
  const freshProblems = watchProblems(fresh);
  await fresh.goto(link);
  await expect(fresh.locator('#track-mode')).toHaveValue('robust');
  await expect(fresh.locator('#track-saved')).toHaveValue(settings.saved);
  await expect(fresh.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await fresh.locator('#track-hash').textContent()).toBe(expected);
  expect(freshProblems).toEqual([]);
});
