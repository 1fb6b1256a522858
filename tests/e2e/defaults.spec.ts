// The defaults a new user gets, and the links written before them.
// Track on the demo with the page's form untouched (robust mode, 1000
// samples, 400 saved states, frames 0:89, Gaussian lineage ρ 0.9, the floor
// where the feet rest, the learned prior off) succeeds by the one success
// rule, gives `mocon track demo --frames 0:89`'s result hash (no other
// options: the CLI's defaults are the page's), and its metrics table shows
// the numbers of the CLI's --json summary, formatted as the table formats
// them. A version-1 link keeps the meaning its absent fields had (the prior
// on, this build having one, the paper mode, ρ 0, the floor at the lowest
// point) and reproduces its old run; the link the page then writes is
// version 2 and names every setting. Picking a floor rule moves the ghost.
import { expect, test, type Page } from '@playwright/test';

import { fmt } from '../../web/src/ui/dom';
import type { MotionFigures } from '../../web/src/tracking/summary';
import { cliDemoRun, expectLinkReproduces, expectResultHash, watchProblems } from './helpers';

/** A number as the metrics table prints it (web/src/ui/metrics-summary.ts): '–' when not measurable. */
const num = (v: number | null, digits: number): string => (v === null || !Number.isFinite(v) ? '–' : fmt(v, digits));

/** The metrics table's body: label → the cells after it. */
async function metricsTable(page: Page): Promise<Map<string, string[]>> {
  const rows = await page.locator('#metrics tbody tr').evaluateAll((trs) => trs.map((tr) => Array.from(tr.querySelectorAll('td'), (td) => td.textContent ?? '')));
  return new Map(rows.map(([label, ...cells]) => [label, cells]));
}

/** The fragment's fields, as a link carries them. */
const linkFields = (link: string): Record<string, string> => Object.fromEntries(new URLSearchParams(new URL(link).hash.slice(1)));

test('the page\'s defaults: Track on the demo succeeds, = the CLI with no options, the table shows the CLI\'s numbers', async ({ page }) => {
  test.setTimeout(900_000); // 90 frames × 1000 samples, once in Node and once in the page
  const cli = cliDemoRun(['--frames', '0:89']);
  console.log(`CLI: ${cli.success ? 'success' : `failed at frame ${cli.failedAt} (${cli.reason})`}, ${cli.frames} frames, ${cli.mode}, ${cli.sampling}, floor ${cli.settings.floor}, hash ${cli.resultHash}`);
  expect(cli).toMatchObject({ mode: 'robust', settings: { samples: 1000, saved: 400, seed: 1, first: 0, last: 89, lineage: 0.9, floor: 'contact' } });
  expect(cli.sampling).not.toMatch(/prior/);

  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  // the form as it opens: nothing here is filled in
  const form: [string, string][] = [
    ['#track-mode', 'robust'], ['#track-samples', '1000'], ['#track-saved', '400'], ['#track-seed', '1'],
    ['#track-frames', '0:89'], ['#track-lineage', '0.9'], ['#track-floor', 'contact'], ['#track-smooth', 'auto'],
  ];
  for (const [id, value] of form) await expect(page.locator(id)).toHaveValue(value);
  await expect(page.locator('#track-prior')).not.toBeChecked();
  await expect(page.locator('#track-refine')).not.toBeChecked();
  await expect(page.locator('#scene-select')).toHaveValue('flat');

  await page.click('#track-start');
  await expectResultHash(page, cli.resultHash, 840_000);
  const status = (await page.locator('#track-status').textContent())!;
  console.log(`page: ${status}`);
  expect(status).toMatch(/^success: 90 frames in /);
  expect(cli.success).toBe(true);

  const table = await metricsTable(page);
  const accuracy = cli.accuracy!;
  const input = cli.input!;
  const output = cli.output!;
  const pct = (v: number | null): string => (v === null ? '–' : num(100 * v, 1));
  /** the table's text of a row up to its counts, e.g. "12.3" of "12.3 (4/89)" */
  const lead = (cells: string[] | undefined): string[] => (cells ?? []).map((c) => c.replace(/ \(\d+\/\d+\)$/, ''));
  const both = (f: (x: MotionFigures) => string): string[] => [f(input), f(output)];
  expect(table.get('MPJPE / PA / global (mm)')).toEqual([`${num(accuracy.mpjpeMm, 1)} / ${num(accuracy.paMpjpeMm, 1)} / ${num(accuracy.globalMpjpeMm, 1)}`]);
  expect(table.get('acceleration error (mm/frame²)')).toEqual([num(accuracy.accelErrorMmPerFrame2, 2)]);
  expect(table.get('joint-angle error (°)')).toEqual([num(accuracy.jointAngleDeg, 1)]);
  expect(accuracy.jointAngleDeg).not.toBeNull();
  expect(table.get('floor penetration (mm)')).toEqual(both((x) => `${num(x.penetrationMeanMm, 1)} / ${num(x.penetrationMaxMm, 1)}`));
  expect(table.get('floating (mm)')).toEqual(both((x) => num(x.floatingMeanMm, 1)));
  expect(lead(table.get('foot sliding (%)'))).toEqual(both((x) => pct(x.skatingRatio)));
  expect(table.get('jitter (mm/frame²)')).toEqual(both((x) => num(x.jitterMmPerFrame2, 2)));
  expect(lead(table.get('unbalanced frames (%)'))).toEqual([pct(input.unbalancedRatio), 'simulated']);
  expect(table.get('run')).toEqual(['success']);
  expect(problems).toEqual([]);
});

