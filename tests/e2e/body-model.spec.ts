// An SMPL-format body model dropped on the app (a tiny synthetic one made
// here; the official model is never used): it changes the body, never the
// motion; its betas shape the character; its skinned mesh is drawn over the
// character and can be toggled; bad model files are readable errors that
// change nothing; and the file never leaves the page.
import { expect, test, type Page } from '@playwright/test';

import { writeNpy } from '../../web/src/motion/npy';
import { dropFile, pngDiff, viewSettled, watchProblems } from './helpers';
import { SYNTHETIC_VERTICES, syntheticSmplModel } from './synthetic-smpl';

/** The canvas alone, panels hidden, the timeline paused at frame 1. */
async function still(page: Page, path?: string): Promise<Buffer> {
  if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
  await page.locator('#tl-scrub').fill('0');
  await page.evaluate(() => {
    for (const id of ['panel', 'results', 'timeline']) document.getElementById(id)!.style.visibility = 'hidden';
  });
  await viewSettled(page);
  const shot = await page.locator('#view canvas').screenshot({ path });
  await page.evaluate(() => {
    for (const id of ['panel', 'results', 'timeline']) document.getElementById(id)!.style.visibility = '';
  });
  return shot;
}

test('a dropped SMPL-format model gives a shaped character and a skinned mesh; bad ones change nothing', async ({ page }, testInfo) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  const sent: string[] = [];
  page.on('request', (r) => {
    if (r.method() !== 'GET' || !r.url().startsWith('http://127.0.0.1:4173/')) sent.push(`${r.method()} ${r.url()}`);
  });
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#body-name')).toHaveText(/^default/);
  const defaultRef = await page.locator('#reference-hash').textContent();
  const frames = await page.locator('#motion-frames').textContent();

  await dropFile(page, 'model.npz', syntheticSmplModel());
  await expect(page.locator('#body-name')).toHaveText(`model.npz, mean shape, mesh of ${SYNTHETIC_VERTICES} vertices`, { timeout: 20_000 });
  await expect(page.locator('#motion-status')).not.toHaveText(/reading/, { timeout: 20_000 });
  await expect(page.locator('#motion-name')).toHaveText('demo');
  await expect(page.locator('#motion-frames')).toHaveText(frames!);
  const meanRef = await page.locator('#reference-hash').textContent();

  // The mesh is drawn, and the toggle hides it.
  const withMesh = await still(page, testInfo.outputPath('with-mesh.png'));
  await page.locator('#body-mesh').uncheck();
  const without = await still(page);
  await page.locator('#body-mesh').check();
  const again = await still(page);
  const shown = await pngDiff(page, withMesh, without);
  const noise = await pngDiff(page, withMesh, again);
  console.log(`skinned mesh: ${(100 * shown).toFixed(2)} % of the canvas changes when toggled (same view twice: ${(100 * noise).toFixed(2)} %)`);
  expect(shown).toBeGreaterThan(0.005);
  expect(noise).toBeLessThan(shown / 5);

  // Betas shape the character: taller → another reference on the same motion.
  await page.fill('#body-betas', '2, 0');
  await page.locator('#body-betas').dispatchEvent('change');
  await expect(page.locator('#body-name')).toHaveText(/^model\.npz, betas 2, 0, mesh/, { timeout: 20_000 });
  await expect(page.locator('#reference-hash')).not.toHaveText(meanRef!, { timeout: 20_000 });
  const tallRef = await page.locator('#reference-hash').textContent();
  await expect(page.locator('#motion-name')).toHaveText('demo');

  // Bad betas, bad files: readable errors, the body and the motion stay.
  await page.fill('#body-betas', '1, x');
  await page.locator('#body-betas').dispatchEvent('change');
  await expect(page.locator('#messages li').last()).toContainText("betas: number 2 is 'x', expected a finite number");
  await page.fill('#body-betas', '2, 0');
  const whole = syntheticSmplModel();
  await page.locator('#body-picker').setInputFiles({ name: 'cut.npz', mimeType: 'application/octet-stream', buffer: Buffer.from(whole.subarray(0, whole.length >> 1)) });
  await expect(page.locator('#messages li').last()).toContainText('Body model not loaded, the current body (model.npz) stays: cut.npz: zip:', { timeout: 20_000 });
  await dropFile(page, 'weights.npz', syntheticSmplModel({ 'weights.npy': writeNpy([SYNTHETIC_VERTICES, 23], new Float64Array(SYNTHETIC_VERTICES * 23).fill(1)) }));
  await expect(page.locator('#messages li').last()).toContainText(`weights.npz: weights: expected shape (${SYNTHETIC_VERTICES}, 24)`, { timeout: 20_000 });
  await dropFile(page, 'faces.npz', syntheticSmplModel({ 'f.npy': writeNpy([1, 3], [0, 1, SYNTHETIC_VERTICES]) }));
  await expect(page.locator('#messages li').last()).toContainText(`faces.npz: f: expected vertex indices in [0, ${SYNTHETIC_VERTICES})`, { timeout: 20_000 });
  await dropFile(page, 'flat.npz', syntheticSmplModel({ 'shapedirs.npy': writeNpy([SYNTHETIC_VERTICES, 3, 1], new Float64Array(SYNTHETIC_VERTICES * 3).map((_, i) => (i % 3 === 1 ? -1 : 0))) }));
  await expect(page.locator('#messages li').last()).toContainText('flat.npz: betas: expected at most 1 shape coefficients', { timeout: 20_000 });
  await expect(page.locator('#body-name')).toHaveText(/^model\.npz, betas 2, 0, mesh/);
  await expect(page.locator('#reference-hash')).toHaveText(tallRef!);
  await expect(page.locator('#motion-name')).toHaveText('demo');

  // The shaped character tracks (its joints reach the sampler workers).
  await page.fill('#track-samples', '24');
  await page.fill('#track-saved', '4');
  await page.fill('#track-frames', '0:5');
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 60_000 });
  await expect(page.locator('#track-status')).toHaveText(/6 frames in/);
  await still(page, testInfo.outputPath('shaped-result.png'));
  await expect(page.locator('#share-status')).toContainText('the body model file stays on this machine');

  // Back to the default body: the default reference again.
  await page.click('#body-default');
  await expect(page.locator('#body-name')).toHaveText(/^default/);
  await expect(page.locator('#reference-hash')).toHaveText(defaultRef!, { timeout: 20_000 });

  expect(sent).toEqual([]);
  expect(problems).toEqual([]);
});
