// `mocon convert IN OUT`: any motion format to any other (format from the
// extension), with the optional processing steps of web/src/motion/process.
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';

import type { Command } from 'commander';

import { formatOf, readMotion, writeMotion } from '../motion/index';
import { alignGround, convertUpAxis, normalizeFacing, resample, trim } from '../motion/process';
import { UNIT_METRES, type Axis, type LengthUnit } from '../motion/types';

const AXES: Axis[] = ['x', 'y', 'z', '-x', '-y', '-z'];

interface ConvertOptions {
  fps?: string; ground?: boolean; facing?: boolean; up?: string;
  units?: string; bvhUp?: string; start?: string; end?: string; sourceScale?: boolean;
}

function number(name: string, v: string, min: number): number {
  const n = Number(v);
  if (!Number.isFinite(n) || n < min) throw new Error(`--${name} must be a number ≥ ${min}, got '${v}'`);
  return n;
}

export function convert(input: string, output: string, o: ConvertOptions = {}): string {
  const outFormat = formatOf(output);
  if (o.units && !(o.units in UNIT_METRES)) throw new Error(`--units must be one of ${Object.keys(UNIT_METRES).join(', ')}`);
  for (const [flag, v] of [['bvh-up', o.bvhUp], ['up', o.up]] as const) {
    if (v && !AXES.includes(v as Axis)) throw new Error(`--${flag} must be one of ${AXES.join(', ')}`);
  }
  let bytes: Uint8Array;
  try {
    bytes = readFileSync(input);
  } catch (e) {
    throw new Error(`cannot read ${input}: ${(e as Error).message}`);
  }
  let m = readMotion(bytes, basename(input), {
    bvh: {
      ...(o.units ? { units: o.units as LengthUnit } : {}),
      ...(o.bvhUp ? { upAxis: o.bvhUp as Axis } : {}),
      ...(o.sourceScale ? { scale: 'source' as const } : {}),
    },
  });
  if (o.up) m = convertUpAxis(m, o.up as Axis);
  if (o.start !== undefined || o.end !== undefined) {
    m = trim(m, o.start ? number('start', o.start, 0) : 0, o.end ? number('end', o.end, 1) : m.frames);
  }
  if (o.ground) m = alignGround(m);
  if (o.facing) m = normalizeFacing(m);
  if (o.fps) m = resample(m, number('fps', o.fps, 1e-3));
  writeFileSync(output, writeMotion(m, outFormat));
  const fromBvh = formatOf(input) === 'bvh';
  const r = fromBvh ? m.meta.retarget : undefined;
  return `${input} → ${output}: ${m.frames} frames at ${+m.fps.toFixed(3)} Hz` +
    (r ? `; BVH preset ${r.preset}, units ${r.units}, up ${r.upAxis}${r.unmapped.length ? `, unmapped: ${r.unmapped.join(' ')}` : ''}` : '') +
    (fromBvh && m.meta.warnings?.length ? `; warnings: ${m.meta.warnings.join('; ')}` : '');
}

export function registerConvert(program: Command): void {
  program
    .command('convert')
    .description('convert a motion between .npz (AMASS), .json (ours) and .bvh; the format comes from the extension')
    .argument('<in>', 'input motion (.npz, .json, .bvh)')
    .argument('<out>', 'output motion (.npz, .json, .bvh)')
    .option('--fps <hz>', 'resample to this frame rate (e.g. 30)')
    .option('--ground', 'put the lowest foot point of the clip on z = 0')
    .option('--facing', 'turn about the vertical so the first frame faces −y (the AMASS standing pose)')
    .option('--up <axis>', 'the input world up axis when it is not z (e.g. y for y-up estimator output)')
    .option('--units <unit>', `BVH units override: ${Object.keys(UNIT_METRES).join(', ')}`)
    .option('--bvh-up <axis>', 'BVH up axis override (default: detected from the rest pose)')
    .option('--source-scale', 'BVH: keep the source size in metres instead of scaling to the SMPL body')
    .option('--start <frame>', 'first frame to keep (source frames)')
    .option('--end <frame>', 'frame after the last one to keep (source frames)')
    .action((input: string, output: string, options: ConvertOptions) => {
      console.log(convert(input, output, options));
    });
}
