// The run key: what a tracked result was made from (the tracker's settings,
// cost weights, sampling distribution, scene, refinement and engine), so a
// result is reused only by a run that would make the same bits. The batch's
// sidecars and the evaluation's run cache both key on it (job-key.ts hashes it).
import type { CharacterOptions, Core, CostWeights } from '../engine/core';
import { TABLE4_STAGES } from '../refine/index';
import type { SceneInput } from '../scene/index';
import { DEFAULT_SETTINGS, DEFAULT_STD, DEFAULT_WEIGHTS, type TrackSettings } from '../tracking/tracker';
import { sha256Hex } from './manifest';
import type { RunKey } from './sidecar';
import { wasmSha256 } from './job-key';

export async function runKey(
  core: Core, settings: Partial<TrackSettings>, mjcf: string, scene: SceneInput | null = null, refine = false, weights: CostWeights = DEFAULT_WEIGHTS,
  options: CharacterOptions = {},
): Promise<RunKey> {
  const s = { ...DEFAULT_SETTINGS, ...settings };
  return {
    settings: {
      // JSON has no Infinity: null is "no limit" (the robust mode's cost bound)
      ...s, last: Number.isFinite(s.last) ? s.last : null, costBound: Number.isFinite(s.costBound) ? s.costBound : null,
      // only the evaluation stops at a fall; off: no key (earlier sidecars stay complete)
      stopAtFall: s.stopAtFall || undefined,
      // offsets drawn afresh (lineage 0): no key (earlier sidecars stay complete)
      lineage: s.lineage || undefined,
      // one frame per sampling window, the rule before windows: no key (earlier sidecars stay complete)
      window: s.window === 1 ? undefined : s.window,
      // the floor at the lowest point, the rule before 'contact': no key (earlier sidecars stay complete)
      floor: s.floor === 'lowest' ? undefined : s.floor,
      weights, distribution: { kind: 'gaussian-around-reference', std: DEFAULT_STD },
      // a scene's name and the sha256 of its description; flat ground: no key (sidecars of flat runs stay complete)
      scene: scene ? { name: scene.name, sha256: sha256Hex(new Uint8Array(scene.description.buffer, scene.description.byteOffset, scene.description.byteLength)) } : undefined,
      // refined first: the Table 4 stages; not refined: no key (earlier sidecars stay complete)
      refine: refine ? { stages: TABLE4_STAGES } : undefined,
      // the character's options are in its MJCF (characterSha256) but for the force limits, which only the PD clamp
      // reads: their scale; Table 1's: no key (earlier sidecars stay complete)
      forceScale: (options.forceScale ?? 1) === 1 ? undefined : options.forceScale,
    },
    engine: {
      version: core.version(),
      wasmSha256: wasmSha256(),
      characterSha256: sha256Hex(mjcf),
      prior: null,
    },
  };
}
