// The app as a user drives it: the demo opens ready to track, a 30-frame
// track gives the CLI's hash, its shared link reproduces it in a fresh page,
// dropped files load (or fail readably without replacing the motion), and
// the result view renders.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';

import { expect, test } from '@playwright/test';

import { bvhHead, cliDemoHash, contextLost, dropFile, expectLinkReproduces, fillTrackForm, pngStats, watchProblems } from './helpers';

const settings = { samples: '48', saved: '6', seed: '7', frames: '0:29' };

test('demo → Track 30 frames = CLI hash; the shared link reproduces it in a fresh page', async ({ page, context }, testInfo) => {
  test.setTimeout(240_000);
  const expected = cliDemoHash(settings);
  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');

  // Opens with the demo loaded and Track available, quickly.
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#motion-frames')).toHaveText(/^\d+$/);
  await expect(page.locator('#track-start')).toBeEnabled();
  // (its 3 s budget is held by first-frame.spec.ts, over several first visits)
  await expect(page.locator('#first-frame')).toHaveText(/^[\d,]+ ms$/, { timeout: 20_000 });
  const firstFrameMs = Number((await page.locator('#first-frame').textContent())!.replace(/[^\d]/g, ''));
  // The learned prior: off by default (as in the CLI); it can be switched on when the build has one, else it is locked.
  const priorBuilt = existsSync(resolve('models/prior.onnx'));
  await expect(page.locator('#track-prior')).not.toBeChecked();
  await expect(page.locator('#track-prior')).toBeEnabled({ enabled: priorBuilt });

  await fillTrackForm(page, settings);
  await page.click('#track-start');
  await expect(page.locator('#track-status')).toHaveText(/frames\/s · ETA/, { timeout: 30_000 });
  // The candidates of the frame and their legend (saved = 6 < 8 bodies asked for).
  await expect(page.locator('#cost-legend')).toBeVisible();
  await expect(page.locator('#cost-legend-text')).toHaveText(
    /^frame \d+: 48 rollouts.*Bodies: the 6 lowest-cost end states \(ticks\); lines: 6 of the 6 saved states/);
  await page.screenshot({ path: testInfo.outputPath('tracking-candidates.png') });
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 120_000 });
  await expect(page.locator('#track-status')).toHaveText(/: 30 frames in/);
  expect(await page.locator('#track-hash').textContent()).toBe(expected);

  console.log(`first frame ${firstFrameMs} ms`);

  // Result view: plots, metrics, timeline over the 30 result frames, export.
  await expect(page.locator('#results')).toBeVisible();
  await expect(page.locator('#plots .uplot')).toHaveCount(6);
  await expect(page.locator('#metrics')).toContainText('floor penetration');
  // input and output side by side: a number in both columns of every plausibility row
  await expect(page.locator('#metrics caption')).toContainText('30 frames at 30 Hz');
  await expect(page.locator('#metrics thead th')).toHaveText(['', 'input', 'output']);
  const rows = page.locator('#metrics tbody tr');
  await expect(rows).toHaveCount(9);
  for (let i = 0; i < 4; i++) {
    const cells = await rows.nth(i).locator('td').allTextContents();
    expect(cells[0]).toMatch(/^(floor penetration|floating|foot sliding|jitter)/);
    for (const c of cells.slice(1)) expect(c).toMatch(/^-?\d/);
  }
  // balance: measured on the input; the output is simulated
  const balance = await rows.nth(4).locator('td').allTextContents();
  expect(balance[0]).toBe('unbalanced frames (%)');
  expect(balance[1]).toMatch(/^\d+(\.\d)? \(\d+\/30\)$/);
  expect(balance[2]).toBe('simulated');
  // accuracy against the input, then the run's verdict by the one success rule
  const accuracy = await Promise.all([5, 6, 7, 8].map((i) => rows.nth(i).locator('td').allTextContents()));
  expect(accuracy.map((c) => c[0])).toEqual(['MPJPE / PA / global (mm)', 'acceleration error (mm/frame²)', 'joint-angle error (°)', 'run']);
  expect(accuracy[0][1]).toMatch(/^\d+\.\d \/ \d+\.\d \/ \d+\.\d$/);
  expect(accuracy[2][1]).toMatch(/^\d+\.\d$/);
  expect(accuracy[3][1]).toMatch(/^(success|failed at frame \d+: .+)$/);
  await expect(page.locator('#tl-frame')).toHaveText(/^\d+ \/ 30$/);
  await page.locator('#tl-play').focus();
  await page.keyboard.press('Space'); // pause (it plays after tracking)
  await page.locator('body').click({ position: { x: 600, y: 400 } });
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowRight');
  await expect(page.locator('#tl-frame')).toHaveText('2 / 30');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  expect(download.suggestedFilename()).toBe('demo-physical.json');
  const exported = JSON.parse(readFileSync((await download.path())!, 'utf8')) as { format: string; frames: number };
  expect(exported.format).toBe('mocon-motion');
  expect(exported.frames).toBe(30);

  // The canvas renders the result (artefact saved), WebGL context alive.
  const canvas = page.locator('#view canvas');
  const shot = await canvas.screenshot({ path: testInfo.outputPath('result-view.png') });
  await page.screenshot({ path: testInfo.outputPath('result-page.png') });
  await testInfo.attach('result-view', { body: shot, contentType: 'image/png' });
  expect((await pngStats(page, shot)).variance).toBeGreaterThan(100);
  expect(await contextLost(page)).toBe('false');

  // The shared link, opened in a fresh page, restores demo, settings, seed and runs to the same hash.
  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('src=demo');
  expect(link).toContain('run=1');
  expect(link).toMatch(/#v=2&/);
  for (const field of ['prior=0', 'refine=0', 'mode=robust', 'lineage=0.9', 'floor=contact']) expect(link).toContain(`&${field}&`);
  await expect(page.locator('#messages')).toBeHidden();
  expect(problems).toEqual([]);

  await expectLinkReproduces(context, link, expected, async (fresh) => {
    await expect(fresh.locator('#track-samples')).toHaveValue(settings.samples);
    await expect(fresh.locator('#track-saved')).toHaveValue(settings.saved);
    await expect(fresh.locator('#track-seed')).toHaveValue(settings.seed);
    await expect(fresh.locator('#track-frames')).toHaveValue(settings.frames);
    await expect(fresh.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  });
});

