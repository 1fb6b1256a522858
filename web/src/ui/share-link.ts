// The shareable link: the URL fragment holds the source (the demo, or a small
// user clip deflated + base64url), the settings and the seed, so that opening
// it reproduces the same run (`run=1` starts it). Every field is validated with
// a readable error.
//   #v=2&src=demo&samples=1000&saved=400&seed=1&frames=0:89&prior=0&refine=0&mode=robust&lineage=0.9&floor=contact&run=1
//   #v=2&src=clip&name=walk.bvh&clip=<base64url of deflate(bytes)>&…
// `scene=stairs|box|slope` names a preset scene (absent: the flat ground); a
// dropped scene mesh is not carried (it stays on the user's machine).
// A link writes every setting that has a default (prior, refine, mode,
// lineage ρ, floor), so a change of defaults cannot change what it runs.
// Version 1 links, written before, left some out: there an absent field
// means what it meant then (settings.ts, legacyAbsent), and they reproduce
// their runs bit for bit.
// A BVH clip's reading: `up=y` its up axis and `units=cm` its unit (absent:
// the rule links were made with before, the rest pose), `calibration=trim`
// or `keep` its leading T-pose frames (absent: kept, as before), `contacts=1`
// its foot contacts kept (absent: rotations copied, as before).
// `smooth=auto|on|off` cleans a shaky input before tracking (motion/smooth.ts);
// absent: off, as every link made before the key tracked its input.
// `noise=1|2|3` runs the demo with that level of synthetic estimator noise
// (the app's "test with noise", motion/perturb.ts); absent or 0: clean.
import { deflateSync, inflateSync } from 'fflate';

import { isPresetName, PRESET_NAMES, type PresetName } from '../scene/presets';
import { AXIS_NAMES } from '../motion/bvh-axes';
import { READ_EXTENSIONS } from '../motion/types';
import { PERTURB_LEVELS, type PerturbLevel } from '../motion/perturb';
import { UNIT_METRES, type Axis, type LengthUnit } from '../motion/types';
import { CURRENT_ABSENT, legacyAbsent, validateSettings, type Settings } from './settings';

export const SHARE_VERSION = 2;
/** The versions a link may have: 1 (defaults before the robust mode, absent fields as then), 2. */
const VERSIONS = ['1', '2'];
/** Largest encoded clip a link carries (characters of base64url). */
export const MAX_CLIP_CHARS = 16 * 1024;
/** Largest clip accepted from a link once inflated (bytes). */
const MAX_CLIP_BYTES = 16 * 1024 * 1024;

/** noise: the demo perturbed at that level (absent: clean) */
export type ShareSource = { kind: 'demo'; noise?: PerturbLevel } | { kind: 'clip'; name: string; bytes: Uint8Array };

/** How a clip is read (BVH): each field absent in links made before these keys. */
export interface ShareRead { up?: Axis; units?: LengthUnit; calibration?: 'trim' | 'keep'; contacts?: boolean }

export interface ShareState {
  source: ShareSource;
  settings: Settings;
  /** a preset scene; null or absent: the flat ground */
  scene?: PresetName | null;
  /** a clip's reading; absent: as links without these keys were read */
  read?: ShareRead;
  run: boolean;
}

export class ShareLinkError extends Error {
  constructor(field: string, message: string) {
    super(`shared link: ${field}: ${message}`);
    this.name = 'ShareLinkError';
  }
}

