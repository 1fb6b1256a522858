// How a motion file is read, the options every command that reads one shares
// (convert, track, batch, refine): registered and checked here once.
import type { Command } from 'commander';

import { AXIS_NAMES } from '../motion/bvh-axes';
import { readMotion, type ReadOptions } from '../motion/index';
import { DEFAULT_SMOOTH, isSmoothMode, SHAKY_JITTER, SMOOTH_DEFAULT, SMOOTH_MODES, smoothIf, type SmoothMode } from '../motion/smooth';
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
  /** --smooth MODE (track and batch): whether a shaky input is cleaned before tracking; absent: DEFAULT_SMOOTH */
  smooth?: string;
}

/** Adds --bvh-up, --units and --keep-calibration to a command. */
export function motionOptions(cmd: Command): Command {
  return cmd
    .option('--bvh-up <axis>', `BVH up axis: ${AXIS_NAMES.join(', ')} (default: detected from the motion, docs/motion.md)`)
    .option('--units <unit>', `BVH length unit: ${Object.keys(UNIT_METRES).join(', ')} (default: detected from the rest pose)`)
    .option('--keep-calibration', 'BVH: keep the T-pose frames a take starts with (default: trimmed, with a note)')
    .option('--contacts', 'BVH: keep its foot contacts on the SMPL body: the root follows the planted feet, which then slide less (docs/motion.md)');
}

/** Adds --smooth to a command that tracks. */
export function smoothOption(cmd: Command): Command {
  const ms = (v: number): string => `${(1000 * v).toFixed(0)} ms`;
  return cmd.option('--smooth <mode>',
    `clean a shaky input before tracking (a running median over ±${ms(SMOOTH_DEFAULT.medianSeconds)}, then a low-pass of σ ${ms(SMOOTH_DEFAULT.sigmaSeconds)}): ` +
    `${SMOOTH_MODES.join(', ')}; auto: when its joints jitter more than ${SHAKY_JITTER} mm/frame² at 30 Hz (docs/tracking.md, "Shaky inputs")`, DEFAULT_SMOOTH);
}

/** The --smooth mode, checked. */
export function smoothMode(o: MotionCliOptions): SmoothMode {
  const v = o.smooth ?? DEFAULT_SMOOTH;
  if (!isSmoothMode(v)) throw new Error(`--smooth must be one of ${SMOOTH_MODES.join(', ')}, got '${v}'`);
  return v;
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
  const smooth = smoothMode(o);
  return {
    up: o.bvhUp ?? 'motion', units: o.units ?? 'detected', calibration: o.keepCalibration ? 'keep' : 'trim',
    ...(o.contacts ? { contacts: true } : {}),
    ...(smooth !== 'off' ? { smooth } : {}),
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

/** The motion a tracking command tracks: readInput's, cleaned as --smooth says (motion/smooth.ts). */
export function trackInput(bytes: Uint8Array, name: string, o: MotionCliOptions, demo: (() => ReferenceMotion) | null = null): ReferenceMotion {
  const mode = smoothMode(o); // a bad --smooth stops before the file is read
  return smoothIf(readInput(bytes, name, o, demo), mode);
}
