// Errors are readable messages in the page, and change nothing: a motion file
// with an unsupported field, and Workers that fail (the tracker worker at
// start-up, a sampler worker during a run, the idle-demo engine worker, the
// render worker).
// Worker failures are injected by serving a script that throws in place of
// the worker's bundle.
import { spawn } from 'node:child_process';
import { cpSync, mkdtempSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { expect, test, type BrowserContext } from '@playwright/test';

import { dropFile } from './helpers';

const BROKEN_PORT = 4181;

/** Serves a throwing script for the worker bundle whose name starts with `worker`. */
async function breakWorker(context: BrowserContext, worker: string): Promise<void> {
  await context.route(new RegExp(`/assets/${worker.replace('.', '\\.')}-[^/]+\\.js$`), (route) =>
    route.fulfill({ contentType: 'text/javascript', body: `throw new Error('injected failure of ${worker}');` }));
}

test('a motion file with an unsupported field is an error naming the file and field; the motion stays', async ({ page }) => {
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  const frames = await page.locator('#motion-frames').textContent();
  await dropFile(page, 'future.json', JSON.stringify({ format: 'mocon-motion', version: 2, fps: 30, frames: 1, trans: [[0, 0, 1]], poses: [new Array(72).fill(0)] }));
  await expect(page.locator('#messages li')).toHaveCount(1, { timeout: 20_000 });
  const text = await page.locator('#messages li').textContent();
  expect(text).toContain('the current motion (demo) stays');
  expect(text).toMatch(/future\.json.*version/);
  await expect(page.locator('#motion-name')).toHaveText('demo');
  await expect(page.locator('#motion-frames')).toHaveText(frames!);
  // dismissable
  await page.locator('#messages li button').click();
  await expect(page.locator('#messages')).toBeHidden();
});

test('a tracker worker that cannot start is a readable message; the page stays usable', async ({ page, context }) => {
  await breakWorker(context, 'tracker.worker');
  await page.goto('/');
  await expect(page.locator('#messages')).toContainText(/Tracker worker failed: .*injected failure of tracker\.worker/, { timeout: 20_000 });
  await expect(page.locator('#motion-name')).toHaveText('–');
  // Track tries again with a fresh worker and reports again; nothing hangs.
  await page.click('#track-start');
  await expect(page.locator('#messages li')).toHaveCount(2, { timeout: 20_000 });
  await expect(page.locator('#track-start')).toBeEnabled();
  await expect(page.locator('#track-cancel')).toBeDisabled();
  await expect(page.locator('#track-status')).toHaveText('tracking stopped: the tracker worker failed');
  // The idle character still runs in its own worker.
  await expect(page.locator('#engine-rate')).toHaveText(/^[\d,]+ steps\/s$/, { timeout: 20_000 });
});

test('sampler workers that fail end the run with a readable message; the motion stays', async ({ page }) => {
  test.setTimeout(90_000);
  // Nested workers (the sampler pool lives in the tracker worker) fetch past
  // Playwright's routing: serve a copy of dist/ whose sampler bundle throws.
  const root = mkdtempSync(join(tmpdir(), 'mocon-broken-'));
  cpSync(resolve('dist'), root, { recursive: true });
  const sampler = readdirSync(join(root, 'assets')).find((f) => /^sampler\.worker-.+\.js$/.test(f));
  expect(sampler).toBeDefined();
  writeFileSync(join(root, 'assets', sampler!), "throw new Error('injected failure of sampler.worker');");
  const server = spawn('python3', ['-m', 'http.server', String(BROKEN_PORT), '--bind', '127.0.0.1', '--directory', root], { stdio: 'ignore' });
  try {
    await expect.poll(async () => (await fetch(`http://127.0.0.1:${BROKEN_PORT}/`).catch(() => null))?.ok ?? false, { timeout: 10_000 }).toBe(true);
    await page.goto(`http://127.0.0.1:${BROKEN_PORT}/`);
    await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
    for (const [k, v] of Object.entries({ samples: '24', saved: '4', seed: '1', frames: '0:5' })) await page.fill(`#track-${k}`, v);
    await page.click('#track-start');
    // The pool handles the sampler's error (it replaces the worker, reruns
    // the batch, and gives up after its bounded restarts): the run fails, the
    // tracker worker does not.
    await expect(page.locator('#track-status')).toHaveText(/^Tracking failed: /, { timeout: 60_000 });
    await expect(page.locator('#messages')).toContainText('injected failure of sampler.worker');
    await expect(page.locator('#messages li')).toHaveCount(1); // one failure, one message
    console.log(`${await page.locator('#track-status').textContent()} | ${await page.locator('#messages').textContent()}`);
    await expect(page.locator('#track-start')).toBeEnabled();
    await expect(page.locator('#track-hash')).toHaveText('–');
    await expect(page.locator('#motion-name')).toHaveText('demo');
  } finally {
    server.kill();
  }
});

test('an engine worker that cannot start is shown in the page', async ({ page, context }) => {
  await breakWorker(context, 'character-demo.worker');
  await page.goto('/');
  await expect(page.locator('#engine-error')).toContainText(/Engine worker failed: .*injected failure of character-demo\.worker/, { timeout: 20_000 });
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 }); // the tracker worker is unaffected
});

test('a render worker that cannot start is shown in the page; loading and tracking go on without the view', async ({ page, context }) => {
  test.setTimeout(90_000);
  await breakWorker(context, 'render.worker');
  await page.goto('/');
  await expect(page.locator('#engine-error')).toContainText(/3D view worker failed: .*injected failure of render\.worker/, { timeout: 20_000 });
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#export-screenshot')).toBeDisabled();
  for (const [k, v] of Object.entries({ samples: '24', saved: '4', seed: '3', frames: '0:3' })) await page.fill(`#track-${k}`, v);
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 60_000 });
});
