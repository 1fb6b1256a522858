// The start page loads the wasm core inside a Worker and shows it running.
import { expect, test } from '@playwright/test';

test('engine loads in a Worker and steps', async ({ page }) => {
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(e.message));

  await page.goto('/');
  await expect(page.locator('#engine-version')).toHaveText(/^mocon \S+ \/ MuJoCo 2\.2\.2$/, { timeout: 20_000 });
  await expect(page.locator('#engine-rate')).toHaveText(/^[\d,]+ steps\/s$/, { timeout: 20_000 });
  expect(page.workers().length).toBeGreaterThan(0);
  await expect(page.locator('#engine-error')).toBeHidden();
  expect(problems).toEqual([]);
});
