// The start page draws the default character, simulated live in a Worker,
// standing on the ground grid: the canvas renders real content, the pelvis
// stays at standing height, and nothing fails on the way.
import { expect, test } from '@playwright/test';

import { contextLost, pngStats } from './helpers';

test('the character stands on the grid, simulated live, and the canvas renders', async ({ page }, testInfo) => {
  test.setTimeout(90_000); // waits for one 10 s restart of the demo on top of the start-up
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  page.on('pageerror', (e) => problems.push(e.message));
  await page.setViewportSize({ width: 1100, height: 760 });

  await page.goto('/');
  await expect(page.locator('#engine-version')).toHaveText(/^mocon \S+ \/ MuJoCo 2\.2\.2$/, { timeout: 20_000 });
  await expect(page.locator('#engine-model')).toHaveText(/SMPL neutral character/);
  await expect(page.locator('#engine-rate')).toHaveText(/^[\d,]+ steps\/s$/, { timeout: 20_000 });
  await expect(page.locator('#first-frame')).toHaveText(/^[\d,]+ ms$/, { timeout: 20_000 });
  await expect(page.locator('#demo-caption')).toHaveText(/PD gains ×2 for this idle demo; tracking uses the paper's Table 1 gains/);

  // Live: the simulated clock advances; standing: after 3 s the pelvis is
  // still at its rest height (0.945 m), not on the floor.
  const simTime = async (): Promise<number> => Number((await page.locator('#sim-time').textContent())!.replace(/[^\d.]/g, ''));
  const t0 = await simTime();
  await expect.poll(simTime, { timeout: 10_000 }).toBeGreaterThan(t0 + 2);
  const pelvis = Number((await page.locator('#pelvis-height').textContent())!.replace(/[^\d.]/g, ''));
  expect(pelvis).toBeGreaterThan(0.9);
  expect(pelvis).toBeLessThan(1.0);

  const canvas = page.locator('#view canvas');
  await expect(canvas).toBeVisible();
  const box = (await canvas.boundingBox())!;
  expect(box.width).toBeGreaterThan(800); // fills the main area
  expect(box.height).toBeGreaterThan(600);

  // Artefacts: the page as a user sees it, and the canvas alone (panel
  // hidden) for the pixel checks.
  await page.screenshot({ path: testInfo.outputPath('page.png') });
  await page.locator('#panel').evaluate((el: HTMLElement) => (el.style.visibility = 'hidden'));
  // (never settled: the live demo sends new poses every frame) a newer frame than now
  const drawn = Number(await page.locator('#view').getAttribute('data-frames'));
  await expect.poll(async () => Number(await page.locator('#view').getAttribute('data-frames'))).toBeGreaterThan(drawn);
  const shot = await canvas.screenshot({ path: testInfo.outputPath('character-view.png') });
  await page.locator('#panel').evaluate((el: HTMLElement) => (el.style.visibility = ''));
  await testInfo.attach('character-view', { body: shot, contentType: 'image/png' });
  const stats = await pngStats(page, shot);
  console.log(
    `canvas ${stats.width}×${stats.height}: RGB variance ${stats.variance.toFixed(1)}, character pixels ${(100 * stats.characterFraction).toFixed(2)} %; ` +
      `first frame ${await page.locator('#first-frame').textContent()}, ${await page.locator('#engine-rate').textContent()}`,
  );
  expect(stats.variance).toBeGreaterThan(100); // a blank or single-colour canvas is ~0
  // The character's blue (b − r ≈ 90) is far from the grey ground and grid (b − r < 30).
  expect(stats.characterFraction).toBeGreaterThan(0.01);

  // The demo restarts every 10 s of simulated time, standing again. Watch
  // the clock in the page for the wrap itself: polling from here for the
  // 9–10 s window (1 s of wall time) misses it on a busy machine.
  const lastBeforeRestart = await page.locator('#sim-time').evaluate(
    (el) =>
      new Promise<number>((resolve) => {
        let previous = 0;
        new MutationObserver(() => {
          const t = Number(el.textContent!.replace(/[^\d.]/g, ''));
          if (t < previous - 5) resolve(previous);
          previous = t;
        }).observe(el, { childList: true, characterData: true, subtree: true });
      }),
  );
  expect(lastBeforeRestart).toBeGreaterThan(9);
  expect(await simTime()).toBeLessThan(2);
  const pelvisAfter = Number((await page.locator('#pelvis-height').textContent())!.replace(/[^\d.]/g, ''));
  expect(pelvisAfter).toBeGreaterThan(0.9);

  expect(await contextLost(page)).toBe('false');
  await expect(page.locator('#engine-error')).toBeHidden();
  expect(problems).toEqual([]);
});
