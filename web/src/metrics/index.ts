// Metrics reports, shared by the CLI and the app. Units: distances in mm,
// accelerations in mm/frame² (at the motion's fps, given in the report),
// ratios in [0, 1]. Definitions and sources: docs/metrics.md.
import { accelError, globalMpjpe, jointAngleError, mpjpe, paMpjpe } from './accuracy';
import { checkMotion, checkPerFrame, firstFrames, MetricsError, type MetricMotion } from './motion';
import {
  balance,
  floating,
  floorPenetration,
  footContacts,
  footSkating,
  jitter,
  lowestPointHeights,
  type Balance,
  type Floating,
  type Penetration,
  type Skating,
} from './plausibility';
import { runOutcome, type RunOutcome } from './success';

export * from './accuracy';
export * from './motion';
export * from './plausibility';
export * from './procrustes';
export * from './success';

export interface PlausibilityOptions {
  /** per-frame lowest body point height (m), e.g. from the simulator; else lowest joint − soleOffset */
  lowest?: ArrayLike<number>;
  /** fallback surface offset below the lowest joint (m); default DEFAULT_SOLE_OFFSET */
  soleOffset?: number;
  /** foot joints; default SMPL_FOOT_JOINTS */
  footJoints?: readonly number[];
  /** per-frame "a foot should be in contact" flags; default footContacts() of this motion */
  contact?: ArrayLike<boolean | number>;
  /** WHAM-style contact speed (m/s); default CONTACT_SPEED */
  contactSpeed?: number;
  /** GMD skating height (m); default SKATING_HEIGHT */
  skatingHeight?: number;
  /** GMD skating speed (m/s); default SKATING_SPEED */
  skatingSpeed?: number;
  /** per-frame distance of the needed centre of pressure from the support (m), from the engine; without it no balance */
  balanceOutside?: ArrayLike<number>;
}

export interface PlausibilityReport {
  fps: number;
  frames: number;
  penetration: Penetration;
  floating: Floating;
  /** null with fewer than 2 frames */
  footSkating: Skating | null;
  /** mean joint acceleration, mm/frame²; null with fewer than 3 frames */
  jitterMmPerFrame2: number | null;
  /** zero-moment-point balance; null without the engine's per-frame distances */
  balance: Balance | null;
}

function checkLength<T extends ArrayLike<number>>(a: T, frames: number, field: string): T {
  if (a === null || typeof a !== 'object' || a.length !== frames) {
    throw new MetricsError(field, `expected one value per frame (${frames})`);
  }
  return a;
}

/** Plausibility of any motion (kinematic input or simulated output). */
export function plausibilityReport(m: MetricMotion, opts: PlausibilityOptions = {}): PlausibilityReport {
  checkMotion(m, 'motion');
  const heights = lowestPointHeights(m, { lowest: opts.lowest, soleOffset: opts.soleOffset });
  const feet = { footJoints: opts.footJoints };
  let contact: ArrayLike<boolean | number>;
  if (opts.contact !== undefined) contact = opts.contact;
  else if (m.frames >= 2) contact = footContacts(m, { ...feet, contactSpeed: opts.contactSpeed });
  else contact = new Uint8Array(m.frames); // one frame: no speed, no contact evidence
  return {
    fps: m.fps,
    frames: m.frames,
    penetration: floorPenetration(heights),
    floating: floating(heights, contact),
    footSkating:
      m.frames >= 2 ? footSkating(m, { ...feet, height: opts.skatingHeight, speed: opts.skatingSpeed }) : null,
    jitterMmPerFrame2: m.frames >= 3 ? jitter(m) : null,
    balance: opts.balanceOutside === undefined ? null : balance(checkLength(opts.balanceOutside, m.frames, 'options.balanceOutside')),
  };
}

export interface TrackingReportOptions {
  /** root joint of the root-relative MPJPE; default SMPL pelvis */
  rootJoint?: number;
  /** foot joints; default SMPL_FOOT_JOINTS */
  footJoints?: readonly number[];
  /** per output frame: lowest geometry point height from the simulator (m) */
  outputLowest?: ArrayLike<number>;
  /** per reference frame (from its first): lowest geometry point height of the posed body (m) */
  referenceLowest?: ArrayLike<number>;
  /** fallback surface offset below the lowest joint (m), for whichever motion has no `*Lowest` */
  soleOffset?: number;
  /** PHC's distance criterion (m); default FALL_DISTANCE */
  fallDistance?: number;
  /** pelvis drop that counts as a fall (m); default FALL_DROP */
  fallDrop?: number;
  /** SMPL axis-angle poses (frames × 72) of the output and of the reference from its first frame, for the joint-angle error */
  poses?: { output: Float64Array; reference: Float64Array };
  /**
   * per reference frame (from its first): distance of the needed centre of
   * pressure from the support (m), from the engine; only the reference's,
   * since a simulated output is balanced by construction (docs/metrics.md)
   */
  referenceBalance?: ArrayLike<number>;
  /** per output frame: the tracker's own failure flags */
  failed?: ArrayLike<boolean | number>;
}

export interface TrackingReport {
  /** frames compared: the output's frames (the reference's first ones when the output stopped early) */
  framesCompared: number;
  accuracy: {
    mpjpeMm: number;
    paMpjpeMm: number;
    globalMpjpeMm: number;
    /** null with fewer than 3 compared frames */
    accelErrorMmPerFrame2: number | null;
    /** mean joint-angle error of the body joints (degrees); null without poses */
    jointAngleDeg: number | null;
  };
  run: RunOutcome;
  /** plausibility of the output; floating uses the reference's contacts (where a foot should be down) */
  output: PlausibilityReport;
  /** plausibility of the reference over the compared frames */
  reference: PlausibilityReport;
}

/** Output against its reference: accuracy, success of the run, plausibility of both. */
export function trackingReport(
  output: MetricMotion,
  reference: MetricMotion,
  opts: TrackingReportOptions = {},
): TrackingReport {
  const run = runOutcome(output, reference, { fallDistance: opts.fallDistance, fallDrop: opts.fallDrop, failed: opts.failed });
  if (opts.outputLowest !== undefined) checkPerFrame(opts.outputLowest, output.frames, 'options.outputLowest');
  if (output.fps !== reference.fps) {
    throw new MetricsError('output.fps', `is ${output.fps}, reference has ${reference.fps}`);
  }
  const ref = firstFrames(reference, output.frames);
  const common = { footJoints: opts.footJoints, soleOffset: opts.soleOffset };
  const refContact = ref.frames >= 2 ? footContacts(ref, { footJoints: opts.footJoints }) : undefined;
  return {
    framesCompared: ref.frames,
    accuracy: {
      mpjpeMm: mpjpe(output, ref, { rootJoint: opts.rootJoint }),
      paMpjpeMm: paMpjpe(output, ref),
      globalMpjpeMm: globalMpjpe(output, ref),
      accelErrorMmPerFrame2: ref.frames >= 3 ? accelError(output, ref) : null,
      jointAngleDeg: opts.poses ? jointAngleError(opts.poses.output, opts.poses.reference, ref.frames) : null,
    },
    run,
    output: plausibilityReport(output, { ...common, lowest: opts.outputLowest, contact: refContact }),
    reference: plausibilityReport(ref, {
      ...common, contact: refContact,
      lowest: opts.referenceLowest ? Array.from(opts.referenceLowest).slice(0, ref.frames) : undefined,
      balanceOutside: opts.referenceBalance ? Array.from(opts.referenceBalance).slice(0, ref.frames) : undefined,
    }),
  };
}
