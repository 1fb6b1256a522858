// The controls around a motion: the timeline (keys, loop, stop at the end),
// the reference ghost beside or overlaid, the screenshot export, the motion
// exports read back through the file picker, cancel, and settings errors.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { expect, test, type Page } from '@playwright/test';

import { bvhHead, canvasStill, cliDemoHash, dropFile, pngDiff, pngStats, watchProblems } from './helpers';

const cmu = (): string => readFileSync(resolve('.cache/motion/01_01.bvh'), 'utf8');

async function openWithClip(page: Page, sourceFrames: number): Promise<number> {
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await dropFile(page, 'clip.bvh', bvhHead(cmu(), sourceFrames));
  await expect(page.locator('#motion-name')).toHaveText('clip.bvh', { timeout: 20_000 });
  return Number(await page.locator('#motion-frames').textContent());
}

/** Frame shown by the timeline's counter ("12 / 30" → 12). */
const shownFrame = async (page: Page): Promise<number> => Number((await page.locator('#tl-frame').textContent())!.split(' / ')[0]);

test('timeline: space, arrows, Home/End, loop and stop at the end; screenshot export', async ({ page }, testInfo) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  const n = await openWithClip(page, 120); // 1 s at 120 fps: 30 frames at 30 Hz
  expect(n).toBe(30);
  const play = page.locator('#tl-play');
  await expect(play).toHaveAttribute('aria-pressed', 'true'); // a loaded motion plays

  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  await page.keyboard.press('Space');
  await expect(play).toHaveAttribute('aria-pressed', 'false');
  await page.keyboard.press('Home');
  await expect(page.locator('#tl-frame')).toHaveText(`1 / ${n}`);
  await page.keyboard.press('ArrowRight');
  await expect(page.locator('#tl-frame')).toHaveText(`2 / ${n}`);
  await page.keyboard.press('Shift+ArrowRight');
  await expect(page.locator('#tl-frame')).toHaveText(`12 / ${n}`);
  await page.keyboard.press('ArrowLeft');
  await expect(page.locator('#tl-frame')).toHaveText(`11 / ${n}`);
  await page.keyboard.press('End');
  await expect(page.locator('#tl-frame')).toHaveText(`${n} / ${n}`);
  await page.keyboard.press('ArrowRight'); // clamped
  await expect(page.locator('#tl-frame')).toHaveText(`${n} / ${n}`);
  // Keys typed into a settings field stay there.
  await page.locator('#track-seed').focus();
  await page.keyboard.press('Home');
  await page.keyboard.press('Space');
  await expect(page.locator('#tl-frame')).toHaveText(`${n} / ${n}`);
  await expect(play).toHaveAttribute('aria-pressed', 'false');
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());

  // Loop off: playing from the start stops on the last frame.
  await page.locator('#tl-loop').uncheck();
  await page.selectOption('#tl-speed', '0.5'); // 2 s for the 30 frames
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur()); // a focused select keeps its keys
  await page.keyboard.press('Home');
  await page.keyboard.press('Space');
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  await expect(play).toHaveAttribute('aria-pressed', 'false', { timeout: 20_000 });
  await expect(page.locator('#tl-frame')).toHaveText(`${n} / ${n}`);

  // Loop on: playing again restarts at the beginning and wraps past the end.
  await page.locator('#tl-loop').check();
  await page.selectOption('#tl-speed', '2');
  await page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  // Every frame shown from the key press on, recorded in the page: at 2× a
  // loop takes 0.5 s, too short to sample the counter from here.
  await page.evaluate(() => {
    const w = window as unknown as { shown: number[] };
    w.shown = [];
    const counter = document.getElementById('tl-frame')!;
    new MutationObserver(() => w.shown.push(Number(counter.textContent!.split(' / ')[0])))
      .observe(counter, { childList: true, characterData: true, subtree: true });
  });
  await page.keyboard.press('Space');
  await expect(play).toHaveAttribute('aria-pressed', 'true');
  const shown = (): Promise<number[]> => page.evaluate(() => (window as unknown as { shown: number[] }).shown);
  // wrapped past the end: a frame lower than the one before it
  await expect.poll(async () => (await shown()).some((f, i, all) => i > 0 && f < all[i - 1]), { timeout: 20_000 }).toBe(true);
  // restarted at the beginning, not on the last frame: within the first third
  // of the clip (a loaded machine may draw the first frames late)
  expect((await shown())[0]).toBeLessThanOrEqual(Math.floor(n / 3));
  await page.keyboard.press('Space');
  await expect(play).toHaveAttribute('aria-pressed', 'false');

  // Screenshot export: a PNG of the 3D view, as large as the canvas, with content.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-screenshot')]);
  expect(download.suggestedFilename()).toMatch(/^mocon-.+\.png$/);
  const path = testInfo.outputPath('screenshot-export.png');
  await download.saveAs(path);
  const png = readFileSync(path);
  await testInfo.attach('screenshot-export', { body: png, contentType: 'image/png' });
  const stats = await pngStats(page, png);
  // as large as the drawing buffer the render worker reported with its last frame
  const size = (await page.locator('#view').getAttribute('data-size'))!.split('x').map(Number);
  expect([stats.width, stats.height]).toEqual(size);
  expect(stats.variance).toBeGreaterThan(100);
  expect(problems).toEqual([]);
});