test('a dropped BVH loads and shows its frame count; a corrupt one shows an error and keeps it', async ({ page }) => {
  const problems = watchProblems(page);
  const bvh = readFileSync(resolve('.cache/motion/01_01.bvh'), 'utf8');
  const declared = /Frames:\s*(\d+)/.exec(bvh)![1];
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  const demoFrames = await page.locator('#motion-frames').textContent();

  await dropFile(page, '01_01.bvh', bvh);
  await expect(page.locator('#motion-name')).toHaveText('01_01.bvh', { timeout: 20_000 });
  await expect(page.locator('#motion-source-frames')).toHaveText(declared);
  await expect(page.locator('#motion-source-fps')).toHaveText('120');
  const frames = await page.locator('#motion-frames').textContent();
  expect(frames).toMatch(/^\d+$/);
  expect(frames).not.toBe(demoFrames);
  await expect(page.locator('#tl-frame')).toHaveText(new RegExp(`^\\d+ / ${frames}$`));

  // Corrupt: the hierarchy cut off in the middle.
  await dropFile(page, 'corrupt.bvh', bvh.slice(0, 900));
  await expect(page.locator('#messages')).toContainText(/corrupt\.bvh/, { timeout: 20_000 });
  await expect(page.locator('#messages')).toContainText('the current motion (01_01.bvh) stays');
  await expect(page.locator('#motion-name')).toHaveText('01_01.bvh');
  await expect(page.locator('#motion-frames')).toHaveText(frames!);

  // Not a motion at all: an extension the app does not read, and a .txt (read as DeepMimic) that is not one.
  await dropFile(page, 'notes.pdf', 'hello');
  await expect(page.locator('#messages li')).toHaveCount(2);
  await expect(page.locator('#messages li').nth(1)).toContainText('.npz, .json, .bvh or .txt (DeepMimic)');
  await dropFile(page, 'notes.txt', 'hello');
  await expect(page.locator('#messages li')).toHaveCount(3);
  await expect(page.locator('#messages li').nth(2)).toContainText('notes.txt: json: expected a DeepMimic motion: valid JSON');
  await expect(page.locator('#motion-name')).toHaveText('01_01.bvh');
  expect(problems).toEqual([]);
});

test('a small dropped clip travels in the link; a bad link is a readable error', async ({ page, context }) => {
  const bvh = readFileSync(resolve('.cache/motion/01_01.bvh'), 'utf8');
  // The first 30 frames (0.25 s at 120 fps) of the CMU clip: 12 KB in the link.
  const clip = bvhHead(bvh, 30);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await dropFile(page, 'clip.bvh', clip);
  await expect(page.locator('#motion-name')).toHaveText('clip.bvh', { timeout: 20_000 });
  const refHash = await page.locator('#reference-hash').textContent();
  const link = await page.locator('#share-url').inputValue();
  expect(link).toContain('src=clip');
  expect(link.length).toBeLessThan(20_000);

  const fresh = await context.newPage();
  await fresh.goto(link.replace('&run=1', ''));
  await expect(fresh.locator('#motion-name')).toHaveText('clip.bvh', { timeout: 20_000 });
  await expect(fresh.locator('#reference-hash')).toHaveText(refHash!);
  await expect(fresh.locator('#track-hash')).toHaveText('–');

  const bad = await context.newPage();
  await bad.goto('/#v=1&src=demo&samples=abc&saved=6&seed=1&frames=0:29');
  await expect(bad.locator('#messages')).toContainText("shared link: samples: must be an integer in [1, 1000000], got 'abc'", { timeout: 20_000 });
  await expect(bad.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
});
