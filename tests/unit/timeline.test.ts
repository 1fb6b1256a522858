// Timeline playback steps (web/src/ui/timeline.ts): speed is frames per
// tick, the end wraps when looping and stops on the last frame otherwise.
import { describe, expect, it } from 'vitest';

import { advance } from '../../web/src/ui/timeline';

describe('timeline advance', () => {
  it('moves by the frames given (speed × fps × dt) inside the clip', () => {
    expect(advance(3, 0.5, 30, true)).toEqual({ position: 3.5, ended: false });
    expect(advance(3, 2 * 30 * 0.1, 30, false)).toEqual({ position: 9, ended: false }); // 2× for 0.1 s at 30 fps
  });

  it('wraps past the end when looping', () => {
    expect(advance(29.5, 1, 30, true)).toEqual({ position: 0.5, ended: false });
    expect(advance(10, 65, 30, true)).toEqual({ position: 15, ended: false });
  });

  it('stops on the last frame when not looping', () => {
    expect(advance(29.5, 1, 30, false)).toEqual({ position: 29, ended: true });
    expect(advance(28, 1.5, 30, false)).toEqual({ position: 29.5, ended: false });
  });
});
