// BVH: the three Debian files load; our parser's world joint positions match
// three.js's BVHLoader; retargeting to SMPL follows the BVH's joints; a BVH
// with our exact skeleton comes back exactly; rest-pose differences are
// compensated; the SMPL BVH export round-trips.
import { Bone } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { describe, expect, it } from 'vitest';

import { bvhWorld, parseBvh, type BvhFile } from '../../web/src/motion/bvh';
import { bvhTargetPositions, planRetarget, readBvh, retargetBvh } from '../../web/src/motion/bvh-retarget';
import { writeBvh } from '../../web/src/motion/bvh-write';
import { demoMotion, DEMO_FRAMES } from '../../web/src/motion/demo';
import { fk } from '../../web/src/motion/fk';
import {
  axisAngleFromQuat, cross, eulerFromQuat, quatConj, quatFromAxisAngleParts, quatRotate, sub, type Quat, type Vec3,
} from '../../web/src/motion/rotation';
import { SMPL_CHILDREN, SMPL_NAMES, SMPL_PARENTS, SMPL_REST } from '../../web/src/motion/skeleton';
import { cachedBvh, maxAbsDiff, maxRotationError, randomMotion } from './motion-fixtures';

const FILES = ['01_01.bvh', '01_03.bvh', 'Boxing_Toes.bvh'];
const parsed = new Map<string, BvhFile>(FILES.map((f) => [f, parseBvh(cachedBvh(f), f)]));

describe('BVH parsing (real files)', () => {
  it('loads the three Debian files with their declared frames and rates', () => {
    expect(parsed.get('01_01.bvh')).toMatchObject({ frames: 2752, channelsPerFrame: 96 });
    expect(parsed.get('01_03.bvh')).toMatchObject({ frames: 4511, channelsPerFrame: 96 });
    expect(parsed.get('Boxing_Toes.bvh')).toMatchObject({ frames: 3069, channelsPerFrame: 66 });
    expect(parsed.get('01_01.bvh')!.joints).toHaveLength(31);
    expect(parsed.get('Boxing_Toes.bvh')!.joints).toHaveLength(21);
    // Boxing_Toes.bvh has one frame line more than it declares: tolerated, and said.
    expect(parsed.get('Boxing_Toes.bvh')!.warnings.join()).toMatch(/1 frame line/);
    for (const f of FILES) {
      const m = readBvh(cachedBvh(f), f);
      expect(m.poses.every(Number.isFinite) && m.trans.every(Number.isFinite)).toBe(true);
      expect(m.fps).toBe(f.startsWith('01') ? 120 : 100);
    }
  });

  it("matches three.js's BVHLoader: world positions of every joint on 100 frames within 1e-6 (relative)", () => {
    for (const f of FILES) {
      const bvh = parsed.get(f)!;
      const { skeleton, clip } = new BVHLoader().parse(cachedBvh(f));
      const bones = new Map(skeleton.bones.map((b) => [b.name, b]));
      const tracks = new Map(clip.tracks.map((t) => [t.name, t]));
      const root = skeleton.bones[0];
      let worst = 0;
      for (let s = 0; s < 100; s++) {
        const frame = Math.floor((s * (bvh.frames - 1)) / 99);
        for (const b of skeleton.bones) {
          const p = tracks.get(`${b.name}.position`), q = tracks.get(`${b.name}.quaternion`);
          if (p) b.position.fromArray(p.values, frame * 3);
          if (q) b.quaternion.fromArray(q.values, frame * 4);
        }
        root.updateMatrixWorld(true);
        const ours = bvhWorld(bvh, frame).positions;
        // Scale of the comparison: the extent of the skeleton in this frame.
        const extent = Math.max(...ours.flat().map(Math.abs));
        bvh.joints.forEach((j, i) => {
          const bone = bones.get(j.name) as Bone;
          const w = bone.getWorldPosition(bone.position.clone());
          worst = Math.max(worst, Math.hypot(w.x - ours[i][0], w.y - ours[i][1], w.z - ours[i][2]) / extent);
        });
      }
      console.log(`${f}: max relative difference to BVHLoader ${worst.toExponential(2)}`);
      expect(worst).toBeLessThan(1e-6);
    }
  });
});

/**
 * The BVH's own joint positions scaled to the SMPL skeleton bone by bone: each
 * mapped SMPL joint sits at its (mapped) parent's FK position plus the SMPL
 * bone length along the BVH's bone direction. Returns the mean over mapped
 * joints of the distance to our FK, per frame; and the same with the chain
 * built from the BVH pelvis alone (no FK), the stricter figure we report.
 */