export function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function fromBase64Url(text: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new Error('not base64url (A–Z, a–z, 0–9, - and _)');
  const bin = atob(text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** The encoded clip, or null when it does not fit in a link. */
export function encodeClip(bytes: Uint8Array): string | null {
  const text = toBase64Url(deflateSync(bytes, { level: 9 }));
  return text.length <= MAX_CLIP_CHARS ? text : null;
}

/** The fragment (without '#'); throws ShareLinkError if a clip does not fit. */
export function encodeShare(state: ShareState): string {
  const p = new URLSearchParams();
  p.set('v', String(SHARE_VERSION));
  if (state.source.kind === 'demo') {
    p.set('src', 'demo');
    if (state.source.noise) p.set('noise', String(state.source.noise));
  } else {
    const clip = encodeClip(state.source.bytes);
    if (clip === null) {
      throw new ShareLinkError('clip', `${state.source.name} is too large to put in a link (more than ${MAX_CLIP_CHARS / 1024} KB compressed); share the file and the settings instead`);
    }
    p.set('src', 'clip');
    p.set('name', state.source.name);
    p.set('clip', clip);
    const r = state.read;
    if (r?.up) p.set('up', r.up);
    if (r?.units) p.set('units', r.units);
    if (r?.calibration) p.set('calibration', r.calibration);
    if (r?.contacts) p.set('contacts', '1');
  }
  const s = state.settings;
  p.set('samples', String(s.samples));
  p.set('saved', String(s.saved));
  p.set('seed', String(s.seed));
  p.set('frames', `${s.first}:${s.last}`);
  p.set('prior', s.prior ? '1' : '0');
  p.set('refine', s.refine ? '1' : '0');
  p.set('mode', s.mode);
  p.set('lineage', String(s.lineage));
  p.set('floor', s.floor);
  p.set('smooth', s.smooth);
  if (state.scene) p.set('scene', state.scene);
  if (state.run) p.set('run', '1');
  return p.toString();
}

const KNOWN = new Set(['v', 'src', 'name', 'clip', 'samples', 'saved', 'seed', 'frames', 'prior', 'refine', 'mode', 'lineage', 'floor', 'smooth', 'scene', 'up', 'units', 'calibration', 'contacts', 'noise', 'run']);

/**
 * Parses a fragment (with or without '#'); null when there is none.
 * priorAvailable: whether this build has the learned prior (a link without
 * `prior` takes the default; one asking for a prior this build lacks is an error).
 */
export function decodeShare(fragment: string, priorAvailable: boolean): ShareState | null {
  const text = fragment.replace(/^#/, '');
  if (text === '') return null;
  const p = new URLSearchParams(text);
  for (const k of p.keys()) if (!KNOWN.has(k)) throw new ShareLinkError(k, `unknown field (known: ${[...KNOWN].join(', ')})`);
  const need = (k: string): string => {
    const v = p.get(k);
    if (v === null) throw new ShareLinkError(k, 'missing');
    return v;
  };
  const version = need('v');
  if (!VERSIONS.includes(version)) throw new ShareLinkError('v', `version ${VERSIONS.join(' or ')} expected, got '${version}'`);
  let source: ShareSource;
  const src = need('src');
  if (src === 'demo') source = { kind: 'demo' };
  else if (src === 'clip') {
    const name = need('name');
    const ext = /^[^/\\]{1,200}\.([a-z0-9]+)$/i.exec(name)?.[1].toLowerCase();
    if (!READ_EXTENSIONS.some((e) => e === ext)) throw new ShareLinkError('name', `a file name ending in ${READ_EXTENSIONS.map((e) => `.${e}`).join(', ')} expected, got '${name}'`);
    const clip = need('clip');
    if (clip.length > MAX_CLIP_CHARS * 2) throw new ShareLinkError('clip', `longer than ${MAX_CLIP_CHARS * 2} characters`);
    let bytes: Uint8Array;
    try {
      const packed = fromBase64Url(clip);
      bytes = inflateSync(packed);
    } catch (e) {
      throw new ShareLinkError('clip', `cannot decode the embedded clip (${e instanceof Error ? e.message : String(e)})`);
    }
    if (bytes.length > MAX_CLIP_BYTES) throw new ShareLinkError('clip', `inflates to more than ${MAX_CLIP_BYTES} bytes`);
    source = { kind: 'clip', name, bytes };
  } else throw new ShareLinkError('src', `'demo' or 'clip' expected, got '${src}'`);
  let settings: Settings;
  try {
    settings = validateSettings(
      {
        samples: need('samples'), saved: need('saved'), seed: need('seed'), frames: need('frames'), prior: p.get('prior'), refine: p.get('refine'),
        mode: p.get('mode'), lineage: p.get('lineage'), floor: p.get('floor'), smooth: p.get('smooth'),
      },
      priorAvailable, '', version === '1' ? legacyAbsent(priorAvailable) : CURRENT_ABSENT);
  } catch (e) {
    if (e instanceof ShareLinkError) throw e;
    throw new Error(`shared link: ${(e as Error).message}`);
  }
  const scene = p.get('scene');
  if (scene !== null && !isPresetName(scene)) {
    throw new ShareLinkError('scene', `one of ${PRESET_NAMES.join(', ')} expected (links carry preset scenes only), got '${scene}'`);
  }
  const read: ShareRead = {};
  const up = p.get('up'), units = p.get('units'), calibration = p.get('calibration');
  if (up !== null) {
    if (!AXIS_NAMES.includes(up as Axis)) throw new ShareLinkError('up', `one of ${AXIS_NAMES.join(', ')} expected, got '${up}'`);
    read.up = up as Axis;
  }
  if (units !== null) {
    if (!Object.keys(UNIT_METRES).includes(units)) throw new ShareLinkError('units', `one of ${Object.keys(UNIT_METRES).join(', ')} expected, got '${units}'`);
    read.units = units as LengthUnit;
  }
  if (calibration !== null) {
    if (calibration !== 'trim' && calibration !== 'keep') throw new ShareLinkError('calibration', `'trim' or 'keep' expected, got '${calibration}'`);
    read.calibration = calibration;
  }
  const contacts = p.get('contacts');
  if (contacts !== null) {
    if (contacts !== '0' && contacts !== '1') throw new ShareLinkError('contacts', `0 or 1 expected, got '${contacts}'`);
    if (contacts === '1') read.contacts = true;
  }
  if (Object.keys(read).length && source.kind !== 'clip') throw new ShareLinkError(Object.keys(read)[0], 'applies to a clip (src=clip), not to the demo');
  const noise = p.get('noise');
  if (noise !== null) {
    const levels = ['0', ...PERTURB_LEVELS.map(String)];
    if (!levels.includes(noise)) throw new ShareLinkError('noise', `one of ${levels.join(', ')} expected, got '${noise}'`);
    if (source.kind !== 'demo') throw new ShareLinkError('noise', 'applies to the demo (src=demo), not to a clip');
    if (noise !== '0') source = { kind: 'demo', noise: Number(noise) as PerturbLevel };
  }
  const run = p.get('run');
  if (run !== null && run !== '0' && run !== '1') throw new ShareLinkError('run', `0 or 1 expected, got '${run}'`);
  // no scene field: the flat ground (the state then has none either, as encodeShare was given)
  return { source, settings, ...(scene === null ? {} : { scene }), ...(Object.keys(read).length ? { read } : {}), run: run === '1' };
}
