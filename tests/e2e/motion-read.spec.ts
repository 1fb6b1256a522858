// How the app reads a motion: the demo greets without a warning (its notes
// under a details line, the view as it was); a motion that fails the
// plausibility check shows the warning with the option that fixes it, and
// the link carries the reading; a motion far from the origin is framed.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { expect, test } from '@playwright/test';

import { bvhHead, dropFile, pngStats } from './helpers';

const boxing = bvhHead(readFileSync(resolve('.cache/motion/Boxing_Toes.bvh'), 'utf8'), 20);

test('the demo greets without a warning; how it was read is under a details line', async ({ page }, testInfo) => {
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#motion-warning')).toBeHidden();
  await expect(page.locator('#motion-status')).toHaveText('');
  await expect(page.locator('#motion-notes')).toBeVisible();
  await expect(page.locator('#motion-notes-list li').first()).toBeHidden(); // closed
  await page.screenshot({ path: testInfo.outputPath('greeting.png') });
  await page.locator('#motion-notes-summary').click();
  await expect(page.locator('#motion-notes-list')).toContainText("1 frame line(s) after the 3069 declared in 'Frames' were ignored");
  // at the origin: the default camera stays
  await expect(page.locator('#view')).toHaveAttribute('data-framed', 'false', { timeout: 20_000 });
});

test('read upside down: a visible warning naming the option; read from the motion: none; the link carries the reading', async ({ page }) => {
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await page.selectOption('#read-up', '-y');
  await dropFile(page, 'boxing.bvh', boxing);
  await expect(page.locator('#motion-name')).toHaveText('boxing.bvh', { timeout: 20_000 });
  const warning = page.locator('#motion-warning');
  await expect(warning).toBeVisible();
  await expect(warning).toContainText('the head is below the pelvis in 100 % of frames');
  // the fix names the axis the motion itself shows
  await expect(warning).toContainText('pass --bvh-up y (the app: BVH up axis y; in the motion the head is above the feet in');
  expect(await page.locator('#share-url').inputValue()).toMatch(/&up=-y&units=cm&calibration=keep/);
  // choosing the detected axis reads the file again: no warning, the reason said
  await page.selectOption('#read-up', 'auto');
  await expect(warning).toBeHidden({ timeout: 20_000 });
  await page.locator('#motion-notes-summary').click();
  await expect(page.locator('#motion-notes-list')).toContainText(/up y: the head is above the feet in \d+ % of frames/);
  expect(await page.locator('#share-url').inputValue()).toMatch(/&up=y&units=cm&calibration=keep/);
});

test('a take starting in a T-pose: trimmed with a note, kept on request; the link says which', async ({ page }) => {
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await dropFile(page, 'cmu.bvh', bvhHead(readFileSync(resolve('.cache/motion/01_01.bvh'), 'utf8'), 12));
  await expect(page.locator('#motion-name')).toHaveText('cmu.bvh', { timeout: 20_000 });
  await page.locator('#motion-notes-summary').click();
  await expect(page.locator('#motion-notes-list')).toContainText('calibration: 1 frame of a T-pose held at the start trimmed');
  expect(await page.locator('#share-url').inputValue()).toMatch(/&calibration=trim/);
  await page.locator('#read-keep-calibration').check();
  await expect(page.locator('#motion-notes-list')).toContainText('calibration: 1 frame of a T-pose held at the start, kept', { timeout: 20_000 });
  expect(await page.locator('#share-url').inputValue()).toMatch(/&calibration=keep/);
  await expect(page.locator('#motion-warning')).toBeHidden();
});

test('a motion far from the origin is framed', async ({ page }, testInfo) => {
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  const frames = 30;
  const far = [40, 25, 0];
  const clip = {
    format: 'mocon-motion', version: 1, fps: 30, frames,
    trans: Array.from({ length: frames }, (_, f) => [far[0] + 0.02 * f, far[1], 0.95]),
    poses: Array.from({ length: frames }, () => [Math.PI / 2, ...new Array(71).fill(0)]),
  };
  await dropFile(page, 'far.json', JSON.stringify(clip));
  await expect(page.locator('#motion-name')).toHaveText('far.json', { timeout: 20_000 });
  // the camera moved to look at it (its target in simulation coordinates)
  await expect.poll(async () => {
    // not set until the view has framed something: NaN, polled again
    const t = ((await page.locator('#view').getAttribute('data-camera-target')) ?? '').split(',').map(Number);
    return Math.hypot(t[0] - far[0], t[1] - far[1]);
  }, { timeout: 20_000 }).toBeLessThan(1.5);
  // and it is on screen: the ghost's pixels differ from the empty background (the
  // idle character, standing at the origin, is out of this view; the view never
  // settles while it moves, so a frame drawn after the framing is taken)
  await page.locator('#panel').evaluate((el: HTMLElement) => (el.style.visibility = 'hidden'));
  const drawn = Number(await page.locator('#view').getAttribute('data-frames'));
  await expect.poll(async () => Number(await page.locator('#view').getAttribute('data-frames'))).toBeGreaterThan(drawn);
  // polled: on a loaded machine the camera may still be gliding to the clip when the first frame is shot
  let variance = 0;
  await expect.poll(async () => {
    const shot = await page.locator('#view canvas').screenshot({ path: testInfo.outputPath('far.png') });
    variance = (await pngStats(page, shot)).variance;
    return variance;
  }, { timeout: 20_000 }).toBeGreaterThan(100);
  console.log(`far motion framed: RGB variance ${variance.toFixed(1)}`);
});
