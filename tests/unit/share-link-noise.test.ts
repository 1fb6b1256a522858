// The link's `noise=` key: the demo with the app's "test with noise" level
// survives a round trip; a link without it runs the clean demo; a bad level,
// or noise on a clip, is an error naming the field.
import { describe, expect, it } from 'vitest';

import { decodeShare, encodeShare, type ShareState } from '../../web/src/ui/share-link';

const settings = { samples: 48, saved: 6, seed: 7, first: 0, last: 29, prior: false, refine: false, mode: 'robust' as const, lineage: 0.9, floor: 'contact' as const, smooth: 'off' as const };
const V2 = '#v=2&src=demo&samples=48&saved=6&seed=7&frames=0:29&prior=0&refine=0&mode=robust&lineage=0.9&floor=contact';

describe('share link noise', () => {
  it('round-trips the demo at each noise level and writes noise= only when there is noise', () => {
    for (const noise of [1, 2, 3] as const) {
      const state: ShareState = { source: { kind: 'demo', noise }, settings, run: true };
      const text = encodeShare(state);
      expect(new URLSearchParams(text).get('noise')).toBe(String(noise));
      expect(decodeShare(text, false)).toEqual(state);
    }
    expect(encodeShare({ source: { kind: 'demo' }, settings, run: false })).not.toContain('noise');
  });

  it('a link without noise=, or with noise=0, runs the clean demo', () => {
    expect(decodeShare(V2, false)!.source).toEqual({ kind: 'demo' });
    expect(decodeShare(`${V2}&noise=0`, false)!.source).toEqual({ kind: 'demo' });
  });

  it('refuses a level perturb does not have, and noise on a clip', () => {
    for (const bad of ['4', '-1', '2.5', 'high', '']) expect(() => decodeShare(`${V2}&noise=${bad}`, false)).toThrow(/shared link: noise: one of 0, 1, 2, 3 expected/);
    const clip = encodeShare({ source: { kind: 'clip', name: 'walk.json', bytes: new TextEncoder().encode('{}') }, settings, run: false });
    expect(() => decodeShare(`${clip}&noise=2`, false)).toThrow(/shared link: noise: applies to the demo \(src=demo\), not to a clip/);
  });
});
