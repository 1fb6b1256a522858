// BVH → SMPL-24 retargeting. Each SMPL joint gets a target point on the BVH
// skeleton (a preset or the name heuristic, bvh-presets.ts). Per frame, every
// SMPL joint's world rotation is fitted so that its rest bones point where the
// BVH's bones point: one child bone → the BVH joint's own rotation (which
// carries the twist) corrected by the smallest swing; several child bones →
// the best-fit rotation of all of them. Rest-pose differences are removed
// first, so a BVH at its rest pose gives the SMPL pose with the same bone
// directions (a BVH T-pose gives the SMPL T-pose). Root translation follows
// the BVH pelvis target, scaled to SMPL size.
import { AXIS_VECTORS, lowestPoints, snapAxis, upFromMotion, upFromRest, type UpDetection, type UpRule } from './bvh-axes';
import { bvhWorld, parseBvh, type BvhFile } from './bvh';
import { BVH_PRESETS, HEURISTIC_KEYWORDS, normalizeJointName, type TargetSpec } from './bvh-presets';
import { contactOffsets, contactSliding, jointContacts } from './contacts';
import { MotionFormatError } from './errors';
import { fkAll } from './fk';
import {
  dot, fitRotation, norm, quatBetween, quatConj, quatFromMat3, quatMul, quatNormalize, quatRotate, sub,
  writeAxisAngleAt, type Mat3, type Quat, type Vec3,
} from './rotation';
import { SMPL_CHILDREN, SMPL_NAMES, SMPL_PARENTS, SMPL_REST } from './skeleton';
import { UNIT_METRES, type Axis, type LengthUnit, type ReferenceMotion, type RetargetReport } from './types';

export interface BvhReadOptions {
  units?: LengthUnit;         // override the detected units
  upAxis?: Axis;              // override the detected up axis of the BVH
  upRule?: UpRule;            // how to detect it: 'motion' (default) or 'rest' (the rest pose alone, as before)
  scale?: 'smpl' | 'source';  // 'smpl' (default): scale translation to SMPL size; 'source': keep metres
  preset?: string;            // force a preset by name (default: best match)
  contacts?: boolean;         // keep the source's foot contacts (contacts.ts): the root follows the planted feet
}

/** +90° about x: SMPL's y-up body frame to the z-up world (the AMASS standing root orientation). */
export const Y_UP_TO_Z_UP: Quat = [Math.SQRT1_2, Math.SQRT1_2, 0, 0];

interface Target { from: number; to: number; t: number }  // to = -1: the joint itself

export interface RetargetPlan {
  targets: (Target | null)[];   // per SMPL joint
  axes: Quat;                   // BVH axes → SMPL body axes
  unitMetres: number;
  bodyScale: number;
  fitChildren: number[][];      // nearest mapped SMPL descendants per joint
  restAlign: Quat[];            // per SMPL joint: rotation taking SMPL rest bones to BVH rest bones
  report: RetargetReport;
}

function resolveName(spec: string | string[], index: Map<string, number>): number {
  for (const n of Array.isArray(spec) ? spec : [spec]) {
    const i = index.get(normalizeJointName(n));
    if (i !== undefined) return i;
  }
  return -1;
}

function resolveSpec(spec: TargetSpec, index: Map<string, number>): Target | null {
  if (typeof spec === 'string' || Array.isArray(spec)) {
    const i = resolveName(spec, index);
    return i < 0 ? null : { from: i, to: -1, t: 0 };
  }
  const a = resolveName(spec.from, index), b = resolveName(spec.to, index);
  return a < 0 || b < 0 ? null : { from: a, to: b, t: spec.t };
}

function isAncestor(bvh: BvhFile, a: number, b: number): boolean {
  for (let p = bvh.joints[b].parent; p >= 0; p = bvh.joints[p].parent) if (p === a) return true;
  return false;
}

