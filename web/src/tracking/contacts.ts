// Contact labels from a reference: per frame and foot, whether the reference
// has that foot planted, for a stance-foot cost (penalise the world-frame
// slip of a foot the reference has down). A foot is planted when one of its
// points (ankle joint, toe-base joint) is both low and slow, the two tests
// the metrics already define (metrics/plausibility.ts): low is the foot
// skating height, slow is the contact speed. Contacts shorter than
// MIN_CONTACT_SECONDS are dropped, so a foot passing slowly by the floor at
// the bottom of a swing is not taken for a step. docs/metrics.md, "Contact
// labels".
import {
  checkMotion, checkPositive, MetricsError, requireFrames, SMPL_LEFT_ANKLE, SMPL_LEFT_FOOT,
  SMPL_RIGHT_ANKLE, SMPL_RIGHT_FOOT, type MetricMotion,
} from '../metrics/motion';
import { CONTACT_SPEED, footContacts, SKATING_HEIGHT } from '../metrics/plausibility';
import { FRAME_RATE, qposJoints, type TrackingReference } from './reference';

/** The points of each foot, SMPL-24 joints: ankle and toe base. */
export const FOOT_POINTS = {
  left: [SMPL_LEFT_ANKLE, SMPL_LEFT_FOOT],
  right: [SMPL_RIGHT_ANKLE, SMPL_RIGHT_FOOT],
} as const;
export type Foot = keyof typeof FOOT_POINTS;
export const FEET: readonly Foot[] = ['left', 'right'];

/** Shortest contact kept, seconds (3 frames at 30 Hz). */
export const MIN_CONTACT_SECONDS = 0.1;

export interface ContactLabelOptions {
  /** a foot point is low below this joint height above z = 0 (m); default SKATING_HEIGHT */
  height?: number;
  /** a foot point is slow below this 3-D speed (m/s); default CONTACT_SPEED */
  speed?: number;
  /** contacts shorter than this are dropped (s); default MIN_CONTACT_SECONDS; 0 keeps every frame */
  minSeconds?: number;
}

/** One flag per frame and foot: 1 while the reference has that foot planted. */
export type ContactLabels = Record<Foot, Uint8Array>;

/** Clears runs of 1s shorter than `n` frames, in place. */
function dropShortRuns(flags: Uint8Array, n: number): void {
  for (let t = 0; t < flags.length;) {
    if (!flags[t]) { t++; continue; }
    let e = t;
    while (e < flags.length && flags[e]) e++;
    if (e - t < n) flags.fill(0, t, e);
    t = e;
  }
}

/**
 * Contact labels of a motion standing on the floor z = 0 (SMPL-24 joints):
 * a foot is planted in a frame when one of its points is below `height` and
 * moves slower than `speed` there, in a run of such frames at least
 * `minSeconds` long.
 */
export function contactLabels(m: MetricMotion, opts: ContactLabelOptions = {}): ContactLabels {
  const J = checkMotion(m, 'motion');
  requireFrames(m, 'motion', 2, 'contact labels');
  if (J <= SMPL_RIGHT_FOOT) throw new MetricsError('motion.joints', `contact labels need the SMPL-24 foot joints, got ${J} joints per frame`);
  const height = opts.height ?? SKATING_HEIGHT;
  const minSeconds = opts.minSeconds ?? MIN_CONTACT_SECONDS;
  checkPositive(height, 'options.height');
  checkPositive(minSeconds, 'options.minSeconds', true);
  const minFrames = Math.max(1, Math.round(minSeconds * m.fps));
  const labels = {} as ContactLabels;
  for (const foot of FEET) {
    const flags = new Uint8Array(m.frames);
    for (const j of FOOT_POINTS[foot]) {
      const slow = footContacts(m, { footJoints: [j], contactSpeed: opts.speed ?? CONTACT_SPEED });
      for (let t = 0; t < m.frames; t++) if (slow[t] && m.joints[3 * (t * J + j) + 2] < height) flags[t] = 1;
    }
    dropShortRuns(flags, minFrames);
    labels[foot] = flags;
  }
  return labels;
}

/** Contact labels of a tracking reference, as placed on its floor by its floor rule (the flat floor z = 0). */
export function referenceContacts(ref: TrackingReference, opts: ContactLabelOptions = {}): ContactLabels {
  return contactLabels({ fps: FRAME_RATE, frames: ref.frames, joints: qposJoints(ref.qpos, ref.description) }, opts);
}
