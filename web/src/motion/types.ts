// The one in-memory motion type shared by readers, writers, processing and the
// tracker. Conventions (AMASS/SMPL): world z-up, metres, axis-angle rotations
// local to the parent, root (global_orient) first; see docs/motion.md.

/** Format names as they appear in files' extensions and in `meta.format`: the formats we write. */
export type MotionFormat = 'npz' | 'json' | 'bvh';

/** What `meta.format` records: a written format, or one we only read (DeepMimic text, deepmimic.ts). */
export type SourceFormat = MotionFormat | 'deepmimic';

/** Length units a BVH file may be written in (metres per unit in `UNIT_METRES`). */
export type LengthUnit = 'm' | 'cm' | 'mm' | 'inch' | 'cmu';

export type Axis = 'x' | 'y' | 'z' | '-x' | '-y' | '-z';

/** One processing step, in the order applied; each carries what is needed to undo it. */
export type ProcessingStep =
  | { op: 'resample'; fromFps: number; toFps: number; fromFrames: number }
  | { op: 'up-axis'; from: Axis; quat: [number, number, number, number] }
  | { op: 'ground'; offset: [number, number, number] }
  | { op: 'facing'; angle: number; about: [number, number, number] }
  | { op: 'trim'; start: number; end: number; fromFrames: number }
  | { op: 'loop'; fromFrames: number; toFrames: number; turn: number; shift: [number, number] };

/** What a BVH retarget did: which SMPL joints got a source, which did not. */
export interface RetargetReport {
  preset: string;                              // preset name, or 'heuristic'
  mapped: Record<string, string>;              // SMPL joint -> source description
  unmapped: string[];                          // SMPL joints left at identity rotation
  unusedSource: string[];                      // source joints not used by any SMPL joint
  bodyScale: number;                           // SMPL size / source size (metres / metres)
  units: LengthUnit;                           // units of the source file
  unitsDetected: boolean;                      // false when the caller overrode them
  upAxis: Axis;                                // source up axis (detected or overridden)
  upReason: string;                            // why that axis ('given' when overridden)
  unitsReason: string;                         // why those units ('given' when overridden)
  /** the up axis the motion itself shows (bvh-axes.ts), whatever was read; null when it does not tell */
  motionUp?: { up: Axis; reason: string } | null;
  /** when the contacts were kept (BvhReadOptions.contacts): frames with a planted foot, and the sliding (mm/s) on them */
  contacts?: { frames: number; slidingSourceMmPerS: number | null; slidingCopiedMmPerS: number | null; slidingKeptMmPerS: number | null };
}

export interface MotionMeta {
  source: string;                // file name the motion came from
  format: SourceFormat;          // format of that file
  sourceFps: number;             // frame rate of the source file
  sourceFrames: number;          // frame count of the source file
  units: LengthUnit;             // units of the source file (npz/json: 'm')
  upAxis: Axis;                  // up axis of the source file
  gender?: string;               // AMASS `gender`, when present
  /** DeepMimic `Loop`: 'wrap' clips repeat (the last frame is the first one displaced; process.ts loopMotion) */
  loop?: 'wrap' | 'none';
  steps: ProcessingStep[];       // every processing step since reading, in order
  retarget?: RetargetReport;     // BVH only
  warnings?: string[];           // irregularities the reader tolerated
  /** leading frames holding a T-pose (calibration.ts), and whether they were kept */
  calibration?: { frames: number; kept: boolean };
  /** the cleaning of a shaky input (smooth.ts): its settings and the joints' jitter (mm/frame²) before and after */
  smoothed?: { sigmaSeconds: number; medianSeconds: number; jitterBefore: number; jitterAfter: number };
}

export interface ReferenceMotion {
  fps: number;            // frames per second of this data
  frames: number;
  trans: Float64Array;    // frames×3, metres, world z-up (AMASS convention)
  poses: Float64Array;    // frames×72: 24 SMPL joints × axis-angle, local, root first
  betas?: Float64Array;   // shape coefficients if the source had them
  meta: MotionMeta;
}

export const SMPL_JOINTS = 24;
export const POSE_WIDTH = SMPL_JOINTS * 3;

/** Metres per unit. `cmu` is the CMU mocap ASF/BVH unit (0.45 inch, as the CMU docs give it). */
export const UNIT_METRES: Record<LengthUnit, number> = {
  m: 1,
  cm: 0.01,
  mm: 0.001,
  inch: 0.0254,
  cmu: 0.0254 / 0.45,
};

/**
 * Centre of mass (world) of the physical character in an SMPL pose (72
 * axis-angle values) at root translation `trans`; the engine makes one
 * (tracking/reference.ts centreOfMassOf) for motions that must balance that body.
 */
export type CentreOfMass = (pose: Float64Array, trans: readonly [number, number, number]) => [number, number, number];

/** Extensions readMotion reads: the formats we write and DeepMimic's .txt (here, not in index.ts, so the page's file picker takes them without the parsers). */
export const READ_EXTENSIONS = ['npz', 'json', 'bvh', 'txt'] as const;
