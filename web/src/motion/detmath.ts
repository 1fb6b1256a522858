// Trigonometry that gives the same bits in every JavaScript engine.
//
// ECMAScript leaves Math.sin, Math.atan2, Math.hypot … implementation-
// defined, and V8 has changed its implementations between releases (measured
// here: Node 20 and Debian's Chromium give different reference motions from
// the same BVH file). Everything that feeds the simulator goes through these
// instead: they use only + − × ÷ and sqrt, which IEEE 754 rounds exactly, so
// Node, any browser and any future engine agree bit for bit. Accuracy is a
// few ulp, far below anything a motion can show.

const HALF_PI_HI = 1.5707963267948966; // π/2 split in two for exact range reduction
const HALF_PI_LO = 6.123233995736766e-17;
const INV_HALF_PI = 0.6366197723675814;

// sin and cos on [−π/4, π/4] by their Taylor series (|x| ≤ 0.786: the last
// term kept is below 1e-17 of the result).
function sinKernel(x: number): number {
  const x2 = x * x;
  return x * (1 + x2 * (-1 / 6 + x2 * (1 / 120 + x2 * (-1 / 5040 + x2 * (1 / 362880 + x2 * (-1 / 39916800 +
    x2 * (1 / 6227020800 + x2 * (-1 / 1307674368000 + x2 * (1 / 355687428096000)))))))));
}

function cosKernel(x: number): number {
  const x2 = x * x;
  return 1 + x2 * (-1 / 2 + x2 * (1 / 24 + x2 * (-1 / 720 + x2 * (1 / 40320 + x2 * (-1 / 3628800 +
    x2 * (1 / 479001600 + x2 * (-1 / 87178291200 + x2 * (1 / 20922789888000 + x2 * (-1 / 6402373705728000)))))))));
}

/** x = k·π/2 + r with |r| ≤ π/4 (exact enough for |x| < 1e6, far beyond any angle here). */
function reduce(x: number): [number, number] {
  const k = Math.round(x * INV_HALF_PI);
  const r = x - k * HALF_PI_HI - k * HALF_PI_LO;
  return [((k % 4) + 4) % 4, r];
}

export function dsin(x: number): number {
  if (!Number.isFinite(x)) return NaN;
  const [q, r] = reduce(x);
  return q === 0 ? sinKernel(r) : q === 1 ? cosKernel(r) : q === 2 ? -sinKernel(r) : -cosKernel(r);
}

export function dcos(x: number): number {
  if (!Number.isFinite(x)) return NaN;
  const [q, r] = reduce(x);
  return q === 0 ? cosKernel(r) : q === 1 ? -sinKernel(r) : q === 2 ? -cosKernel(r) : sinKernel(r);
}

// atan on [0, 1]: two argument halvings, atan(x) = 2·atan(x / (1 + √(1 + x²))),
// bring x below tan(π/16) ≈ 0.199, where the series converges fast.
function atanUnit(x: number): number {
  let y = x;
  for (let i = 0; i < 2; i++) y = y / (1 + Math.sqrt(1 + y * y));
  const y2 = y * y;
  let term = y;
  let sum = y;
  for (let n = 3; n <= 41; n += 2) {
    term *= -y2;
    sum += term / n;
  }
  return 4 * sum;
}

export function datan2(y: number, x: number): number {
  if (Number.isNaN(y) || Number.isNaN(x)) return NaN;
  if (y === 0 && x === 0) return Object.is(x, -0) || x < 0 ? (Object.is(y, -0) ? -Math.PI : Math.PI) : y;
  const ay = Math.abs(y);
  const ax = Math.abs(x);
  // angle in [0, π/2] of (ax, ay)
  const a = ay <= ax ? atanUnit(ay / ax) : HALF_PI_HI - atanUnit(ax / ay) + HALF_PI_LO;
  const quadrant = x < 0 ? Math.PI - a : a;
  return y < 0 || Object.is(y, -0) ? -quadrant : quadrant;
}

export function dacos(x: number): number {
  if (!(x >= -1 && x <= 1)) return NaN;
  return datan2(Math.sqrt((1 - x) * (1 + x)), x);
}

/** √(Σ v²): no scaling, the values here are metres and radians. */
export function dhypot(...v: number[]): number {
  let s = 0;
  for (const x of v) s += x * x;
  return Math.sqrt(s);
}