test('a tracked clip: ghost beside or overlaid; .npz, .json and .bvh exports load back through the file picker, which offers them', async ({ page }, testInfo) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  const n = await openWithClip(page, 30); // 0.25 s at 120 fps: 8 frames at 30 Hz
  for (const [k, v] of Object.entries({ samples: '24', saved: '4', seed: '3', frames: `0:${n - 1}` })) await page.fill(`#track-${k}`, v);
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 60_000 });
  await expect(page.locator('#track-status')).toHaveText(new RegExp(`: ${n} frames in`));

  // The result solid, the reference ghost beside it or overlaid on it.
  if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
  await page.locator('#tl-scrub').fill('0');
  const beside = await canvasStill(page, testInfo.outputPath('ghost-beside.png'));
  const besideAgain = await canvasStill(page);
  await page.locator('#ghost-beside').uncheck();
  const overlaid = await canvasStill(page, testInfo.outputPath('ghost-overlaid.png'));
  const noise = await pngDiff(page, beside, besideAgain);
  const change = await pngDiff(page, beside, overlaid);
  console.log(`ghost beside → overlaid: ${(100 * change).toFixed(2)} % of pixels changed (same still twice: ${(100 * noise).toFixed(2)} %)`);
  expect(change).toBeGreaterThan(Math.max(0.003, 3 * noise));

  // Exports first: loading another motion clears the result.
  const paths: string[] = [];
  for (const format of ['npz', 'json', 'bvh']) {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(`#export-${format}`)]);
    expect(download.suggestedFilename()).toBe(`clip-physical.${format}`);
    paths.push(testInfo.outputPath(download.suggestedFilename()));
    await download.saveAs(paths.at(-1)!);
  }
  // the picker's dialog offers every format the app writes (its accept list)
  const accept = (await page.locator('#file-picker').getAttribute('accept'))!.split(',');
  for (const path of paths) {
    const name = path.split('/').pop()!;
    expect(accept).toContain(name.slice(name.lastIndexOf('.')));
    await page.locator('#file-picker').setInputFiles(path);
    await expect(page.locator('#motion-name')).toHaveText(name, { timeout: 20_000 });
    await expect(page.locator('#motion-frames')).toHaveText(String(n));
    await expect(page.locator('#messages')).toBeHidden();
  }
  expect(problems).toEqual([]);
});