/** Side and core of a BVH joint name: 'LeftUpLeg' → left/upleg, 'thigh.L' → left/thigh, 'LThumb' → left/thumb. */
function splitSide(name: string): { side: 'left' | 'right' | null; core: string } {
  const bare = name.replace(/^.*[:|]/, '');
  const n = normalizeJointName(bare);
  for (const side of ['left', 'right'] as const) {
    if (n.startsWith(side)) return { side, core: n.slice(side.length) };
    if (n.endsWith(side)) return { side, core: n.slice(0, -side.length) };
  }
  const m1 = /^([LR])[A-Z_.\-]/.exec(bare);
  if (m1) return { side: m1[1] === 'L' ? 'left' : 'right', core: normalizeJointName(bare.slice(1)) };
  const m2 = /[._\-\s]([LlRr])$/.exec(bare);
  if (m2) return { side: m2[1].toLowerCase() === 'l' ? 'left' : 'right', core: normalizeJointName(bare.slice(0, -2)) };
  return { side: null, core: n };
}

/** Name heuristic for SMPL joints still without a target; each chain is kept in tree order. */
function heuristicTargets(bvh: BvhFile, targets: (Target | null)[], used: Set<number>): void {
  const parts = bvh.joints.map((j) => splitSide(j.name));
  const chains: [string | null, string[]][] = [
    [null, ['pelvis', 'spine1', 'spine2', 'spine3', 'neck', 'head']],
    ['left', ['hip', 'knee', 'ankle', 'foot']], ['right', ['hip', 'knee', 'ankle', 'foot']],
    ['left', ['collar', 'shoulder', 'elbow', 'wrist', 'hand']], ['right', ['collar', 'shoulder', 'elbow', 'wrist', 'hand']],
  ];
  for (const [side, chain] of chains) {
    let prev = -1;
    for (const part of chain) {
      const smpl = SMPL_NAMES.indexOf(side ? `${side}_${part}` : part);
      const cur = targets[smpl];
      if (cur) { prev = cur.from; continue; }
      const ok = (i: number) => parts[i].side === side && !used.has(i) && (prev < 0 || isAncestor(bvh, prev, i));
      let pick = -1;
      for (const kw of HEURISTIC_KEYWORDS[part]) {
        pick = parts.findIndex((p, i) => p.core === kw && ok(i));
        if (pick >= 0) break;
      }
      if (pick < 0) {
        for (const kw of HEURISTIC_KEYWORDS[part]) {
          pick = parts.findIndex((p, i) => kw.length > 2 && p.core.includes(kw) && ok(i));
          if (pick >= 0) break;
        }
      }
      if (pick >= 0) {
        targets[smpl] = { from: pick, to: -1, t: 0 };
        used.add(pick);
        prev = pick;
      }
    }
  }
  // A root is always there: without a named pelvis, the BVH root stands in.
  if (!targets[0] && !used.has(0)) { targets[0] = { from: 0, to: -1, t: 0 }; used.add(0); }
}

/**
 * The joints a person cannot be read without (a limb or the head left at
 * rest would be followed as if the actor held it so): a clear error naming
 * the ones missing and the joints the file has.
 */
const REQUIRED: (string | string[])[] = [
  'pelvis', ['head', 'neck'], 'left_hip', 'right_hip', 'left_knee', 'right_knee', 'left_ankle', 'right_ankle', 'left_shoulder', 'right_shoulder',
];

function requireBody(bvh: BvhFile, targets: readonly (Target | null)[]): void {
  const has = (n: string) => targets[SMPL_NAMES.indexOf(n)] !== null;
  const missing = REQUIRED.filter((r) => !(Array.isArray(r) ? r.some(has) : has(r))).map((r) => (Array.isArray(r) ? r.join(' or ') : r));
  if (!missing.length) return;
  const names = bvh.joints.map((j) => j.name);
  throw new MotionFormatError(bvh.file, 'joints', `a human skeleton (${REQUIRED.map((r) => (Array.isArray(r) ? r.join('/') : r)).join(', ')})`,
    `no joint found for ${missing.join(', ')}; the file has ${names.slice(0, 40).join(', ')}${names.length > 40 ? `, … (${names.length})` : ''}`);
}

function targetPoint(tg: Target, positions: readonly Vec3[]): Vec3 {
  const a = positions[tg.from];
  if (tg.to < 0) return a;
  const b = positions[tg.to];
  return [a[0] + (b[0] - a[0]) * tg.t, a[1] + (b[1] - a[1]) * tg.t, a[2] + (b[2] - a[2]) * tg.t];
}

