// Honest about failures: a motion no character can follow (the body leaps
// 1.5 m into the air and hangs there) is tracked; the status gives the one
// success rule's verdict (the first failed frame and why) and the frames the
// tracker gave up on, those are marked on the timeline one by one, and the
// result is still shown. Nothing about it is an error of the page.
import { expect, test } from '@playwright/test';

import { dropFile, watchProblems } from './helpers';

const FRAMES = 30;
// Most still frames on the ground: the default floor rule stands the motion
// on the median lowest point of its still frames, which must be the ground's
// (with most of them in the air, the standing frames would be underground).
const LEAP_AT = 18;

/** Our JSON motion format (docs/motion.md): SMPL rest pose, upright (z-up), leaping at LEAP_AT. */
function leapingMotion(): string {
  const pose = [Math.PI / 2, 0, 0, ...new Array(69).fill(0)];
  return JSON.stringify({
    format: 'mocon-motion', version: 1, fps: 30, frames: FRAMES,
    trans: Array.from({ length: FRAMES }, (_, f) => [0, 0, f < LEAP_AT ? 0.95 : 2.45]),
    poses: Array.from({ length: FRAMES }, () => pose),
  });
}

test('frames that fail are listed and marked on the timeline, the result still shown', async ({ page }) => {
  test.setTimeout(180_000);
  const problems = watchProblems(page);
  await page.goto('/');
  await expect(page.locator('#motion-name')).toHaveText('demo', { timeout: 20_000 });
  await dropFile(page, 'leap.json', leapingMotion());
  await expect(page.locator('#motion-name')).toHaveText('leap.json', { timeout: 20_000 });
  await expect(page.locator('#motion-frames')).toHaveText(String(FRAMES));

  for (const [k, v] of Object.entries({ samples: '24', saved: '4', seed: '1', frames: `0:${FRAMES - 1}` })) await page.fill(`#track-${k}`, v);
  // the default sampling, a Gaussian around the reference (the prior is off)
  await expect(page.locator('#track-prior')).not.toBeChecked();
  await page.click('#track-start');
  // the verdict, then the frames given up and where the character fell (or that it failed on its cost and did not fall)
  const line = /^failed at frame (\d+): (.+) \(frames given up: ([\d, ]+) \((fell at \d+|it did not fall: given up on its cost bound or off track)\)\): \d+ frames in/;
  await expect(page.locator('#track-status')).toHaveText(line, { timeout: 150_000 });
  const status = (await page.locator('#track-status').textContent())!;
  const [, firstFailed, reason, givenUp] = line.exec(status)!;
  const failed = givenUp.split(', ').map(Number);
  console.log(status);
  expect(failed.length).toBeGreaterThan(0);
  for (const f of failed) expect(f).toBeGreaterThanOrEqual(LEAP_AT - 1); // nothing fails before the leap
  expect(Number(firstFailed)).toBeGreaterThanOrEqual(LEAP_AT - 1); // (an off-track window would fail from its first frame: here 0)

  // One mark per failed frame, at its place on the timeline.
  const marks = page.locator('#tl-marks .tl-fail');
  await expect(marks).toHaveCount(failed.length);
  expect(await marks.evaluateAll((els) => els.map((e) => e.getAttribute('title')))).toEqual(failed.map((f) => `tracking failed at frame ${f}`));
  await expect(page.locator('#tl-marks')).toHaveAttribute('title', `${failed.length} failed frames`);
  const lefts = await marks.evaluateAll((els) => els.map((e) => parseFloat((e as HTMLElement).style.left)));
  const result = Number(/ (\d+) frames in/.exec(status)![1]);
  lefts.forEach((l, i) => expect(l).toBeCloseTo((100 * failed[i]) / (result - 1), 3));

  // The result is shown all the same: plots, metrics, hash, exports.
  await expect(page.locator('#results')).toBeVisible();
  await expect(page.locator('#plots .uplot')).toHaveCount(6);
  await expect(page.locator('#track-hash')).toHaveText(/^[0-9a-f]{64}$/);
  await expect(page.locator('#export-npz')).toBeEnabled();
  await expect(page.locator('#messages')).toBeHidden();
  // The metrics table's verdict is the status's: one success rule.
  const verdict = page.locator('#metrics tbody tr').last().locator('td');
  await expect(verdict.first()).toHaveText('run');
  await expect(verdict.last()).toHaveText(`failed at frame ${firstFailed}: ${reason}`);
  expect(problems).toEqual([]);
});
