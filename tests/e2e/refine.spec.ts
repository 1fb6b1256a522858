// "Refine first" in the app: the tracked frames are refined kinematically
// (seed Sec. 1.5) before tracking, as `mocon track --refine` does, so the
// result hash is the CLI's; the switch travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '3', frames: '0:9' };

test('refine first, on the stairs: = CLI hash with --refine, differs from the unrefined run, restored from the link', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings, ['--scene', 'stairs', '--refine']);
  const unrefined = cliDemoHash(settings, ['--scene', 'stairs']);
  expect(expected).not.toBe(unrefined);
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-refine')).not.toBeChecked(); // off by default, as in the CLI
  await page.selectOption('#scene-select', 'stairs');
  await expect(page.locator('#motion-status')).not.toHaveText(/^reading/, { timeout: 20_000 });
  await page.fill('#track-samples', settings.samples);
  await page.fill('#track-saved', settings.saved);
  await page.fill('#track-seed', settings.seed);
  await page.fill('#track-frames', settings.frames);
  await page.check('#track-refine');
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await page.locator('#track-hash').textContent()).toBe(expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('refine=1');
  expect(link).toContain('scene=stairs');
  expect(problems).toEqual([]);

  const fresh = await context.newPage();
  const freshProblems = watchProblems(fresh);
  await fresh.goto(link);
  await expect(fresh.locator('#track-refine')).toBeChecked();
  await expect(fresh.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  expect(await fresh.locator('#track-hash').textContent()).toBe(expected);
  expect(freshProblems).toEqual([]);
});