function retargetErrors(bvh: BvhFile) {
  const motion = retargetBvh(bvh);
  const plan = planRetarget(bvh);
  const perFrame: number[] = [];
  const chained: number[] = [];
  for (let f = 0; f < bvh.frames; f++) {
    const p = fk(motion, f);
    const t = bvhTargetPositions(bvh, plan, f);
    const chain = new Float64Array(72);
    let sum = 0, sumChain = 0, n = 0;
    for (let k = 0; k < 24; k++) {
      if (Number.isNaN(t[3 * k])) continue;
      let a = SMPL_PARENTS[k];
      while (a >= 0 && Number.isNaN(t[3 * a])) a = SMPL_PARENTS[a];
      const dir = [0, 1, 2].map((i) => (a < 0 ? 0 : t[3 * k + i] - t[3 * a + i]));
      const len = a < 0 ? 0 : Math.hypot(...[0, 1, 2].map((i) => SMPL_REST[k][i] - SMPL_REST[a][i])) / Math.hypot(...dir);
      let d = 0, dc = 0;
      for (let i = 0; i < 3; i++) {
        const ref = a < 0 ? t[3 * k + i] : p[3 * a + i] + dir[i] * len;
        chain[3 * k + i] = a < 0 ? t[3 * k + i] : chain[3 * a + i] + dir[i] * len;
        d += (p[3 * k + i] - ref) ** 2;
        dc += (p[3 * k + i] - chain[3 * k + i]) ** 2;
      }
      sum += Math.sqrt(d); sumChain += Math.sqrt(dc); n++;
    }
    perFrame.push(sum / n);
    chained.push(sumChain / n);
  }
  const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
  return { mean: mean(perFrame), worst: Math.max(...perFrame), chained: mean(chained), report: plan.report };
}