function describe(bvh: BvhFile, tg: Target): string {
  const a = bvh.joints[tg.from].name;
  return tg.to < 0 ? a : `${a}→${bvh.joints[tg.to].name}@${tg.t}`;
}

/** The up axis the frames show: the head (`top`) against the mean of `feet`, else the floor (bvh-axes.ts); throws when they do not tell. */
function upOfMotion(bvh: BvhFile, top: Target, feetTargets: readonly Target[], restUp: Axis): UpDetection {
  const head: Vec3[] = [], feet: Vec3[] = [], joints: Vec3[][] = [];
  for (let f = 0; f < bvh.frames; f++) {
    const pos = bvhWorld(bvh, f).positions;
    head.push(targetPoint(top, pos));
    const pts = feetTargets.map((t) => targetPoint(t, pos));
    feet.push([0, 1, 2].map((i) => pts.reduce((s, p) => s + p[i], 0) / pts.length) as Vec3);
    joints.push(pos);
  }
  return upFromMotion(bvh.file, head, feet, () => lowestPoints(joints), restUp);
}

/** Decides mapping, axes, units and scale for a BVH skeleton (its rest pose, and its frames for the up axis). */
export function planRetarget(bvh: BvhFile, options: BvhReadOptions = {}): RetargetPlan {
  const index = new Map<string, number>();
  bvh.joints.forEach((j, i) => { if (!index.has(normalizeJointName(j.name))) index.set(normalizeJointName(j.name), i); });

  // 1. Mapping: the preset resolving the most SMPL joints, then the heuristic for the rest.
  let bestName = 'heuristic';
  let best: (Target | null)[] = SMPL_NAMES.map(() => null);
  let bestCount = 0;
  const presets = options.preset ? BVH_PRESETS.filter((p) => p.name === options.preset) : BVH_PRESETS;
  if (options.preset && !presets.length) {
    throw new MotionFormatError(bvh.file, 'preset', `one of ${BVH_PRESETS.map((p) => p.name).join(', ')}`, `got '${options.preset}'`);
  }
  for (const p of presets) {
    const t = SMPL_NAMES.map((n) => (p.joints[n] ? resolveSpec(p.joints[n]!, index) : null));
    const count = t.filter(Boolean).length;
    if (count > bestCount) { bestCount = count; best = t; bestName = p.name; }
  }
  if (bestCount < 12 && !options.preset) { best = SMPL_NAMES.map(() => null); bestName = 'heuristic'; }
  const targets = best;
  const used = new Set(targets.flatMap((t) => (t ? [t.from] : [])));
  heuristicTargets(bvh, targets, used);
  if (bestName !== 'heuristic' && targets.filter(Boolean).length > bestCount) bestName += '+heuristic';
  requireBody(bvh, targets);

  // 2. Axes. Up from the motion: the axis the head stands above the feet along
  // in most frames, else the floor (bvh-axes.ts). Left from the rest pose's hips
  // (or shoulders), frame 0's when the rest pose has them along the up axis.
  const rest = bvhWorld(bvh, 0, true).positions;
  const restTarget = (name: string): Vec3 | null => {
    const t = targets[SMPL_NAMES.indexOf(name)];
    return t ? targetPoint(t, rest) : null;
  };
  // (requireBody: the pelvis, head or neck and both ankles are mapped)
  const at = (name: string) => targets[SMPL_NAMES.indexOf(name)]!;
  const topTarget = targets[SMPL_NAMES.indexOf('head')] ?? at('neck');
  const feetTargets = [at('left_ankle'), at('right_ankle')];
  const restUp = upFromRest(restTarget('pelvis')!, targetPoint(topTarget, rest));
  const rule: UpRule = options.upRule ?? 'motion';
  // the motion's own answer, also when an axis is given or the rest-pose rule
  // applies: a warning can then name the axis to pass
  let fromMotion: UpDetection | null = null;
  try {
    fromMotion = upOfMotion(bvh, topTarget, feetTargets, restUp.up);
  } catch (e) {
    if (!options.upAxis && rule === 'motion') throw e;
  }
  const detected = rule === 'motion' && fromMotion ? fromMotion : restUp;
  const upAxis: Axis = options.upAxis ?? detected.up;
  const upReason = options.upAxis ? 'given' : detected.reason;
  const pairs: [string, string][] = [['left_hip', 'right_hip'], ['left_shoulder', 'right_shoulder'], ['left_knee', 'right_knee']];
  const up = AXIS_VECTORS[upAxis];
  let leftAxis: Axis | null = null;
  for (const [l, r] of pairs) {
    const a = restTarget(l), b = restTarget(r);
    const d = a && b ? sub(a, b) : null;
    // a rest pose lying along the up axis sideways has no horizontal left: take the frames'
    if (d && norm(d) > 0 && Math.abs(dot(d, up)) < 0.7 * norm(d)) { leftAxis = snapAxis(d, upAxis); break; }
  }
  const lIdx = SMPL_NAMES.indexOf('left_hip'), rIdx = SMPL_NAMES.indexOf('right_hip');
  if (!leftAxis && targets[lIdx] && targets[rIdx]) {
    const pos = bvhWorld(bvh, 0).positions;
    const d = sub(targetPoint(targets[lIdx]!, pos), targetPoint(targets[rIdx]!, pos));
    if (norm(d) > 0) leftAxis = snapAxis(d, upAxis);
  }
  if (!leftAxis) leftAxis = upAxis.endsWith('x') ? 'y' : 'x';
  const left = AXIS_VECTORS[leftAxis];
  const fwd: Vec3 = [left[1] * up[2] - left[2] * up[1], left[2] * up[0] - left[0] * up[2], left[0] * up[1] - left[1] * up[0]];
  const axes = quatFromMat3([...left, ...up, ...fwd] as Mat3);

  // 3. Units from the body's length in the rest pose (joints and end sites along
  // the rest pose's own pelvis → head axis), nearest to a 1.5 m person.
  const along = AXIS_VECTORS[restUp.up];
  let lo = Infinity, hi = -Infinity;
  bvh.joints.forEach((j, i) => {
    const pts = [rest[i]];
    if (j.endSite) {
      pts.push([rest[i][0] + j.endSite[0], rest[i][1] + j.endSite[1], rest[i][2] + j.endSite[2]]);
    }
    for (const p of pts) {
      const h = dot(p, along);
      lo = Math.min(lo, h); hi = Math.max(hi, h);
    }
  });
  const height = hi - lo;
  let units: LengthUnit = options.units ?? 'cm';
  if (!options.units) {
    let bestErr = Infinity;
    for (const [u, m] of Object.entries(UNIT_METRES) as [LengthUnit, number][]) {
      const err = Math.abs(Math.log((height * m) / 1.5));
      if (err < bestErr) { bestErr = err; units = u; }
    }
  }
  const unitMetres = UNIT_METRES[units];
  const unitsReason = options.units ? 'given'
    : `the rest pose is ${(height * unitMetres).toFixed(2)} m long in them, the unit nearest to a 1.5 m person`;

  // 4. Body scale: SMPL bone lengths over the matching target distances, summed.
  const mappedAncestor = (k: number): number => {
    for (let p = SMPL_PARENTS[k]; p >= 0; p = SMPL_PARENTS[p]) if (targets[p]) return p;
    return -1;
  };
  let smplLen = 0, srcLen = 0;
  for (let k = 1; k < 24; k++) {
    const m = mappedAncestor(k);
    if (!targets[k] || m < 0) continue;
    const d = norm(sub(targetPoint(targets[k]!, rest), targetPoint(targets[m]!, rest))) * unitMetres;
    if (d < 1e-9) continue;
    smplLen += norm(sub(SMPL_REST[k], SMPL_REST[m]));
    srcLen += d;
  }
  const bodyScale = options.scale === 'source' || srcLen === 0 ? 1 : smplLen / srcLen;

  // 5. Fit sets and rest alignment.
  const fitChildren: number[][] = SMPL_NAMES.map(() => []);
  const collect = (k: number, c: number) => {
    if (targets[c]) fitChildren[k].push(c);
    else for (const g of SMPL_CHILDREN[c]) collect(k, g);
  };
  for (let k = 0; k < 24; k++) for (const c of SMPL_CHILDREN[k]) collect(k, c);
  const restSmpl = (p: Vec3): Vec3 => quatRotate(axes, p);
  // Rest alignment, parent first: a joint starts from its parent's alignment and
  // adds the smallest swing that takes its SMPL bone onto the BVH bone, so a
  // rest difference of a whole limb (A-pose vs T-pose) does not leave twists
  // further down the chain. Several child bones: the best-fit rotation.
  const restAlign: Quat[] = [];
  for (let k = 0; k < 24; k++) {
    const p = SMPL_PARENTS[k];
    const inherited: Quat = p < 0 ? [1, 0, 0, 0] : restAlign[p];
    if (!targets[k]) { restAlign.push(inherited); continue; }
    const tk = restSmpl(targetPoint(targets[k]!, rest));
    const kids = fitChildren[k].filter((c) => norm(sub(restSmpl(targetPoint(targets[c]!, rest)), tk)) > 1e-9);
    fitChildren[k] = kids;
    const d = kids.map((c) => unit(sub(SMPL_REST[c], SMPL_REST[k])));
    const e = kids.map((c) => unit(sub(restSmpl(targetPoint(targets[c]!, rest)), tk)));
    if (kids.length === 0) restAlign.push(inherited);
    else if (kids.length === 1) restAlign.push(quatNormalize(quatMul(quatBetween(quatRotate(inherited, d[0]), e[0]), inherited)));
    else restAlign.push(fitRotation(d, e));
  }

  const usedSrc = new Set(targets.flatMap((t) => (t ? (t.to >= 0 ? [t.from, t.to] : [t.from]) : [])));
  const report: RetargetReport = {
    preset: bestName,
    mapped: Object.fromEntries(targets.flatMap((t, k) => (t ? [[SMPL_NAMES[k], describe(bvh, t)]] : []))),
    unmapped: SMPL_NAMES.filter((_, k) => !targets[k]),
    unusedSource: bvh.joints.filter((_, i) => !usedSrc.has(i)).map((j) => j.name),
    bodyScale,
    units,
    unitsDetected: !options.units,
    upAxis,
    upReason,
    unitsReason,
    motionUp: fromMotion,
  };
  return { targets, axes, unitMetres, bodyScale, fitChildren, restAlign, report };
}

