// Scenes in the app: the stairs preset is drawn and tracked in (the CLI's
// hash for `--scene stairs`), a link with scene=box restores the box, a
// dropped terrain mesh lifts the reference onto it, and a corrupt mesh is a
// readable error that keeps the scene in use.
import { expect, test, type Page } from '@playwright/test';

import { cliDemoHash, dropFile, fillTrackForm, pngDiff, viewSettled, watchProblems } from './helpers';

const settings = { samples: '32', saved: '4', seed: '3', frames: '0:9' };

async function openDemo(page: Page, fragment = ''): Promise<void> {
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto(`/${fragment}`);
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#reference-hash')).toHaveText(/^[0-9a-f]{64}$/);
}

/** A still of the 3D view alone: the timeline paused on frame 0, the panels over the canvas hidden. */
async function still(page: Page, path?: string): Promise<Buffer> {
  if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
  await page.locator('#tl-scrub').fill('0');
  await page.evaluate(() => document.querySelectorAll<HTMLElement>('.overlay').forEach((e) => (e.style.visibility = 'hidden')));
  await viewSettled(page);
  try {
    return await page.locator('#view canvas').screenshot({ path });
  } finally {
    await page.evaluate(() => document.querySelectorAll<HTMLElement>('.overlay').forEach((e) => (e.style.visibility = '')));
  }
}

/** The motion has been loaded again (after a scene change): no 'reading …' status. */
const reloaded = (page: Page) => expect(page.locator('#motion-status')).not.toHaveText(/^reading/, { timeout: 20_000 });

test('stairs preset: drawn in the view, tracked in (= CLI hash), in the link', async ({ page }, testInfo) => {
  test.setTimeout(180_000);
  const expected = cliDemoHash(settings, ['--scene', 'stairs']);
  const problems = watchProblems(page);
  await openDemo(page);
  await expect(page.locator('#scene-select')).toHaveValue('flat');
  const flat = await still(page);
  const flatAgain = await still(page);

  const t0 = Date.now();
  await page.selectOption('#scene-select', 'stairs');
  await expect(page.locator('#scene-status')).toHaveText('stairs preset (docs/scenes.md)', { timeout: 20_000 });
  await reloaded(page);
  console.log(`stairs picked → drawn and the reference lifted onto them: ${Date.now() - t0} ms`);
  const stairs = await still(page, testInfo.outputPath('stairs.png'));
  // Flat, the idle character moves (a few % of the pixels between two stills);
  // in a scene it is hidden and the still is steady. The stairs cover ~20 %.
  const idle = await pngDiff(page, flat, flatAgain);
  const steady = await pngDiff(page, stairs, await still(page));
  const changed = await pngDiff(page, flat, stairs);
  console.log(`pixels changed: flat vs flat ${(idle * 100).toFixed(2)} %, stairs vs stairs ${(steady * 100).toFixed(2)} %, flat vs stairs ${(changed * 100).toFixed(2)} %`);
  expect(steady).toBeLessThan(0.002);
  expect(changed).toBeGreaterThan(0.1);
  expect(await page.locator('#share-url').inputValue()).toContain('scene=stairs');

  await fillTrackForm(page, settings);
  const t1 = Date.now();
  await page.click('#track-start');
  await expect(page.locator('#scene-select')).toBeDisabled();
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  await expect(page.locator('#track-status')).toHaveText(/: 10 frames in/);
  console.log(`Track → result (10 frames, 32 samples, on the stairs): ${Date.now() - t1} ms`);
  expect(await page.locator('#track-hash').textContent()).toBe(expected);
  await expect(page.locator('#results-scene-note')).toBeVisible();
  await expect(page.locator('#scene-select')).toBeEnabled();
  await expect(page.locator('#messages')).toBeHidden();
  expect(problems).toEqual([]);
});

test('a link with scene=box restores the box; a link with an unknown scene is a readable error', async ({ page, context }) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  await openDemo(page);
  const flat = await still(page);

  const boxed = await context.newPage();
  await openDemo(boxed, `#v=1&src=demo&samples=${settings.samples}&saved=${settings.saved}&seed=${settings.seed}&frames=${settings.frames}&scene=box`);
  await expect(boxed.locator('#scene-select')).toHaveValue('box');
  await expect(boxed.locator('#scene-status')).toHaveText('box preset (docs/scenes.md)', { timeout: 20_000 });
  await expect(boxed.locator('#track-samples')).toHaveValue(settings.samples);
  await reloaded(boxed);
  const box = await still(boxed);
  const changed = await pngDiff(page, flat, box);
  console.log(`pixels changed: flat vs box ${(changed * 100).toFixed(2)} %`);
  expect(changed).toBeGreaterThan(0.1); // the box covers ~20 % of the view (the idle character alone: a few %)
  expect(await boxed.locator('#share-url').inputValue()).toContain('scene=box');

  const bad = await context.newPage();
  await bad.goto('/#v=1&src=demo&samples=32&saved=4&seed=3&frames=0:9&scene=castle');
  await expect(bad.locator('#messages')).toContainText(
    "shared link: scene: one of stairs, box, slope expected (links carry preset scenes only), got 'castle'", { timeout: 20_000 });
  await expect(bad.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(bad.locator('#scene-select')).toHaveValue('flat');
  expect(problems).toEqual([]);
});

/** A 4 m × 4 m plate 0.3 m up under the character, as an exporter writes OBJ (y up). */
const PLATE_OBJ = ['v -2 0.3 2', 'v 2 0.3 2', 'v 2 0.3 -2', 'v -2 0.3 -2', 'f 1 2 3', 'f 1 3 4', ''].join('\n');

test('a dropped terrain mesh lifts the reference onto it; a corrupt one is an error and the scene stays', async ({ page }, testInfo) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  await openDemo(page);
  const flatHash = await page.locator('#reference-hash').textContent();

  await dropFile(page, 'plate.obj', PLATE_OBJ);
  await expect(page.locator('#scene-status')).toHaveText(/^plate\.obj as a 81 × 81 height field, 5\.0 cm apart; shared links use the flat ground/, { timeout: 20_000 });
  await expect(page.locator('#scene-select')).toHaveValue('file');
  // the ghost stands on the plate: a new reference (0.3 m higher)
  await expect(page.locator('#reference-hash')).not.toHaveText(flatHash!, { timeout: 20_000 });
  const plateHash = await page.locator('#reference-hash').textContent();
  await expect(page.locator('#share-status')).toHaveText('the link uses the flat ground: the scene mesh plate.obj stays on this machine');
  expect(await page.locator('#share-url').inputValue()).not.toContain('scene=');
  const before = await still(page, testInfo.outputPath('plate.png'));

  await dropFile(page, 'broken.obj', 'this is not a mesh\n');
  await expect(page.locator('#messages')).toContainText(
    'Scene not loaded, the current scene (plate.obj) stays: broken.obj: faces: expected at least one triangle', { timeout: 20_000 });
  await expect(page.locator('#scene-select')).toHaveValue('file');
  await expect(page.locator('#scene-status')).toHaveText(/^plate\.obj as a 81 × 81 height field/);
  await expect(page.locator('#reference-hash')).toHaveText(plateHash!);
  const after = await still(page);
  const diff = await pngDiff(page, before, after);
  console.log(`pixels changed by the corrupt drop: ${(diff * 100).toFixed(3)} %`);
  expect(diff).toBeLessThan(0.002);
  // OBJLoader warns about the line it skips; nothing else may go wrong
  expect(problems).toEqual([]);
});
