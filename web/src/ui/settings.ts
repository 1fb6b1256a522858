// Tracking settings: the form's fields, their validation (the same ranges as
// `mocon track`) and their defaults, which are `mocon track`'s: the robust
// mode, Gaussian sampling with lineage ρ = DEFAULT_LINEAGE, the floor where
// the feet rest. The learned prior is off by default (it has not passed its
// gate, docs/prior.md) and cannot be switched on when the build has none.
// Choosing a control mode puts its number of saved states into that field;
// switching the prior on sets ρ to 0 (it applies to Gaussian sampling only)
// and off back to the default.

import { DEFAULT_MODE, MODES, isModeName, modeSummary, unknownMode, type ModeName } from '../tracking/modes';
import { DEFAULT_FLOOR, FLOOR_RULES, isFloorRule, type FloorRule } from '../tracking/reference';
import { DEFAULT_LINEAGE, MAX_LINEAGE } from '../tracking/tracker';
import { DEFAULT_SMOOTH, isSmoothMode, SMOOTH_MODES, type SmoothMode } from '../motion/smooth';
import { FieldError, frameRange, intIn, numberIn } from '../fields';
import { input, select } from './dom';

export interface Settings {
  samples: number;
  saved: number;
  seed: number;
  /** first and last reference frame, inclusive (30 Hz) */
  first: number;
  last: number;
  /** sample around the learned prior (true) or a Gaussian around the reference (false) */
  prior: boolean;
  /** refine the tracked frames kinematically before tracking (Neural MoCon, Huang et al., CVPR 2022, supplementary Sec. 1.5; `mocon track --refine`) */
  refine: boolean;
  /** control mode (web/src/tracking/modes.ts; `mocon track --mode`) */
  mode: ModeName;
  /** offsets that follow their lineage, ρ (Gaussian sampling only; `mocon track --lineage`) */
  lineage: number;
  /** where the reference stands (`mocon track --floor`) */
  floor: FloorRule;
  /** whether a shaky input is cleaned before it is tracked (motion/smooth.ts; `mocon track --smooth`) */
  smooth: SmoothMode;
}

export const defaultSettings = (): Settings =>
  ({ samples: 1000, saved: MODES[DEFAULT_MODE].saved, seed: 1, first: 0, last: 89, prior: false, refine: false, mode: DEFAULT_MODE, lineage: DEFAULT_LINEAGE, floor: DEFAULT_FLOOR, smooth: DEFAULT_SMOOTH });

/** What a field left out of a form or a link means. */
export interface AbsentSettings {
  prior: boolean;
  mode: ModeName;
  /** ρ when the run samples the Gaussian (beside the prior it is 0) */
  lineage: number;
  floor: FloorRule;
  /** links made before the cleaning existed tracked their input as it was: 'off' in every version */
  smooth: SmoothMode;
}

export const CURRENT_ABSENT: AbsentSettings = { prior: false, mode: DEFAULT_MODE, lineage: DEFAULT_LINEAGE, floor: DEFAULT_FLOOR, smooth: 'off' };

/**
 * What a left-out field meant in links of version 1, written before the
 * defaults changed: the prior on when the build had one, the paper mode,
 * offsets drawn afresh, the floor at the clip's lowest point. Such a link
 * reproduces its run bit for bit.
 */
export const legacyAbsent = (priorAvailable: boolean): AbsentSettings => ({ prior: priorAvailable, mode: 'paper', lineage: 0, floor: 'lowest', smooth: 'off' });

const int = intIn;
const fraction = (field: string, v: string, max: number): number => numberIn(field, v, 0, max);

/** "A:B", inclusive, B > A (fields.ts frameRange, with the app's example). */
export const parseFrameRange = (field: string, v: string): [number, number] => frameRange(field, v, { example: '0:89' });

/**
 * What a form or a link gives; prior and refine: '1', '0', or null; mode: a
 * mode's name or null; lineage: ρ or null; floor: a rule or null; smooth: a
 * cleaning mode or null (null: the AbsentSettings).
 */
export interface RawSettings {
  samples: string;
  saved: string;
  seed: string;
  frames: string;
  prior: string | null;
  refine: string | null;
  mode: string | null;
  lineage: string | null;
  floor: string | null;
  smooth: string | null;
}

