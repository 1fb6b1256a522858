// Tracking settings: the form's fields, their validation (the same ranges as
// `mocon track`) and their defaults.

import { input } from './dom';

export interface Settings {
  samples: number;
  saved: number;
  seed: number;
  /** first and last reference frame, inclusive (30 Hz) */
  first: number;
  last: number;
}

export const DEFAULTS: Settings = { samples: 1000, saved: 20, seed: 1, first: 0, last: 89 };

export class SettingsError extends Error {
  constructor(readonly field: string, message: string) {
    super(`${field}: ${message}`);
    this.name = 'SettingsError';
  }
}

function int(field: string, v: string, min: number, max: number): number {
  const n = Number(v.trim());
  if (v.trim() === '' || !Number.isInteger(n) || n < min || n > max) {
    throw new SettingsError(field, `must be an integer in [${min}, ${max}], got '${v}'`);
  }
  return n;
}

/** "A:B", inclusive, B > A. */
export function parseFrameRange(field: string, v: string): [number, number] {
  const m = /^\s*(\d+)\s*:\s*(\d+)\s*$/.exec(v);
  if (!m) throw new SettingsError(field, `must look like A:B (e.g. 0:89), got '${v}'`);
  const a = Number(m[1]);
  const b = Number(m[2]);
  if (!(b > a)) throw new SettingsError(field, `B must be greater than A, got '${v}'`);
  if (b > 10_000_000) throw new SettingsError(field, `B must be at most 10000000, got '${v}'`);
  return [a, b];
}

/** Checks a full settings object (from the form or a link). */
export function validateSettings(raw: { samples: string; saved: string; seed: string; frames: string }, prefix = ''): Settings {
  const samples = int(`${prefix}samples`, raw.samples, 1, 1_000_000);
  const saved = int(`${prefix}saved`, raw.saved, 1, 4096);
  if (saved > samples) throw new SettingsError(`${prefix}saved`, `(${saved}) cannot exceed samples (${samples})`);
  const seed = int(`${prefix}seed`, raw.seed, 0, 2 ** 31 - 1);
  const [first, last] = parseFrameRange(`${prefix}frames`, raw.frames);
  return { samples, saved, seed, first, last };
}

/** The settings fields of the page. */
export class SettingsForm {
  private readonly fields = {
    samples: input('track-samples'),
    saved: input('track-saved'),
    seed: input('track-seed'),
    frames: input('track-frames'),
  };

  constructor() {
    this.set(DEFAULTS);
    const prior = input('track-prior');
    prior.disabled = true;
    prior.checked = false;
  }

  /** The validated settings; throws SettingsError naming the field. */
  read(): Settings {
    const f = this.fields;
    return validateSettings({ samples: f.samples.value, saved: f.saved.value, seed: f.seed.value, frames: f.frames.value });
  }

  set(s: Settings): void {
    this.fields.samples.value = String(s.samples);
    this.fields.saved.value = String(s.saved);
    this.fields.seed.value = String(s.seed);
    this.fields.frames.value = `${s.first}:${s.last}`;
  }

  setEnabled(on: boolean): void {
    for (const el of Object.values(this.fields)) el.disabled = !on;
  }
}
