// The lineage ρ in the app: 0 by default; with the prior off, the run is
// `mocon track --no-prior --lineage 0.9`'s (same result hash, not ρ = 0's),
// and ρ travels in the shared link; beside the prior it is refused with the
// field named, and nothing starts.
import { expect, test } from '@playwright/test';

import { cliDemoHash, expectLinkReproduces, expectResultHash, fillTrackForm, watchProblems } from './helpers';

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
  await fillTrackForm(page, settings);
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
  await expectResultHash(page, expected);

  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('lineage=0.9');
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-lineage')).toHaveValue('0.9');
  });
});