function unit(v: Vec3): Vec3 {
  const n = norm(v);
  return n > 0 ? [v[0] / n, v[1] / n, v[2] / n] : [0, 0, 0];
}

/** Target points of the SMPL joints at frame f: world z-up metres at SMPL scale (NaN where unmapped). */
export function bvhTargetPositions(bvh: BvhFile, plan: RetargetPlan, f: number, positions = bvhWorld(bvh, f).positions): Float64Array {
  const out = new Float64Array(72).fill(NaN);
  const k0 = plan.unitMetres * plan.bodyScale;
  const toWorld = quatMul(Y_UP_TO_Z_UP, plan.axes);
  plan.targets.forEach((t, k) => {
    if (!t) return;
    const p = quatRotate(toWorld, targetPoint(t, positions));
    out[3 * k] = p[0] * k0; out[3 * k + 1] = p[1] * k0; out[3 * k + 2] = p[2] * k0;
  });
  return out;
}

/** Retargets every frame of a parsed BVH to a ReferenceMotion (source fps, no other processing). */
export function retargetBvh(bvh: BvhFile, options: BvhReadOptions = {}): ReferenceMotion {
  const plan = planRetarget(bvh, options);
  const n = bvh.frames;
  const poses = new Float64Array(n * 72);
  const trans = new Float64Array(n * 3);
  const axesInv = quatConj(plan.axes);
  const G: Quat[] = new Array(24);
  const source = options.contacts ? new Float64Array(n * 72) : null;
  for (let f = 0; f < n; f++) {
    const world = bvhWorld(bvh, f);
    const tp = bvhTargetPositions(bvh, plan, f, world.positions);
    source?.set(tp, 72 * f);
    // Work in the SMPL body frame (y-up): undo the final y-up → z-up turn on the targets.
    const T: Vec3[] = plan.targets.map((t, k) =>
      t ? quatRotate(quatConj(Y_UP_TO_Z_UP), [tp[3 * k], tp[3 * k + 1], tp[3 * k + 2]]) : [0, 0, 0]);
    for (let k = 0; k < 24; k++) {
      const t = plan.targets[k];
      const p = SMPL_PARENTS[k];
      if (!t) { G[k] = p < 0 ? [1, 0, 0, 0] : G[p]; continue; }
      const kids = plan.fitChildren[k];
      if (kids.length >= 2) {
        G[k] = fitRotation(
          kids.map((c) => unit(sub(SMPL_REST[c], SMPL_REST[k]))),
          kids.map((c) => unit(sub(T[c], T[k]))),
        );
        continue;
      }
      const src = quatMul(quatMul(plan.axes, world.rotations[t.from]), axesInv);
      const g0 = quatNormalize(quatMul(src, plan.restAlign[k]));
      if (kids.length === 0) { G[k] = g0; continue; }
      const c = kids[0];
      const now = quatRotate(g0, sub(SMPL_REST[c], SMPL_REST[k]));
      G[k] = quatNormalize(quatMul(quatBetween(now, sub(T[c], T[k])), g0));
    }
    for (let k = 0; k < 24; k++) {
      const p = SMPL_PARENTS[k];
      const local = p < 0 ? quatMul(Y_UP_TO_Z_UP, G[0]) : quatMul(quatConj(G[p]), G[k]);
      writeAxisAngleAt(local, poses, f * 72 + 3 * k);
    }
    trans[3 * f] = tp[0] - SMPL_REST[0][0];
    trans[3 * f + 1] = tp[1] - SMPL_REST[0][1];
    trans[3 * f + 2] = tp[2] - SMPL_REST[0][2];
  }
  // Frame times are written rounded (.0083333 for 120 Hz): snap to a near integer rate.
  const raw = 1 / bvh.frameTime;
  const fps = Math.abs(raw - Math.round(raw)) < 0.01 ? Math.round(raw) : raw;
  const motion: ReferenceMotion = {
    fps,
    frames: n,
    trans,
    poses,
    meta: {
      source: bvh.file,
      format: 'bvh',
      sourceFps: fps,
      sourceFrames: n,
      units: plan.report.units,
      upAxis: plan.report.upAxis,
      steps: [],
      retarget: plan.report,
      ...(bvh.warnings.length ? { warnings: bvh.warnings } : {}),
    },
  };
  if (source) motion.meta.retarget = { ...plan.report, contacts: keepContacts(source, motion) };
  return motion;
}

