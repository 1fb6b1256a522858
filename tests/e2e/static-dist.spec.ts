// `npm run build`'s dist/ works from any static host with no special
// headers: served here by Python's plain http.server (not by Vite), under a
// sub-path, without COOP/COEP (so no cross-origin isolation and no
// SharedArrayBuffer), the demo tracks to the Node CLI's hash.
import { spawn, type ChildProcess } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

import { expect, test } from '@playwright/test';

import { cliDemoHash, watchProblems } from './helpers';

const PORT = 4179;
const settings = { samples: '24', saved: '4', seed: '5', frames: '0:5' };

let server: ChildProcess | null = null;

test.beforeAll(async () => {
  // A copy: another build may empty dist/ while this runs.
  if (!existsSync(resolve('dist/index.html'))) throw new Error('dist/index.html is missing: run `npm run build` (the Playwright web server does)');
  const root = mkdtempSync(join(tmpdir(), 'mocon-static-'));
  cpSync(resolve('dist'), join(root, 'tools', 'mocon'), { recursive: true });
  server = spawn('python3', ['-m', 'http.server', String(PORT), '--bind', '127.0.0.1', '--directory', root], { stdio: 'ignore' });
  for (let i = 0; i < 100; i++) {
    try {
      if ((await fetch(`http://127.0.0.1:${PORT}/tools/mocon/`)).ok) return;
    } catch {
      // not listening yet
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`python3 -m http.server did not answer on port ${PORT}`);
});

test.afterAll(() => {
  server?.kill();
});

test('dist/ from a plain static server, under a sub-path, no COOP/COEP: the demo tracks to the CLI hash', async ({ page }) => {
  test.setTimeout(120_000);
  const problems = watchProblems(page);
  const url = `http://127.0.0.1:${PORT}/tools/mocon/`;
  const response = await page.goto(url);
  const headers = response!.headers();
  expect(headers['cross-origin-opener-policy']).toBeUndefined();
  expect(headers['cross-origin-embedder-policy']).toBeUndefined();
  expect(await page.evaluate(() => crossOriginIsolated)).toBe(false);

  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 30_000 });
  for (const [k, v] of Object.entries(settings)) await page.fill(`#track-${k}`, v);
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 90_000 });
  expect(await page.locator('#track-hash').textContent()).toBe(cliDemoHash(settings));
  expect(await page.locator('#share-url').inputValue()).toMatch(new RegExp(`^${url}#v=2&src=demo&`));
  expect(problems).toEqual([]);
});
