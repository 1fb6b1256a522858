// The shared link's scene field: a preset survives a round trip, no field is
// the flat ground, and anything else (a mesh file's name, a typo) is an error
// naming the field.
import { describe, expect, it } from 'vitest';

import { PRESET_NAMES } from '../../web/src/scene/presets';
import { decodeShare, encodeShare, type ShareState } from '../../web/src/ui/share-link';

const base: ShareState = {
  source: { kind: 'demo' },
  settings: { samples: 32, saved: 4, seed: 3, first: 0, last: 9, prior: false, refine: false, mode: 'paper', lineage: 0, floor: 'lowest', smooth: 'off' },
  run: false,
};

describe('share link scene', () => {
  it('carries a preset by name and restores it', () => {
    for (const scene of PRESET_NAMES) {
      const text = encodeShare({ ...base, scene });
      expect(text).toContain(`scene=${scene}`);
      expect(decodeShare(text, false)).toEqual({ ...base, scene });
    }
  });

  it('the flat ground has no scene field', () => {
    expect(encodeShare({ ...base, scene: null })).not.toContain('scene');
    expect(decodeShare(encodeShare(base), false)!.scene).toBeUndefined();
  });

  it('another scene name, or a mesh file, is an error naming the field', () => {
    const link = (scene: string): string => `#v=1&src=demo&samples=32&saved=4&seed=3&frames=0:9&scene=${scene}`;
    expect(() => decodeShare(link('castle'), false))
      .toThrow("shared link: scene: one of stairs, box, slope expected (links carry preset scenes only), got 'castle'");
    expect(() => decodeShare(link('terrain.obj'), false)).toThrow(/^shared link: scene: .*got 'terrain\.obj'$/);
  });
});