test('cancel stops a run and keeps what is done; bad settings are a readable error that starts nothing', async ({ page }) => {
  test.setTimeout(180_000);
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });

  // (out-of-range numbers are stopped by the form's own min= check first)
  await page.fill('#track-frames', '30-10');
  await page.click('#track-start');
  await expect(page.locator('#track-status')).toHaveText("frames: must look like A:B (e.g. 0:89), got '30-10'");
  await page.fill('#track-frames', '0:29');
  await page.fill('#track-samples', '5');
  await page.fill('#track-saved', '6');
  await page.click('#track-start');
  await expect(page.locator('#track-status')).toHaveText('saved: (6) cannot exceed samples (5)');
  await expect(page.locator('#track-start')).toBeEnabled();
  await expect(page.locator('#track-cancel')).toBeDisabled();
  await expect(page.locator('#track-hash')).toHaveText('–');

  for (const [k, v] of Object.entries({ samples: '48', saved: '6', seed: '2', frames: '0:299' })) await page.fill(`#track-${k}`, v);
  await page.click('#track-start');
  await expect(page.locator('#track-samples')).toBeDisabled(); // settings locked while tracking
  await expect(page.locator('#track-status')).toHaveText(/^[1-9]\d*\/299 frames · /, { timeout: 30_000 }); // 299 steps from frame 0
  await page.click('#track-cancel');
  await expect(page.locator('#track-status')).toHaveText(/^cancelled: \d+ frames in/, { timeout: 30_000 });
  const done = Number(/^cancelled: (\d+) frames/.exec((await page.locator('#track-status').textContent())!)![1]);
  expect(done).toBeGreaterThan(0);
  expect(done).toBeLessThan(300);
  await expect(page.locator('#tl-frame')).toHaveText(new RegExp(` / ${done}$`));
  await expect(page.locator('#results')).toBeVisible();
  await expect(page.locator('#track-start')).toBeEnabled();
  await expect(page.locator('#track-cancel')).toBeDisabled();
  await expect(page.locator('#track-samples')).toBeEnabled();

  // Nothing of the cancelled run lingers: the next run gives the CLI's hash.
  const next = { samples: '48', saved: '6', seed: '2', frames: '0:5' };
  await page.fill('#track-frames', next.frames);
  await page.click('#track-start');
  await expect(page.locator('#track-status')).toHaveText(/^success: 6 frames/, { timeout: 60_000 });
  expect(await page.locator('#track-hash').textContent()).toBe(cliDemoHash(next));
  expect(problems).toEqual([]);
});

test('timeline speed: frames advanced per second of (the page\'s fake) time follow the setting', async ({ page }) => {
  test.setTimeout(120_000);
  // Playwright's clock drives requestAnimationFrame: runFor(400) is 0.4 s of
  // frames whatever the machine's load, so the count is exact to a frame.
  await page.clock.install();
  const n = await openWithClip(page, 120);
  for (const [speed, frames] of [['0.5', 6], ['1', 12], ['2', 24]] as const) {
    if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
    await page.selectOption('#tl-speed', speed);
    await page.locator('#tl-scrub').fill('0');
    await expect(page.locator('#tl-frame')).toHaveText(`1 / ${n}`);
    // the page's fake clock, not this process' (it ran ahead by each runFor)
    await page.clock.pauseAt((await page.evaluate(() => Date.now())) + 1000);
    await page.click('#tl-play');
    await page.clock.runFor(400);
    const advanced = (await shownFrame(page)) - 1;
    console.log(`speed ${speed}×: ${advanced} frames in 0.4 s (${frames} expected)`);
    expect(Math.abs(advanced - frames)).toBeLessThanOrEqual(1); // the first animation frame has no time step
    await page.clock.resume();
  }
});

test('camera: a drag on the view orbits it (pointer events forwarded to the render worker), the page does not scroll', async ({ page }, testInfo) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  await openWithClip(page, 30);
  if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
  await page.locator('#tl-scrub').fill('0');
  const before = await canvasStill(page);
  const beforeAgain = await canvasStill(page); // the idle character still moves a little
  const framesBefore = Number(await page.locator('#view').getAttribute('data-frames'));
  // the controls' cursor, set in the render worker, shows on the page's canvas
  await expect(page.locator('#view canvas')).toHaveCSS('cursor', 'grab');
  // a horizontal drag in an empty part of the view (no panel over it)
  const box = (await page.locator('#view canvas').boundingBox())!;
  const y = box.y + box.height * 0.75;
  await page.mouse.move(box.x + box.width * 0.55, y);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(box.x + box.width * (0.55 + 0.02 * i), y);
  await page.mouse.up();
  await page.mouse.wheel(0, 300);
  await page.waitForTimeout(1500); // OrbitControls' damping settles
  const after = await canvasStill(page, testInfo.outputPath('orbited.png'));
  const noise = await pngDiff(page, before, beforeAgain);
  const change = await pngDiff(page, before, after);
  console.log(`camera drag + wheel: ${(100 * change).toFixed(2)} % of pixels changed (same view twice: ${(100 * noise).toFixed(2)} %), ` +
    `${Number(await page.locator('#view').getAttribute('data-frames')) - framesBefore} frames drawn`);
  expect(change).toBeGreaterThan(Math.max(0.05, 5 * noise));
  expect(await page.evaluate(() => [window.scrollX, window.scrollY])).toEqual([0, 0]);
  expect(problems).toEqual([]);
});
