// The control mode in the app: choosing "robust" sets its 400 saved states
// (the field stays editable), the run is `mocon track --mode robust`'s (same
// result hash, not the paper mode's), and the mode travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems } from './helpers';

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
  await fillTrackForm(page, settings);
  if (await page.locator('#track-prior').isEnabled()) await page.uncheck('#track-prior');
  await page.click('#track-start');
  await expectResultHash(page, expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('mode=robust');
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-mode')).toHaveValue('robust');
    await expect(fresh.locator('#track-saved')).toHaveValue(settings.saved);
  });
});