/** Checks a full settings object (from the form or a link); `absent` says what a null field means. */
export function validateSettings(raw: RawSettings, priorAvailable: boolean, prefix = '', absent: AbsentSettings = CURRENT_ABSENT): Settings {
  const samples = int(`${prefix}samples`, raw.samples, 1, 1_000_000);
  const saved = int(`${prefix}saved`, raw.saved, 1, 4096);
  if (saved > samples) throw new FieldError(`${prefix}saved`, `(${saved}) cannot exceed samples (${samples})`);
  const seed = int(`${prefix}seed`, raw.seed, 0, 2 ** 31 - 1);
  const [first, last] = parseFrameRange(`${prefix}frames`, raw.frames);
  if (raw.prior !== null && raw.prior !== '0' && raw.prior !== '1') throw new FieldError(`${prefix}prior`, `0 or 1 expected, got '${raw.prior}'`);
  const prior = raw.prior === null ? absent.prior : raw.prior === '1';
  if (prior && !priorAvailable) {
    throw new FieldError(`${prefix}prior`, 'the learned prior is asked for, but this build has none (models/prior.onnx); its run cannot be reproduced here');
  }
  if (raw.refine !== null && raw.refine !== '0' && raw.refine !== '1') throw new FieldError(`${prefix}refine`, `0 or 1 expected, got '${raw.refine}'`);
  if (raw.mode !== null && !isModeName(raw.mode)) throw new FieldError(`${prefix}mode`, unknownMode(raw.mode));
  const lineage = raw.lineage === null ? (prior ? 0 : absent.lineage) : fraction(`${prefix}lineage`, raw.lineage, MAX_LINEAGE);
  if (lineage > 0 && prior) {
    throw new FieldError(`${prefix}lineage`, 'applies to Gaussian sampling: switch the prior off (it was trained on offsets drawn afresh each frame), or set 0');
  }
  if (raw.floor !== null && !isFloorRule(raw.floor)) throw new FieldError(`${prefix}floor`, `one of ${FLOOR_RULES.join(', ')} expected, got '${raw.floor}'`);
  if (raw.smooth !== null && !isSmoothMode(raw.smooth)) throw new FieldError(`${prefix}smooth`, `one of ${SMOOTH_MODES.join(', ')} expected, got '${raw.smooth}'`);
  const smooth = raw.smooth ?? absent.smooth;
  return { samples, saved, seed, first, last, prior, refine: raw.refine === '1', mode: raw.mode ?? absent.mode, lineage, floor: raw.floor ?? absent.floor, smooth };
}

/** The settings the tracker takes (the prior, the refinement, the mode and the cleaning travel in the request on their own; the floor is a tracker setting). */
export function trackSettings(s: Settings): Omit<Settings, 'prior' | 'refine' | 'mode' | 'smooth'> {
  const { prior: _prior, refine: _refine, mode: _mode, smooth: _smooth, ...rest } = s;
  return rest;
}

/** The settings fields of the page. */
export class SettingsForm {
  private readonly fields = {
    samples: input('track-samples'),
    saved: input('track-saved'),
    seed: input('track-seed'),
    frames: input('track-frames'),
    prior: input('track-prior'),
    refine: input('track-refine'),
    mode: select('track-mode'),
    lineage: input('track-lineage'),
    floor: select('track-floor'),
    smooth: select('track-smooth'),
  };

  constructor(readonly priorAvailable: boolean) {
    this.set(defaultSettings());
    this.fields.prior.title = priorAvailable
      ? 'sample around the learned prior (models/prior.onnx); off: a Gaussian around the reference'
      : 'no trained prior in this build (models/prior.onnx): sampling is a Gaussian around the reference';
    // a mode brings its own number of saved states (the field stays editable)
    this.fields.mode.addEventListener('change', () => {
      const mode = this.fields.mode.value;
      if (isModeName(mode)) this.fields.saved.value = String(MODES[mode].saved);
      this.describeMode();
    });
    // ρ applies to Gaussian sampling: the prior brings 0, the Gaussian its default
    this.fields.prior.addEventListener('change', () => {
      this.fields.lineage.value = String(this.fields.prior.checked ? 0 : DEFAULT_LINEAGE);
    });
    this.setEnabled(true);
  }

  private describeMode(): void {
    const mode = this.fields.mode.value;
    if (isModeName(mode)) this.fields.mode.title = modeSummary(mode, MODES[mode].saved);
  }

  /** The validated settings; throws FieldError naming the field. */
  read(): Settings {
    const f = this.fields;
    return validateSettings({
      samples: f.samples.value, saved: f.saved.value, seed: f.seed.value, frames: f.frames.value, prior: f.prior.checked ? '1' : '0',
      refine: f.refine.checked ? '1' : '0', mode: f.mode.value, lineage: f.lineage.value, floor: f.floor.value,
      smooth: f.smooth.value,
    }, this.priorAvailable);
  }

  /** The floor rule the form shows now (the ghost of a loaded motion stands on it). */
  floor(): FloorRule {
    const v = this.fields.floor.value;
    return isFloorRule(v) ? v : DEFAULT_FLOOR;
  }

  /** The cleaning the form shows now (the ghost of a loaded motion is the motion cleaned so). */
  smooth(): SmoothMode {
    const v = this.fields.smooth.value;
    return isSmoothMode(v) ? v : DEFAULT_SMOOTH;
  }

  set(s: Settings): void {
    this.fields.samples.value = String(s.samples);
    this.fields.saved.value = String(s.saved);
    this.fields.seed.value = String(s.seed);
    this.fields.frames.value = `${s.first}:${s.last}`;
    this.fields.prior.checked = s.prior;
    this.fields.refine.checked = s.refine;
    this.fields.mode.value = s.mode;
    this.fields.lineage.value = String(s.lineage);
    this.fields.floor.value = s.floor;
    this.fields.smooth.value = s.smooth;
    this.describeMode();
  }

  setEnabled(on: boolean): void {
    for (const el of Object.values(this.fields)) el.disabled = !on;
    if (!this.priorAvailable) this.fields.prior.disabled = true;
  }
}