describe('BVH → SMPL retargeting', () => {
  it('picks the presets and maps the joints of the real files', () => {
    const cmu = planRetarget(parsed.get('01_01.bvh')!).report;
    expect(cmu).toMatchObject({ preset: 'cmu', units: 'cmu', upAxis: 'y', unmapped: [] });
    const boxing = planRetarget(parsed.get('Boxing_Toes.bvh')!).report;
    expect(boxing).toMatchObject({ preset: 'motionbuilder', units: 'cm', upAxis: 'y' });
    expect(boxing.unmapped).toEqual(['left_hand', 'right_hand']);  // the file has no hand joints
  });

  for (const f of ['01_01.bvh', 'Boxing_Toes.bvh']) {
    it(`${f}: SMPL joints follow the BVH's joints (bone-scaled), every frame, mean ≤ 5 cm`, () => {
      const e = retargetErrors(parsed.get(f)!);
      console.log(`${f}: mean ${(e.mean * 100).toFixed(2)} cm, worst frame ${(e.worst * 100).toFixed(2)} cm; ` +
        `chained from the pelvis ${(e.chained * 100).toFixed(2)} cm; body scale ${e.report.bodyScale.toFixed(3)}`);
      expect(e.worst).toBeLessThan(0.05);
    });
  }

  it('a BVH of the SMPL skeleton under another naming (Mixamo) comes back exactly', () => {
    const truth = randomMotion(40, 7, 1.0, 60);
    const text = writeBvh(truth).replace(/(ROOT|JOINT) (\w+)/g, (_, kw, n) => `${kw} mixamorig:${MIXAMO[n]}`);
    const back = readBvh(text, 'mixamo.bvh');
    expect(back.meta.retarget!.preset).toBe('mixamo');
    // Every SMPL joint has its Mixamo counterpart here: FK positions agree exactly.
    for (let f = 0; f < truth.frames; f++) {
      const a = fk(truth, f), b = fk(back, f);
      expect(maxAbsDiff(a, b)).toBeLessThan(1e-6);
    }
  });

  it('rest-pose differences are compensated: an A-pose rest posed into a T-pose gives the SMPL T-pose', () => {
    // The SMPL skeleton with each arm swung 45° down at rest (about the axis
    // perpendicular to the upper arm and the vertical), and a frame whose
    // shoulder rotations lift the arms back into SMPL's rest directions.
    const down = Math.PI / 4;
    const swing = new Map<number, Quat>();
    const aPose = SMPL_REST.map((p) => [...p] as Vec3);
    for (const [s, chain] of [[16, [18, 20, 22]], [17, [19, 21, 23]]] as const) {
      const d = sub(SMPL_REST[chain[0]], SMPL_REST[s]);
      const q = quatFromAxisAngleParts(cross(d, [0, -1, 0]), down);
      swing.set(s, q);
      for (const j of chain) {
        const r = quatRotate(q, sub(SMPL_REST[j], SMPL_REST[s]));
        aPose[j] = [SMPL_REST[s][0] + r[0], SMPL_REST[s][1] + r[1], SMPL_REST[s][2] + r[2]];
      }
    }
    const rows: string[] = ['HIERARCHY'];
    const order: number[] = [];
    const emit = (j: number, depth: number) => {
      order.push(j);
      const p = SMPL_PARENTS[j];
      const off = p < 0 ? [0, 0, 0] : [0, 1, 2].map((i) => (aPose[j][i] - aPose[p][i]) * 100);
      rows.push(`${depth ? 'JOINT' : 'ROOT'} ${SMPL_NAMES[j]}`, '{', `OFFSET ${off.join(' ')}`,
        `CHANNELS ${depth ? '3' : '6 Xposition Yposition Zposition'} Zrotation Yrotation Xrotation`);
      if (!SMPL_CHILDREN[j].length) rows.push('End Site', '{', 'OFFSET 0 5 0', '}');
      for (const c of SMPL_CHILDREN[j]) emit(c, depth + 1);
      rows.push('}');
    };
    emit(0, 0);
    const deg = (q: Quat) => eulerFromQuat(q, ['z', 'y', 'x']).map((a) => (a * 180) / Math.PI);
    const lifted = order.flatMap((j) => {
      const rot = swing.has(j) ? deg(quatConj(swing.get(j)!)) : [0, 0, 0];
      return j === 0 ? [0, 90, 0, ...rot] : rot;
    });
    const restFrame = order.flatMap((j) => (j === 0 ? [0, 90, 0, 0, 0, 0] : [0, 0, 0]));
    rows.push('MOTION', 'Frames: 2', 'Frame Time: 0.0333333', lifted.join(' '), restFrame.join(' '));
    const m = readBvh(rows.join('\n'), 'apose.bvh');
    // Frame 0 (arms lifted into SMPL's rest directions): the SMPL T-pose.
    const tPose = new Float64Array(72);
    tPose.set([Math.PI / 2, 0, 0]);
    expect(maxRotationError(m.poses.subarray(0, 72), tPose)).toBeLessThan(1e-6);
    // Frame 1 (the BVH's own rest): the shoulders carry the 45° swing, everything else stays.
    const frame1 = tPose.slice();
    for (const [s, q] of swing) frame1.set(axisAngleFromQuat(q), 3 * s);
    expect(maxRotationError(m.poses.subarray(72, 144), frame1)).toBeLessThan(1e-6);
  });

  it('SMPL BVH export → read reproduces rotations and translations within 1e-5', () => {
    const truth = randomMotion(50, 3, 1.5, 30);
    const back = readBvh(writeBvh(truth), 'smpl.bvh');
    expect(back.meta.retarget!.preset).toBe('smpl');
    expect(back.meta.retarget!.bodyScale).toBeCloseTo(1, 9);
    const rot = maxRotationError(truth.poses, back.poses);
    const tr = maxAbsDiff(truth.trans, back.trans);
    console.log(`BVH round trip: rotation ${rot.toExponential(2)} rad, translation ${tr.toExponential(2)} m`);
    expect(rot).toBeLessThan(1e-5);
    expect(tr).toBeLessThan(1e-5);
    expect(back.fps).toBe(30);
  });

  it('the demo motion is the documented standing stretch of Boxing_Toes.bvh at 30 Hz', () => {
    const demo = demoMotion(cachedBvh('Boxing_Toes.bvh'));
    expect(demo.fps).toBe(30);
    expect(demo.frames).toBe(Math.floor(((DEMO_FRAMES.end - DEMO_FRAMES.start - 1) * 30) / 100) + 1);
    expect(demo.frames / demo.fps).toBeGreaterThanOrEqual(10);
    let low = Infinity;
    for (let f = 0; f < demo.frames; f++) {
      const p = fk(demo, f);
      low = Math.min(low, p[2]);
      for (const j of [7, 8, 10, 11]) expect(p[3 * j + 2]).toBeGreaterThanOrEqual(-1e-9);
    }
    expect(low).toBeGreaterThan(0.7);   // pelvis stays up: standing, not on the floor
    expect(demo.meta.steps.map((s) => s.op)).toEqual(['trim', 'ground', 'facing', 'resample']);
  });
});

/** SMPL joint → Mixamo name (test fixture for the naming test). */
const MIXAMO: Record<string, string> = {
  pelvis: 'Hips', spine1: 'Spine', spine2: 'Spine1', spine3: 'Spine2', neck: 'Neck', head: 'Head',
  ...Object.fromEntries((['left', 'right'] as const).flatMap((s) => {
    const S = s === 'left' ? 'Left' : 'Right';
    return [['hip', 'UpLeg'], ['knee', 'Leg'], ['ankle', 'Foot'], ['foot', 'ToeBase'], ['collar', 'Shoulder'],
      ['shoulder', 'Arm'], ['elbow', 'ForeArm'], ['wrist', 'Hand'], ['hand', 'HandMiddle1']].map(([a, b]) => [`${s}_${a}`, `${S}${b}`]);
  })),
};
