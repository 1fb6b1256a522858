// `mocon convert IN OUT`: any motion format to any other (format from the
// extension), with the optional processing steps of web/src/motion/process.
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';

import type { Command } from 'commander';

import { AXIS_NAMES } from '../motion/bvh-axes';
import { formatOf, readMotion, writeMotion } from '../motion/index';
import { alignGround, convertUpAxis, normalizeFacing, resample, trim } from '../motion/process';
import type { Axis } from '../motion/types';
import { motionOptions, readOptions, readReport, type MotionCliOptions } from './motion-options';

interface ConvertOptions extends MotionCliOptions {
  fps?: string; ground?: boolean; facing?: boolean; up?: string;
  start?: string; end?: string; sourceScale?: boolean;
}

function number(name: string, v: string, min: number): number {
  const n = Number(v);
  if (!Number.isFinite(n) || n < min) throw new Error(`--${name} must be a number ≥ ${min}, got '${v}'`);
  return n;
}

export function convert(input: string, output: string, o: ConvertOptions = {}): string {
  const outFormat = formatOf(output);
  const read = readOptions(o);
  if (o.up && !AXIS_NAMES.includes(o.up as Axis)) throw new Error(`--up must be one of ${AXIS_NAMES.join(', ')}, got '${o.up}'`);
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  let m = readMotion(bytes, basename(input), { ...read, bvh: { ...read.bvh, ...(o.sourceScale ? { scale: 'source' as const } : {}) } });
  if (o.up) m = convertUpAxis(m, o.up as Axis);
  if (o.start !== undefined || o.end !== undefined) {
    // --start/--end count the file's frames: a trimmed calibration moves them
    const cut = m.meta.calibration && !m.meta.calibration.kept ? m.meta.calibration.frames : 0;
    const start = o.start ? number('start', o.start, 0) : 0;
    const end = o.end ? number('end', o.end, 1) : m.frames + cut;
    m = trim(m, Math.max(0, start - cut), end - cut);
  }
  if (o.ground) m = alignGround(m);
  if (o.facing) m = normalizeFacing(m);
  if (o.fps) m = resample(m, number('fps', o.fps, 1e-3));
  writeFileSync(output, writeMotion(m, outFormat));
  const r = m.meta.retarget;
  const report = readReport(m);
  return `${input} → ${output}: ${m.frames} frames at ${+m.fps.toFixed(3)} Hz` +
    (r ? `; BVH preset ${r.preset}, units ${r.units}, up ${r.upAxis}${r.unmapped.length ? `, unmapped: ${r.unmapped.join(' ')}` : ''}` : '') +
    (report ? `\n${report}` : '');
}

export function registerConvert(program: Command): void {
  motionOptions(program
    .command('convert')
    .description('convert a motion between .npz (AMASS), .json (ours) and .bvh; the format comes from the extension')
    .argument('<in>', 'input motion (.npz, .json, .bvh)')
    .argument('<out>', 'output motion (.npz, .json, .bvh)')
    .option('--fps <hz>', 'resample to this frame rate (e.g. 30)')
    .option('--ground', 'put the lowest foot point of the clip on z = 0')
    .option('--facing', 'turn about the vertical so the first frame faces −y (the AMASS standing pose)')
    .option('--up <axis>', 'the input world up axis when it is not z (e.g. y for y-up estimator output)')
    .option('--source-scale', 'BVH: keep the source size in metres instead of scaling to the SMPL body')
    .option('--start <frame>', 'first frame to keep (source frames)')
    .option('--end <frame>', 'frame after the last one to keep (source frames)'))
    .action((input: string, output: string, options: ConvertOptions) => {
      console.log(convert(input, output, options));
    });
}
