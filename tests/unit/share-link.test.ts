// The shareable link's fragment: settings, seed, prior on/off and the source
// survive a round trip; a new link writes every setting that has a default;
// a version-1 link (written before the defaults changed) keeps the meaning
// its absent fields had; a link asking for what this build cannot do (the
// learned prior without models/prior.onnx) or with a malformed field is an
// error naming the field.
import { describe, expect, it } from 'vitest';

import { decodeShare, encodeShare, type ShareState } from '../../web/src/ui/share-link';
import { defaultSettings, type Settings } from '../../web/src/ui/settings';

const state = (over: Partial<Settings> = {}): ShareState => ({
  source: { kind: 'demo' },
  settings: { samples: 48, saved: 6, seed: 7, first: 0, last: 29, prior: false, refine: false, mode: 'paper', lineage: 0, floor: 'lowest', smooth: 'off', ...over },
  run: true,
});

const V1 = '#v=1&src=demo&samples=48&saved=6&seed=7&frames=0:29';
const V2 = '#v=2&src=demo&samples=48&saved=6&seed=7&frames=0:29';

describe('share link', () => {
  it('round-trips settings, seed and the prior switch', () => {
    for (const prior of [false, true]) {
      const text = encodeShare(state({ prior }));
      expect(text).toContain(`prior=${prior ? 1 : 0}`);
      expect(decodeShare(`#${text}`, true)).toEqual(state({ prior }));
    }
    const clip: ShareState = { ...state(), source: { kind: 'clip', name: 'walk.bvh', bytes: new TextEncoder().encode('HIERARCHY…') } };
    expect(decodeShare(encodeShare(clip), false)).toEqual(clip);
    // a DeepMimic clip (.txt) travels too; another extension names the field
    const txt: ShareState = { ...clip, source: { kind: 'clip', name: 'humanoid3d_walk.txt', bytes: new TextEncoder().encode('{"Loop": "wrap", "Frames": []}') } };
    expect(decodeShare(encodeShare(txt), false)).toEqual(txt);
    const exe: ShareState = { ...clip, source: { kind: 'clip', name: 'walk.exe', bytes: new Uint8Array([1]) } };
    expect(() => decodeShare(encodeShare(exe), false)).toThrow(/name: a file name ending in \.npz, \.json, \.bvh, \.txt expected, got 'walk\.exe'/);
  });

  it('a new link writes every setting that has a default, so it means the same whatever the defaults become', () => {
    const text = encodeShare(state({ mode: 'robust', lineage: 0.9, floor: 'contact' }));
    for (const field of ['v=2', 'prior=0', 'refine=0', 'mode=robust', 'lineage=0.9', 'floor=contact', 'smooth=off']) expect(text).toContain(field);
    expect(encodeShare(state())).toContain('mode=paper');
    expect(encodeShare(state())).toContain('lineage=0');
    expect(encodeShare(state())).toContain('floor=lowest');
  });

  it('the defaults: robust mode, prior off, lineage 0.9, floor where the feet rest; a version-2 link without a field takes them', () => {
    expect(defaultSettings()).toMatchObject({ mode: 'robust', saved: 400, prior: false, refine: false, lineage: 0.9, floor: 'contact' });
    expect(decodeShare(V2, true)!.settings).toMatchObject({ mode: 'robust', prior: false, refine: false, lineage: 0.9, floor: 'contact' });
    // beside the prior ρ is 0: it applies to Gaussian sampling only
    expect(decodeShare(`${V2}&prior=1`, true)!.settings.lineage).toBe(0);
  });

  it('a version-1 link keeps what its absent fields meant then: paper mode, prior as the build had it, offsets afresh, the lowest point', () => {
    expect(decodeShare(V1, false)!.settings).toMatchObject({ mode: 'paper', prior: false, refine: false, lineage: 0, floor: 'lowest' });
    expect(decodeShare(V1, true)!.settings.prior).toBe(true);
    expect(decodeShare(`${V1}&prior=0&mode=robust&lineage=0.9`, true)!.settings).toMatchObject({ mode: 'robust', prior: false, lineage: 0.9, floor: 'lowest' });
  });

  it('asking for a prior this build lacks, or a malformed switch, is an error naming the field', () => {
    expect(() => decodeShare(encodeShare(state({ prior: true })), false)).toThrow(/^shared link: prior: the learned prior is asked for, but this build has none/);
    expect(() => decodeShare(`${V1}&prior=yes`, true)).toThrow("shared link: prior: 0 or 1 expected, got 'yes'");
    expect(decodeShare(encodeShare(state()), false)!.settings.prior).toBe(false);
  });

  it('carries the input cleaning; a link without it (made before it existed, v1 or v2) tracks its input as it was; a bad one names the field', () => {
    for (const smooth of ['auto', 'on', 'off'] as const) {
      const text = encodeShare(state({ smooth }));
      expect(text).toContain(`smooth=${smooth}`);
      expect(decodeShare(text, false)).toEqual(state({ smooth }));
    }
    expect(decodeShare(V1, false)!.settings.smooth).toBe('off');
    expect(decodeShare(V2, false)!.settings.smooth).toBe('off');
    expect(() => decodeShare(`${V2}&smooth=yes`, false)).toThrow("shared link: smooth: one of auto, on, off expected, got 'yes'");
  });

  it('carries the refine switch; a malformed one names the field', () => {
    const text = encodeShare(state({ refine: true }));
    expect(text).toContain('refine=1');
    expect(decodeShare(text, false)).toEqual(state({ refine: true }));
    expect(decodeShare(V1, false)!.settings.refine).toBe(false);
    expect(() => decodeShare(`${V1}&refine=2`, false)).toThrow("shared link: refine: 0 or 1 expected, got '2'");
  });

  it('carries the control mode; an unknown one names the field', () => {
    const text = encodeShare(state({ mode: 'robust' }));
    expect(text).toContain('mode=robust');
    expect(decodeShare(text, false)).toEqual(state({ mode: 'robust' }));
    expect(() => decodeShare(`${V2}&mode=fast`, false)).toThrow("shared link: mode: one of paper, robust expected, got 'fast'");
  });

  it('carries the floor rule; an unknown one names the field', () => {
    for (const floor of ['contact', 'lowest'] as const) expect(decodeShare(encodeShare(state({ floor })), false)).toEqual(state({ floor }));
    expect(() => decodeShare(`${V2}&floor=median`, false)).toThrow("shared link: floor: one of contact, lowest expected, got 'median'");
  });

  it('carries the lineage ρ; a bad one, or one beside the prior, names the field', () => {
    const text = encodeShare(state({ mode: 'robust', lineage: 0.9 }));
    expect(text).toContain('lineage=0.9');
    expect(decodeShare(text, true)).toEqual(state({ mode: 'robust', lineage: 0.9 }));
    const plain = `${V1}&prior=0`;
    for (const bad of ['1', '-0.1', 'x', '', 'NaN', 'Infinity']) {
      expect(() => decodeShare(`${plain}&lineage=${bad}`, false)).toThrow(`shared link: lineage: must be a number in [0, 0.99], got '${bad}'`);
    }
    expect(() => decodeShare(`${plain.replace('prior=0', 'prior=1')}&lineage=0.9`, true))
      .toThrow(/^shared link: lineage: applies to Gaussian sampling: switch the prior off/);
  });

  it('an unknown version names the field', () => {
    expect(() => decodeShare(V1.replace('v=1', 'v=3'), false)).toThrow("shared link: v: version 1 or 2 expected, got '3'");
  });
});