/**
 * Moves the retargeted root (`m.trans`, in place) so the source's planted
 * foot points (found on `source`, the BVH's joints at SMPL scale) stay
 * planted on the SMPL body; returns what it measured.
 */
function keepContacts(source: Float64Array, m: ReferenceMotion): NonNullable<RetargetReport['contacts']> {
  const { fps, frames: n } = m;
  const flags = jointContacts(source, n, fps);
  const copied = fkAll(m);
  const offsets = contactOffsets(copied, n, flags);
  const kept = copied.slice();
  for (let f = 0; f < n; f++) {
    for (let i = 0; i < 2; i++) {
      m.trans[3 * f + i] += offsets[2 * f + i];
      for (let j = 0; j < 24; j++) kept[72 * f + 3 * j + i] += offsets[2 * f + i];
    }
  }
  let planted = 0;
  for (let f = 0; f < n; f++) if (flags.subarray(4 * f, 4 * f + 4).some(Boolean)) planted++;
  const mmPerS = (v: number | null) => (v === null ? null : 1000 * v);
  return {
    frames: planted,
    slidingSourceMmPerS: mmPerS(contactSliding(source, n, fps, flags)),
    slidingCopiedMmPerS: mmPerS(contactSliding(copied, n, fps, flags)),
    slidingKeptMmPerS: mmPerS(contactSliding(kept, n, fps, flags)),
  };
}

/** Reads a BVH file's text into a ReferenceMotion retargeted to SMPL-24. */
export function readBvh(text: string, file: string, options: BvhReadOptions = {}): ReferenceMotion {
  return retargetBvh(parseBvh(text, file), options);
}
