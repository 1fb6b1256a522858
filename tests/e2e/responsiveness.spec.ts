// How busy the page's own thread is while tracking, and with what: the
// browser's long tasks (PerformanceObserver 'longtask'), the page's handlers
// (the app's performance.measure entries "mocon:<message type>") and the
// renders, which happen in the render worker and are mirrored on the page as
// "mocon:render" (from issuing the frame to the GPU finishing it). Headless
// Chromium renders WebGL in software (SwiftShader), so drawing costs far
// more CPU here than on a GPU; to split the page's own work from drawing,
// the same run is repeated in one test with the 3D view shrunk to a few
// pixels. Each long task is listed with the page's measured work it holds.
// Nothing here asserts a duration (they depend on the machine and its
// load); the assertions are on counts: the scene renders only when
// something changed, at most once per tracked frame, and not at all while
// nothing changes.
import { expect, test, type Page } from '@playwright/test';

import { watchProblems } from './helpers';

const FRAMES = 24;
const settings = { samples: '100', saved: '10', seed: '3', frames: `0:${FRAMES}` };

interface Span { name: string; start: number; duration: number }
interface Phase { label: string; t0: number; seconds: number; renders: Span[]; own: Span[]; tasks: Span[] }

async function trackAndMeasure(page: Page, label: string): Promise<Phase> {
  const t0 = await page.evaluate(() => performance.now());
  await page.click('#track-start');
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/, { timeout: 200_000 });
  await expect(page.locator('#track-status')).toHaveText(new RegExp(`: ${FRAMES + 1} frames in`));
  const { measures, longTasks } = await page.evaluate(() => ({
    measures: performance.getEntriesByType('measure').filter((m) => m.name.startsWith('mocon:'))
      .map((m) => ({ name: m.name, start: m.startTime, duration: m.duration })),
    longTasks: (window as unknown as { longTasks: { start: number; duration: number }[] }).longTasks.map((t) => ({ name: 'longtask', ...t })),
  }));
  // the run: from Track to the result shown (the 'done' handler included)
  const done = measures.find((m) => m.name === 'mocon:done' && m.start >= t0)!;
  const end = done.start + done.duration;
  const inRun = (s: Span): boolean => s.start >= t0 && s.start <= end;
  return {
    label, t0, seconds: (end - t0) / 1000,
    renders: measures.filter((m) => m.name === 'mocon:render' && inRun(m)),
    own: measures.filter((m) => m.name !== 'mocon:render' && inRun(m)),
    tasks: longTasks.filter(inRun),
  };
}

const sum = (xs: Span[]): number => xs.reduce((a, x) => a + x.duration, 0);
const max = (xs: Span[]): number => Math.max(0, ...xs.map((x) => x.duration));

function report(p: Phase): string {
  const byType = new Map<string, Span[]>();
  for (const m of p.own) byType.set(m.name, [...(byType.get(m.name) ?? []), m]);
  const overlaps = (t: Span, m: Span): boolean => m.start < t.start + t.duration && m.start + m.duration > t.start;
  const withRender = p.tasks.filter((t) => p.renders.some((r) => overlaps(t, r))).length;
  return [
    `${p.label}: ${FRAMES} frames tracked in ${p.seconds.toFixed(1)} s`,
    `  long tasks ${p.tasks.length}, ${sum(p.tasks).toFixed(0)} ms in all (${((100 * sum(p.tasks)) / (1000 * p.seconds)).toFixed(0)} % of the run), max ${max(p.tasks).toFixed(0)} ms; ${withRender} of them overlap a render`,
    `  renders ${p.renders.length} in the render worker (issued → GPU done: ${sum(p.renders).toFixed(0)} ms in all, max ${max(p.renders).toFixed(0)} ms)`,
    `  page's own work ${sum(p.own).toFixed(0)} ms in all: ${[...byType].map(([k, v]) => `${k.slice(6)} ×${v.length} max ${max(v).toFixed(1)} ms`).join(', ')}`,
    ...p.tasks.map((t) => `  long task at ${((t.start - p.t0) / 1000).toFixed(2)} s, ${t.duration.toFixed(0)} ms, holding: ${
      p.own.filter((m) => overlaps(t, m)).map((m) => `${m.name.slice(6)} ${m.duration.toFixed(1)} ms`).join(', ') || 'none of the page\'s measured work'}`),
  ].join('\n');
}

test('tracking: the page renders only on change; its own work vs drawing, reported', async ({ page }, testInfo) => {
  test.setTimeout(300_000);
  const problems = watchProblems(page);
  await page.addInitScript(() => {
    const w = window as unknown as { longTasks: { start: number; duration: number }[] };
    w.longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) w.longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.setViewportSize({ width: 1200, height: 800 });
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  for (const [k, v] of Object.entries(settings)) await page.fill(`#track-${k}`, v);

  const full = await trackAndMeasure(page, 'view 1200×800');

  // Idle after the run, timeline paused: no renders at all.
  if ((await page.locator('#tl-play').getAttribute('aria-pressed')) === 'true') await page.click('#tl-play');
  const idle = await page.evaluate(async () => {
    // camera damping settles: wait for 2.5 s without a render (at most 30 s).
    // On a slow 2-core machine a software-rendered frame took up to 2.4 s, and
    // with a 500 ms window one render still came after it (twice); a render
    // loop is never quiet for 2.5 s, so the check below still catches one
    const lastRender = (): number => Math.max(0, ...performance.getEntriesByName('mocon:render').map((m) => m.startTime + m.duration));
    for (const end = performance.now() + 30_000; performance.now() < end && performance.now() - lastRender() < 2500; ) {
      await new Promise((r) => setTimeout(r, 100));
    }
    const t = performance.now();
    await new Promise((r) => setTimeout(r, 1500));
    return performance.getEntriesByName('mocon:render').filter((m) => m.startTime > t).length;
  });

  await page.locator('#view').evaluate((el: HTMLElement) => Object.assign(el.style, { inset: 'auto', width: '8px', height: '6px' }));
  const tiny = await trackAndMeasure(page, 'view 8×6 (drawing ~free)');

  const text = `${report(full)}\n${report(tiny)}\ntracking time, full view / tiny view: ${(full.seconds / tiny.seconds).toFixed(2)}\nrenders while idle for 1.5 s: ${idle}`;
  console.log(text);
  await testInfo.attach('responsiveness', { body: text, contentType: 'text/plain' });

  for (const p of [full, tiny]) {
    expect(p.own.some((m) => m.name === 'mocon:candidates')).toBe(true);
    expect(p.renders.length).toBeGreaterThan(0);
    // on demand: at most one render per tracked frame, plus a few (start, camera damping)
    expect(p.renders.length).toBeLessThanOrEqual(FRAMES + 10);
  }
  expect(idle).toBe(0);
  expect(problems).toEqual([]);
});
