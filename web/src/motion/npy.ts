// .npy arrays (NumPy format 1.0–3.0): header parser (dtype, shape, Fortran
// order) and writer. Only what motion files hold: numbers and strings.
import { MotionFormatError } from './errors';

export type NpyData = Float64Array | string[];

export interface NpyArray {
  dtype: string;          // descr as written, e.g. '<f8', '<U7'
  shape: number[];
  data: NpyData;          // numbers as float64 in C order; strings for U/S dtypes
}

const MAGIC = [0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59]; // \x93NUMPY
const MAX_ELEMENTS = 2 ** 28;

/** Parses the header dict `{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }`. */
export function parseNpyHeader(text: string, file: string, field: string): { descr: string; fortran: boolean; shape: number[] } {
  const descr = /['"]descr['"]\s*:\s*['"]([^'"]*)['"]/.exec(text);
  const fortran = /['"]fortran_order['"]\s*:\s*(True|False)/.exec(text);
  const shape = /['"]shape['"]\s*:\s*\(([^)]*)\)/.exec(text);
  if (!descr) throw new MotionFormatError(file, `${field} (npy header descr)`, "a 'descr' dtype string", `header '${text.slice(0, 80)}'`);
  if (!fortran) throw new MotionFormatError(file, `${field} (npy header fortran_order)`, 'True or False');
  if (!shape) throw new MotionFormatError(file, `${field} (npy header shape)`, 'a shape tuple');
  const dims = shape[1].split(',').map((s) => s.trim()).filter((s) => s !== '').map(Number);
  if (dims.some((d) => !Number.isInteger(d) || d < 0)) throw new MotionFormatError(file, `${field} (npy header shape)`, 'non-negative integer dimensions', `got (${shape[1]})`);
  return { descr: descr[1], fortran: fortran[1] === 'True', shape: dims };
}

/** Reads one .npy file's bytes. `field` names the array in errors (e.g. 'poses'). */
export function readNpy(bytes: Uint8Array, file: string, field: string): NpyArray {
  if (bytes.length < 10 || MAGIC.some((b, i) => bytes[i] !== b)) throw new MotionFormatError(file, field, 'a .npy array (\\x93NUMPY magic)');
  const major = bytes[6];
  if (major < 1 || major > 3) throw new MotionFormatError(file, field, 'npy format version 1, 2 or 3', `got ${major}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const headerLen = major === 1 ? view.getUint16(8, true) : bytes.length >= 12 ? view.getUint32(8, true) : -1;
  const start = major === 1 ? 10 : 12;
  if (headerLen < 0 || start + headerLen > bytes.length) throw new MotionFormatError(file, `${field} (npy header)`, 'a complete header', 'file truncated');
  const header = new TextDecoder(major === 3 ? 'utf-8' : 'latin1').decode(bytes.subarray(start, start + headerLen));
  const { descr, fortran, shape } = parseNpyHeader(header, file, field);
  const count = shape.reduce((a, b) => a * b, 1);
  if (count > MAX_ELEMENTS) throw new MotionFormatError(file, `${field} (shape)`, `at most ${MAX_ELEMENTS} elements`, `shape (${shape.join(', ')})`);
  const m = /^([<>|=])([a-zA-Z])(\d+)$/.exec(descr);
  if (!m) throw new MotionFormatError(file, `${field} (dtype)`, 'a numeric or string dtype (f, i, u, b, U, S)', `got '${descr}'`);
  const [, order, kind, sizeText] = m;
  const size = Number(sizeText);
  const little = order !== '>';
  const body = bytes.subarray(start + headerLen);
  const itemBytes = kind === 'U' ? 4 * size : size;
  if (body.length < count * itemBytes) {
    throw new MotionFormatError(file, `${field} (data)`, `${count * itemBytes} bytes for shape (${shape.join(', ')}) of ${descr}`, `got ${body.length}`);
  }
  const dv = new DataView(body.buffer, body.byteOffset, body.byteLength);
  if (kind === 'U' || kind === 'S') {
    const out: string[] = [];
    for (let i = 0; i < count; i++) {
      let s = '';
      for (let c = 0; c < size; c++) {
        const code = kind === 'U' ? dv.getUint32((i * size + c) * 4, little) : body[i * size + c];
        if (code === 0) break;
        s += String.fromCodePoint(Math.min(code, 0x10ffff));
      }
      out.push(s);
    }
    return { dtype: descr, shape, data: out };
  }
  const read = numberReader(kind, size, dv, little);
  if (!read) throw new MotionFormatError(file, `${field} (dtype)`, 'float16/32/64, (u)int8–64 or bool', `got '${descr}'`);
  const data = new Float64Array(count);
  if (fortran && shape.length > 1) {
    // Column-major on disk: element (i0, i1, …) sits at Σ i_k · stride_k with stride_0 = 1.
    const strides = shape.map((_, k) => shape.slice(0, k).reduce((a, b) => a * b, 1));
    const idx = new Array(shape.length).fill(0);
    for (let c = 0; c < count; c++) {
      let src = 0;
      for (let k = 0; k < shape.length; k++) src += idx[k] * strides[k];
      data[c] = read(src);
      for (let k = shape.length - 1; k >= 0; k--) { if (++idx[k] < shape[k]) break; idx[k] = 0; }
    }
  } else {
    for (let i = 0; i < count; i++) data[i] = read(i);
  }
  return { dtype: descr, shape, data };
}

function numberReader(kind: string, size: number, dv: DataView, le: boolean): ((i: number) => number) | null {
  if (kind === 'f' && size === 8) return (i) => dv.getFloat64(i * 8, le);
  if (kind === 'f' && size === 4) return (i) => dv.getFloat32(i * 4, le);
  if (kind === 'f' && size === 2) return (i) => half(dv.getUint16(i * 2, le));
  if ((kind === 'i' || kind === 'u') && [1, 2, 4, 8].includes(size)) {
    const signed = kind === 'i';
    if (size === 1) return signed ? (i) => dv.getInt8(i) : (i) => dv.getUint8(i);
    if (size === 2) return signed ? (i) => dv.getInt16(i * 2, le) : (i) => dv.getUint16(i * 2, le);
    if (size === 4) return signed ? (i) => dv.getInt32(i * 4, le) : (i) => dv.getUint32(i * 4, le);
    return signed ? (i) => Number(dv.getBigInt64(i * 8, le)) : (i) => Number(dv.getBigUint64(i * 8, le));
  }
  if (kind === 'b' && size === 1) return (i) => dv.getUint8(i);
  return null;
}

function half(h: number): number {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, f = h & 0x3ff;
  if (e === 0) return s * 2 ** -14 * (f / 1024);
  if (e === 31) return f ? NaN : s * Infinity;
  return s * 2 ** (e - 15) * (1 + f / 1024);
}

/** Writes a C-order float64 array, or a string array as '<U{n}'. */
export function writeNpy(shape: number[], data: ArrayLike<number> | string[]): Uint8Array {
  const isString = Array.isArray(data) && typeof data[0] === 'string';
  const strings = isString ? (data as string[]) : [];
  const width = Math.max(1, ...strings.map((s) => [...s].length));
  const descr = isString ? `<U${width}` : '<f8';
  const shapeText = shape.length === 1 ? `(${shape[0]},)` : `(${shape.join(', ')})`;
  let header = `{'descr': '${descr}', 'fortran_order': False, 'shape': ${shapeText}, }`;
  // Pad with spaces so magic + length + header + '\n' is a multiple of 64.
  const total = Math.ceil((10 + header.length + 1) / 64) * 64;
  header = header.padEnd(total - 10 - 1, ' ') + '\n';
  const count = shape.reduce((a, b) => a * b, 1);
  const bodyBytes = isString ? count * width * 4 : count * 8;
  const out = new Uint8Array(total + bodyBytes);
  out.set(MAGIC, 0);
  out[6] = 1; out[7] = 0;
  new DataView(out.buffer).setUint16(8, header.length, true);
  for (let i = 0; i < header.length; i++) out[10 + i] = header.charCodeAt(i);
  const dv = new DataView(out.buffer, total);
  if (isString) {
    strings.forEach((s, i) => [...s].forEach((ch, c) => dv.setUint32((i * width + c) * 4, ch.codePointAt(0)!, true)));
  } else {
    const nums = data as ArrayLike<number>;
    for (let i = 0; i < count; i++) dv.setFloat64(i * 8, nums[i], true);
  }
  return out;
}
