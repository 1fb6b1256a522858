// `mocon refine IN --out OUT [--scene S]`: the kinematic refinement of a
// motion before tracking (Neural MoCon, Huang et al., CVPR 2022,
// supplementary Sec. 1.5, Table 4; docs/scenes.md), in the
// coordinates the file has: the output is the motion to hand to `mocon track`.
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';

import type { Command } from 'commander';

import { loadCoreNode } from '../engine/load-node';
import { demoMotion } from '../motion/demo';
import { formatOf, writeMotion } from '../motion/index';
import { motionOptions, readInput, readReport, type MotionCliOptions } from './motion-options';
import { resample, trim } from '../motion/process';
import type { ReferenceMotion } from '../motion/types';
import { groundOnScene, refineMotion, TABLE4_STAGES, type RefineResult } from '../refine/index';
import { sceneFromArg, type SceneInput } from '../scene/index';
import { DEMO, demoBvhPath, parseFrames } from './track';

export interface RefineCliOptions extends MotionCliOptions {
  out: string;
  scene?: string;
  frames?: string;
  ground?: boolean;
}

const mm = (m: number): string => (1000 * m).toFixed(1);

/** What a refinement changed, one line (also in `mocon track --refine`'s summary). */
export function refineChange(r: RefineResult): string {
  const low = (c: Float64Array): number => c.reduce((a, b) => Math.min(a, b), Infinity);
  const sinking = (c: Float64Array): number => c.filter((v) => v < -0.005).length;
  return `lowest clearance above the scene: input ${mm(low(r.clearanceBefore))} mm, refined ${mm(low(r.clearanceAfter))} mm` +
    ` | frames more than 5 mm in it: ${sinking(r.clearanceBefore)} -> ${sinking(r.clearanceAfter)}` +
    ` | mean joint shift ${mm(r.meanJointShift)} mm`;
}

/** The summary `mocon refine` prints: per stage the terms, then what changed. */
export function refineSummary(r: RefineResult, sceneName: string, out: string): string {
  const lines = [
    `refined ${r.motion.frames} frames at 30 Hz in ${r.seconds.toFixed(1)} s on ${sceneName} -> ${out}`,
    ...r.stages.map((s, i) =>
      `  stage ${i + 1}: data ${s.data.toExponential(3)}  prior ${s.prior.toExponential(3)}  shape ${s.shape.toExponential(3)}  ` +
      `kinetic ${s.kinetic.toExponential(3)}  interaction ${s.interaction.toExponential(3)}  (${s.sweeps} sweeps)`),
    refineChange(r),
  ];
  return lines.join('\n');
}

export async function runRefine(input: string, o: RefineCliOptions, log: (s: string) => void = (s) => process.stderr.write(s + '\n')): Promise<RefineResult> {
  const outFormat = formatOf(o.out);
  const [first, last] = parseFrames(o.frames);
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(input === DEMO ? demoBvhPath() : input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  let motion: ReferenceMotion = readInput(bytes, basename(input), o, input === DEMO ? () => demoMotion(new TextDecoder().decode(bytes)) : null);
  const readLines = readReport(motion);
  if (readLines) log(readLines);
  motion = resample(motion, 30);
  if (first >= motion.frames) throw new Error(`--frames: the motion has ${motion.frames} frames at 30 Hz, cannot start at ${first}`);
  if (first > 0 || last < motion.frames - 1) motion = trim(motion, first, Math.min(last + 1, motion.frames));
  const core = await loadCoreNode();
  const scene: SceneInput | null = o.scene ? await sceneFromArg(core, o.scene, (p) => readFileSync(p)) : null;
  if (o.ground) motion = groundOnScene(core, motion, { scene });
  const result = refineMotion(core, motion, { scene, stages: TABLE4_STAGES });
  writeFileSync(o.out, writeMotion(result.motion, outFormat));
  log(refineSummary(result, scene ? scene.name : 'the flat ground (z = 0)', o.out));
  return result;
}

export function registerRefine(program: Command): void {
  motionOptions(program
    .command('refine')
    .description('kinematic refinement before tracking (paper Sec. 1.5): 4 stages, interaction with the scene in the last; writes the refined motion')
    .argument('<input>', "motion file (.npz, .json, .bvh), or 'demo' for the app's built-in demo motion")
    .requiredOption('--out <file>', 'output (.npz, .json or .bvh), 30 Hz')
    .option('--scene <scene>', 'stairs, box, slope, or a terrain mesh (.obj, .glb, .gltf); default: the flat ground z = 0')
    .option('--frames <A:B>', 'frame range at 30 Hz, inclusive (default: all)')
    .option('--ground', 'first move the whole clip up or down so that its lowest point over the clip touches the scene (as track does)'))
    .action(async (input: string, o: RefineCliOptions) => {
      await runRefine(input, o);
    });
}
