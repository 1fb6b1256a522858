// "Refine first" in the app: the tracked frames are refined kinematically
// (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.5)
// before tracking, as `mocon track --refine` does, so the
// result hash is the CLI's; the switch travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems } from './helpers';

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
  await fillTrackForm(page, settings);
  await page.check('#track-refine');
  await page.click('#track-start');
  await expectResultHash(page, expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('refine=1');
  expect(link).toContain('scene=stairs');
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-refine')).toBeChecked();
  });
});
