// Parsers of the values every entry point takes as text — `mocon` options,
// the app's form, shared links — so that each kind of value has one rule and
// one message wherever it is given. `field` names what was given: '--frames'
// on the command line, 'frames' in the form, a link's key.

/** A value that is not what its field takes; the message starts with the field. */
export class FieldError extends Error {
  constructor(readonly field: string, message: string) {
    super(`${field}: ${message}`);
    this.name = 'FieldError';
  }
}

/** An integer in [min, max]. */
export function intIn(field: string, v: string, min: number, max: number): number {
  const n = Number(v.trim());
  if (v.trim() === '' || !Number.isInteger(n) || n < min || n > max) throw new FieldError(field, `must be an integer in [${min}, ${max}], got '${v}'`);
  return n;
}

/** A number in [min, max], or (min, max] when `openMin`. */
export function numberIn(field: string, v: string, min: number, max: number, openMin = false): number {
  const n = Number(v.trim());
  if (v.trim() === '' || !(openMin ? n > min : n >= min) || !(n <= max)) {
    throw new FieldError(field, `must be a number in ${openMin ? '(' : '['}${min}, ${max}], got '${v}'`);
  }
  return n;
}

/** The largest last frame a range may name. */
export const MAX_FRAME = 10_000_000;

/**
 * "A:B" → [A, B], frames at 30 Hz, inclusive, B > A. With `openEnds` either
 * side may be left out (":B" from the first frame, "A:" to the last:
 * Infinity), as the command line takes it.
 */
export function frameRange(field: string, v: string, opts: { openEnds?: boolean; example?: string } = {}): [number, number] {
  const m = (opts.openEnds ? /^\s*(\d*)\s*:\s*(\d*)\s*$/ : /^\s*(\d+)\s*:\s*(\d+)\s*$/).exec(v);
  if (!m) throw new FieldError(field, `must look like A:B (e.g. ${opts.example ?? '0:299'}), got '${v}'`);
  const a = m[1] ? Number(m[1]) : 0;
  const b = m[2] ? Number(m[2]) : Infinity;
  if (!(b > a)) throw new FieldError(field, `B must be greater than A, got '${v}'`);
  if (Number.isFinite(b) && b > MAX_FRAME) throw new FieldError(field, `B must be at most ${MAX_FRAME}, got '${v}'`);
  return [a, b];
}
