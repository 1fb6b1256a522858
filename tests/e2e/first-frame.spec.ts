// First interactive frame (the target: ≤ 3 s in headless Chromium here): from
// navigation start to the first render that shows the demo motion with Track
// available — the app's performance mark "mocon:first-interactive". Three
// first visits (a fresh browser context each, so nothing is cached) are
// measured and reported against the bound. Reported, not asserted:
// on this shared 2-core machine the same build measured 2.5 s and 4.8 s
// minutes apart (the repo's rule: speed is measured, never a timed assertion).
import { expect, test } from '@playwright/test';

import { watchProblems } from './helpers';

const VISITS = 3;
const BOUND_MS = 3000;

test('first interactive frame with the demo loaded, from navigation start (median of 3 first visits, reported against 3 s)', async ({ browser }, testInfo) => {
  test.setTimeout(120_000);
  const figures: number[] = [];
  for (let i = 0; i < VISITS; i++) {
    const context = await browser.newContext({ viewport: { width: 1200, height: 800 } });
    const page = await context.newPage();
    const problems = watchProblems(page);
    await page.goto('/');
    const mark = await page.waitForFunction(() => {
      const m = performance.getEntriesByName('mocon:first-interactive')[0];
      return m ? m.startTime : null;
    }, null, { timeout: 30_000 });
    figures.push(Number(await mark.jsonValue()));
    // What the mark claims: the demo is loaded, Track is available, a frame was drawn.
    await expect(page.locator('#motion-name')).toHaveText('demo');
    await expect(page.locator('#track-start')).toBeEnabled();
    await expect(page.locator('#first-frame')).toHaveText(/^[\d,]+ ms$/);
    expect(await page.evaluate(() => performance.getEntriesByName('mocon:render').length)).toBeGreaterThan(0);
    expect(problems).toEqual([]);
    await context.close();
  }
  const sorted = [...figures].sort((a, b) => a - b);
  const median = sorted[Math.floor(VISITS / 2)];
  const text = `first interactive frame (navigation start → first render with the demo loaded): ${figures.map((f) => f.toFixed(0)).join(', ')} ms; median ${median.toFixed(0)} ms (bound ${BOUND_MS} ms: ${median <= BOUND_MS ? 'within' : 'over'})`;
  console.log(text);
  await testInfo.attach('first-frame', { body: text, contentType: 'text/plain' });
  expect(figures.every((f) => Number.isFinite(f) && f > 0)).toBe(true);
});
