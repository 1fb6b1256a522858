// The one error type of motion IO: which file, which field, what was expected.

export class MotionFormatError extends Error {
  readonly file: string;
  readonly field: string;
  readonly expected: string;

  constructor(file: string, field: string, expected: string, detail?: string) {
    super(`${file}: ${field}: expected ${expected}${detail ? ` (${detail})` : ''}`);
    this.name = 'MotionFormatError';
    this.file = file;
    this.field = field;
    this.expected = expected;
  }
}

/** Throws a MotionFormatError unless every value is finite. */
export function requireFinite(file: string, field: string, values: ArrayLike<number>): void {
  for (let i = 0; i < values.length; i++) {
    if (!Number.isFinite(values[i])) {
      throw new MotionFormatError(file, field, 'finite numbers', `element ${i} is ${values[i]}`);
    }
  }
}
