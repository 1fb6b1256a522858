// How a motion file is read, the options every command that reads one shares
// (convert, track, batch, refine): registered and checked here once.
import type { Command } from 'commander';

import { AXIS_NAMES } from '../motion/bvh-axes';
import { readMotion, type ReadOptions } from '../motion/index';
import { motionNotes, plausibilityWarnings } from '../motion/plausibility';
import { UNIT_METRES, type Axis, type LengthUnit, type ReferenceMotion } from '../motion/types';

export interface MotionCliOptions {
  /** --bvh-up AXIS: the BVH's up axis; absent: detected from the motion */
  bvhUp?: string;
  /** --units UNIT: the BVH's length unit; absent: detected from the rest pose */
  units?: string;
  /** --keep-calibration: keep the T-pose frames a BVH take starts with */
  keepCalibration?: boolean;
  /** --contacts: keep the BVH's foot contacts on the SMPL body (the root follows the planted feet) */
  contacts?: boolean;
}

/** Adds --bvh-up, --units and --keep-calibration to a command. */
export function motionOptions(cmd: Command): Command {
  return cmd
    .option('--bvh-up <axis>', `BVH up axis: ${AXIS_NAMES.join(', ')} (default: detected from the motion, docs/motion.md)`)
    .option('--units <unit>', `BVH length unit: ${Object.keys(UNIT_METRES).join(', ')} (default: detected from the rest pose)`)
    .option('--keep-calibration', 'BVH: keep the T-pose frames a take starts with (default: trimmed, with a note)')
    .option('--contacts', 'BVH: keep its foot contacts on the SMPL body: the root follows the planted feet, which then slide less (docs/motion.md)');
}

/** The read options of the CLI options, checked. */
export function readOptions(o: MotionCliOptions): ReadOptions {
  if (o.units !== undefined && !Object.keys(UNIT_METRES).includes(o.units)) throw new Error(`--units must be one of ${Object.keys(UNIT_METRES).join(', ')}, got '${o.units}'`);
  if (o.bvhUp !== undefined && !AXIS_NAMES.includes(o.bvhUp as Axis)) throw new Error(`--bvh-up must be one of ${AXIS_NAMES.join(', ')}, got '${o.bvhUp}'`);
  return {
    bvh: {
      ...(o.units ? { units: o.units as LengthUnit } : {}),
      ...(o.bvhUp ? { upAxis: o.bvhUp as Axis } : {}),
      ...(o.contacts ? { contacts: true } : {}),
    },
    keepCalibration: o.keepCalibration === true,
  };
}

/** Whether any read option was given. */
function readGiven(o: MotionCliOptions): boolean {
  return o.bvhUp !== undefined || o.units !== undefined || o.keepCalibration === true || o.contacts === true;
}

/**
 * How the inputs are read, for run keys: the rule of each choice (the up axis
 * from the motion, units detected, calibration frames trimmed) or what was given.
 */
export function readKey(o: MotionCliOptions): Record<string, unknown> {
  return {
    up: o.bvhUp ?? 'motion', units: o.units ?? 'detected', calibration: o.keepCalibration ? 'keep' : 'trim',
    ...(o.contacts ? { contacts: true } : {}),
  };
}

/** What the CLI says about a motion it read: how (notes) and what looks wrong (warnings). */
export function readReport(m: ReferenceMotion): string {
  return [...motionNotes(m).map((n) => `read: ${n}`), ...plausibilityWarnings(m).map((w) => `WARNING: ${w}`)].join('\n');
}

/**
 * Reads a motion file with the CLI's read options, or the built-in demo
 * (`demo`: the documented frames of its source, so these options do not apply).
 */
export function readInput(bytes: Uint8Array, name: string, o: MotionCliOptions, demo: (() => ReferenceMotion) | null = null): ReferenceMotion {
  const read = readOptions(o);
  if (!demo) return readMotion(bytes, name, read);
  if (readGiven(o)) throw new Error('--bvh-up, --units, --keep-calibration and --contacts apply to motion files; the demo is read as docs/motion.md describes');
  return demo();
}
