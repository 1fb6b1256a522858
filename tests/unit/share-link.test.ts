// The shareable link's fragment: settings, seed, prior on/off and the source
// survive a round trip; a link asking for what this build cannot do (the
// learned prior without models/prior.onnx) or with a malformed field is an
// error naming the field.
import { describe, expect, it } from 'vitest';

import { decodeShare, encodeShare, type ShareState } from '../../web/src/ui/share-link';
import { defaultSettings } from '../../web/src/ui/settings';
import type { ModeName } from '../../web/src/tracking/modes';

const state = (prior: boolean, refine = false, mode: ModeName = 'paper', lineage = 0): ShareState => ({
  source: { kind: 'demo' },
  settings: { samples: 48, saved: 6, seed: 7, first: 0, last: 29, prior, refine, mode, lineage },
  run: true,
});

describe('share link', () => {
  it('round-trips settings, seed and the prior switch', () => {
    for (const prior of [false, true]) {
      const text = encodeShare(state(prior));
      expect(text).toContain(`prior=${prior ? 1 : 0}`);
      expect(decodeShare(`#${text}`, true)).toEqual(state(prior));
    }
    const clip: ShareState = { ...state(false), source: { kind: 'clip', name: 'walk.bvh', bytes: new TextEncoder().encode('HIERARCHY…') } };
    expect(decodeShare(encodeShare(clip), false)).toEqual(clip);
  });

  it('without a prior field the link takes this build\'s default', () => {
    const text = '#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29';
    expect(decodeShare(text, false)!.settings.prior).toBe(false);
    expect(decodeShare(text, true)!.settings.prior).toBe(true);
    expect(defaultSettings(true).prior).toBe(true);
    expect(defaultSettings(false).prior).toBe(false);
  });

  it('asking for a prior this build lacks, or a malformed switch, is an error naming the field', () => {
    expect(() => decodeShare(encodeShare(state(true)), false)).toThrow(/^shared link: prior: the learned prior is asked for, but this build has none/);
    expect(() => decodeShare('#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29&prior=yes', true))
      .toThrow("shared link: prior: 0 or 1 expected, got 'yes'");
    expect(decodeShare(encodeShare(state(false)), false)!.settings.prior).toBe(false);
  });

  it('carries the refine switch; links without it do not refine; a malformed one names the field', () => {
    const text = encodeShare(state(false, true));
    expect(text).toContain('refine=1');
    expect(decodeShare(text, false)).toEqual(state(false, true));
    expect(encodeShare(state(false))).not.toContain('refine');
    expect(decodeShare('#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29', false)!.settings.refine).toBe(false);
    expect(defaultSettings(true).refine).toBe(false);
    expect(() => decodeShare('#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29&refine=2', false))
      .toThrow("shared link: refine: 0 or 1 expected, got '2'");
  });

  it('carries the control mode; links without it are in paper mode; an unknown one names the field', () => {
    const text = encodeShare(state(false, false, 'robust'));
    expect(text).toContain('mode=robust');
    expect(decodeShare(text, false)).toEqual(state(false, false, 'robust'));
    expect(encodeShare(state(false))).not.toContain('mode');
    expect(decodeShare('#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29', false)!.settings.mode).toBe('paper');
    expect(defaultSettings(true)).toMatchObject({ mode: 'paper', saved: 20 });
    expect(() => decodeShare('#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29&mode=fast', false))
      .toThrow("shared link: mode: one of paper, robust expected, got 'fast'");
  });

  it('carries the lineage ρ; links without it draw offsets afresh; a bad one, or one beside the prior, names the field', () => {
    const text = encodeShare(state(false, false, 'robust', 0.9));
    expect(text).toContain('lineage=0.9');
    expect(decodeShare(text, true)).toEqual(state(false, false, 'robust', 0.9));
    expect(encodeShare(state(false))).not.toContain('lineage');
    const plain = '#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29&prior=0';
    expect(decodeShare(plain, false)!.settings.lineage).toBe(0);
    expect(defaultSettings(true).lineage).toBe(0);
    for (const bad of ['1', '-0.1', 'x', '', 'NaN', 'Infinity']) {
      expect(() => decodeShare(`${plain}&lineage=${bad}`, false)).toThrow(`shared link: lineage: must be a number in [0, 0.99], got '${bad}'`);
    }
    expect(() => decodeShare(`${plain.replace('prior=0', 'prior=1')}&lineage=0.9`, true))
      .toThrow(/^shared link: lineage: applies to Gaussian sampling: switch the prior off/);
  });
});
