// Tracking in the browser (tracker worker + nested sampler workers) gives the
// same result hash as the Node CLI for the same inputs.
import { expect, test } from '@playwright/test';

import { cliDemoHash, fillTrackForm } from './helpers';

const settings = { samples: '48', saved: '6', seed: '11', frames: '0:5' };

test('a short demo track in the browser matches the Node CLI bit for bit', async ({ page }) => {
  const problems: string[] = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });

  await page.goto('/');
  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 60_000 });
  await expect(page.locator('#track-status')).toHaveText(/success: 6 frames/);
  expect(problems).toEqual([]);
  expect(await page.locator('#track-hash').textContent()).toBe(cliDemoHash(settings));
});