test('a version-1 link reproduces its old run (paper mode, ρ 0, lowest floor); the page writes version 2 with every setting', async ({ page, context }) => {
  test.setTimeout(300_000);
  const settings = ['--samples', '48', '--saved', '6', '--seed', '11', '--frames', '0:5', '--no-prior'];
  const old = cliDemoRun([...settings, '--mode', 'paper', '--lineage', '0', '--floor', 'lowest']).resultHash;
  // the old meaning matters: today's defaults give another run
  expect(old).not.toBe(cliDemoRun(settings).resultHash);

  const problems = watchProblems(page);
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/#v=1&src=demo&samples=48&saved=6&seed=11&frames=0:5&prior=0&run=1');
  await expect(page.locator('#track-mode')).toHaveValue('paper');
  await expect(page.locator('#track-lineage')).toHaveValue('0');
  await expect(page.locator('#track-floor')).toHaveValue('lowest');
  await expect(page.locator('#track-prior')).not.toBeChecked();
  await expect(page.locator('#track-saved')).toHaveValue('6');
  await expectResultHash(page, old);

  const link = await page.locator('#share-url').inputValue();
  expect(linkFields(link)).toEqual({
    v: '2', src: 'demo', samples: '48', saved: '6', seed: '11', frames: '0:5',
    prior: '0', refine: '0', mode: 'paper', lineage: '0', floor: 'lowest', smooth: 'off', run: '1',
  });
  expect(problems).toEqual([]);
  // the version-2 link means the same run
  await expectLinkReproduces(context, link, old, async (fresh) => {
    await expect(fresh.locator('#track-mode')).toHaveValue('paper');
    await expect(fresh.locator('#track-floor')).toHaveValue('lowest');
  });
});

test('a version-1 link without prior= samples the learned prior, as it did when written (the build has one)', async ({ page }) => {
  test.setTimeout(300_000);
  const expected = cliDemoRun(['--samples', '48', '--saved', '6', '--seed', '11', '--frames', '0:5', '--prior', '--mode', 'paper', '--lineage', '0', '--floor', 'lowest']);
  expect(expected.sampling).toMatch(/prior/);
  const problems = watchProblems(page);
  await page.goto('/#v=1&src=demo&samples=48&saved=6&seed=11&frames=0:5&run=1');
  await expect(page.locator('#track-prior')).toBeChecked();
  await expect(page.locator('#track-lineage')).toHaveValue('0');
  await expect(page.locator('#track-mode')).toHaveValue('paper');
  await expectResultHash(page, expected.resultHash);
  expect(linkFields(await page.locator('#share-url').inputValue())).toMatchObject({ v: '2', prior: '1', lineage: '0', mode: 'paper', floor: 'lowest' });
  expect(problems).toEqual([]);
});

test('the floor select moves the ghost: the reference is read again on the rule picked', async ({ page }) => {
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await expect(page.locator('#reference-hash')).toHaveText(/^[0-9a-f]{64}$/);
  const contact = (await page.locator('#reference-hash').textContent())!;
  await page.selectOption('#track-floor', 'lowest');
  await expect(page.locator('#reference-hash')).not.toHaveText(contact, { timeout: 20_000 });
  await expect(page.locator('#reference-hash')).toHaveText(/^[0-9a-f]{64}$/);
  expect(linkFields(await page.locator('#share-url').inputValue())).toMatchObject({ floor: 'lowest' });
  await page.selectOption('#track-floor', 'contact');
  await expect(page.locator('#reference-hash')).toHaveText(contact, { timeout: 20_000 });
  expect(problems).toEqual([]);
});
