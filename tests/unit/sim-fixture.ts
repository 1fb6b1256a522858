// One character and its simulation for a describe block: loaded before its
// tests, freed after them.
import { afterAll, beforeAll } from 'vitest';

import type { Character, Sim } from '../../web/src/engine/core';
import { loadCoreNode } from '../../web/src/engine/load-node';

export function characterFixture(): { character: () => Character; sim: () => Sim } {
  let ch: Character | null = null;
  let sim: Sim | null = null;
  beforeAll(async () => {
    ch = (await loadCoreNode()).buildCharacter();
    sim = ch.simulate();
  });
  afterAll(() => {
    sim?.free();
    ch?.free();
  });
  const need = <T>(x: T | null): T => {
    if (x === null) throw new Error('characterFixture: used outside the tests of its describe block');
    return x;
  };
  return { character: () => need(ch), sim: () => need(sim) };
}
