// The lineage ρ in the app: 0.9 by default (as in the CLI); checking the
// learned prior sets it to 0 (ρ applies to Gaussian sampling), unchecking
// back to 0.9, and a ρ typed in beside the prior is refused with the field
// named, and nothing starts. ρ = 0 (the paper's SAMCON) is
// `mocon track --lineage 0`'s run (same result hash, not the default's), and
// ρ travels in the shared link.
import { expect, test } from '@playwright/test';

import { cliDemoHash, expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '2', frames: '0:5' };

test('lineage 0: = CLI hash with --lineage 0, differs from 0.9, restored from the link; the prior brings 0, ρ beside it refused', async ({ page, context }) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings, ['--lineage', '0']);
  expect(expected).not.toBe(cliDemoHash(settings));
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#track-lineage')).toHaveValue('0.9'); // the default, as in the CLI
  await fillTrackForm(page, settings);

  if (await page.locator('#track-prior').isEnabled()) {
    await page.check('#track-prior');
    await expect(page.locator('#track-lineage')).toHaveValue('0');
    await page.fill('#track-lineage', '0.9');
    await page.click('#track-start');
    await expect(page.locator('#track-status')).toHaveText(/lineage: applies to Gaussian sampling: switch the prior off/);
    await expect(page.locator('#track-hash')).toHaveText('–'); // nothing started
    await page.uncheck('#track-prior');
    await expect(page.locator('#track-lineage')).toHaveValue('0.9');
  }
  await page.fill('#track-lineage', '0');
  await page.click('#track-start');
  await expectResultHash(page, expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toMatch(/[#&]lineage=0(&|$)/);
  expect(link).toMatch(/[#&]prior=0(&|$)/);
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-lineage')).toHaveValue('0');
    await expect(fresh.locator('#track-prior')).not.toBeChecked();
  });
});
