// The control mode in the app: robust by default (400 saved states, as in
// the CLI); choosing "paper" sets its 20 saved states (the field stays
// editable), the run is `mocon track --mode paper`'s (same result hash, not
// the robust mode's), and the mode travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '2', frames: '0:5' };

test('paper mode: = CLI hash with --mode paper, differs from robust, restored from the link', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings, ['--mode', 'paper']);
  expect(expected).not.toBe(cliDemoHash(settings));
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-mode')).toHaveValue('robust'); // the default, as in the CLI
  await expect(page.locator('#track-saved')).toHaveValue('400');
  await expect(page.locator('#track-mode')).toHaveAttribute('title', /^robust \(Table 1 gains × 2, force limits × 2, 1 MuJoCo step per control step, Kd in the joints' mass, PGS 5 iterations, 400 saved states, .*only a fall fails a frame\)$/);
  await page.selectOption('#track-mode', 'paper');
  await expect(page.locator('#track-saved')).toHaveValue('20');
  await expect(page.locator('#track-mode')).toHaveAttribute('title', /^paper \(Table 1 gains × 1, force limits × 1, 2 MuJoCo steps per control step, Kd as joint damping, PGS 10 iterations, 20 saved states, .*a frame fails at a fall or above cost [\d.]+\)$/);
  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expectResultHash(page, expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('mode=paper');
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-mode')).toHaveValue('paper');
    await expect(fresh.locator('#track-saved')).toHaveValue(settings.saved);
  });
});
