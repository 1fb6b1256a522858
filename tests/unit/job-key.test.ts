// The key rules every resumable job shares (web/src/batch/job-key.ts).
import { describe, expect, it } from 'vitest';

import { canonicalJson, differText, keyDifferences, keyHash } from '../../web/src/batch/job-key';

describe('canonicalJson', () => {
  it('sorts object keys at every level and keeps array order', () => {
    expect(canonicalJson({ b: 1, a: { d: [3, { z: 1, y: 2 }], c: 'x' } })).toBe('{"a":{"c":"x","d":[3,{"y":2,"z":1}]},"b":1}');
    expect(canonicalJson([2, 1])).not.toBe(canonicalJson([1, 2]));
  });

  it('leaves out undefined fields, so that adding one as undefined changes no key', () => {
    expect(canonicalJson({ a: 1, lineage: undefined })).toBe(canonicalJson({ a: 1 }));
    expect(canonicalJson({ a: null })).not.toBe(canonicalJson({ a: 1 }));
    expect(canonicalJson(undefined)).toBe('null');
  });
});

describe('keyDifferences', () => {
  const want = { format: 'f/1', settings: { seed: 1, samples: 100 }, engine: { version: 'v', wasmSha256: 'a' } };

  it('is empty for the same key in another key order', () => {
    expect(keyDifferences({ engine: { wasmSha256: 'a', version: 'v' }, settings: { samples: 100, seed: 1 }, format: 'f/1' }, want)).toEqual([]);
  });

  it("names the fields of this run's key that differ or are missing, in its order", () => {
    expect(keyDifferences({ ...want, engine: { version: 'v', wasmSha256: 'b' }, settings: { seed: 2, samples: 100 } }, want)).toEqual(['settings', 'engine']);
    expect(keyDifferences({ settings: want.settings, engine: want.engine }, want)).toEqual(['format']);
  });

  it('ignores fields only the kept key has (a field the key no longer holds)', () => {
    expect(keyDifferences({ ...want, output: 'x.npz', dropped: 3 }, want)).toEqual([]);
  });

  it('finds a kept key that is not an object different in every field', () => {
    for (const bad of [null, 'x', 3, [want]]) expect(keyDifferences(bad, want)).toEqual(['format', 'settings', 'engine']);
  });

  it('says them as a message does', () => {
    expect(differText(['engine'])).toBe('engine differs');
    expect(differText(['settings', 'engine'])).toBe('settings, engine differ');
  });
});

describe('keyHash', () => {
  it('is the sha256 of the canonical JSON: the same for the same key in any order, another for another key', () => {
    expect(keyHash({ a: 1, b: [1, 2] })).toMatch(/^[0-9a-f]{64}$/);
    expect(keyHash({ b: [1, 2], a: 1 })).toBe(keyHash({ a: 1, b: [1, 2] }));
    expect(keyHash({ a: 1, b: [2, 1] })).not.toBe(keyHash({ a: 1, b: [1, 2] }));
  });
});
