// Joint-name presets mapping the 24 SMPL joints to BVH joints, and the name
// heuristic used when no preset fits. A target is a BVH joint, a list of
// alternatives (first present wins), or a point part-way along a BVH bone
// ({ from, to, t }), for SMPL joints that the source skeleton lacks (e.g. the
// clavicle joints of CMU, which sit at the spine). See docs/motion.md.

export type TargetSpec = string | string[] | { from: string | string[]; to: string | string[]; t: number };

export interface BvhPreset {
  name: string;
  description: string;
  joints: Partial<Record<string, TargetSpec>>;  // SMPL joint name -> target
}

function sided(
  name: string, description: string,
  centre: Record<string, TargetSpec>,
  side: (s: 'left' | 'right') => Record<string, TargetSpec>,
): BvhPreset {
  const joints: Record<string, TargetSpec> = { ...centre };
  for (const s of ['left', 'right'] as const) {
    for (const [k, v] of Object.entries(side(s))) joints[`${s}_${k}`] = v;
  }
  return { name, description, joints };
}

const cap = (s: 'left' | 'right') => (s === 'left' ? 'Left' : 'Right');
const letter = (s: 'left' | 'right') => (s === 'left' ? 'L' : 'R');

// Built by calls: marked pure so a bundle that imports this module without
// reading the presets (the page's, through the export code) leaves them out.
export const BVH_PRESETS: readonly BvhPreset[] = /* @__PURE__ */ (() => [
  sided('smpl', 'SMPL joint names (our own BVH export)',
    Object.fromEntries(['pelvis', 'spine1', 'spine2', 'spine3', 'neck', 'head'].map((n) => [n, n])),
    (s) => Object.fromEntries(['hip', 'knee', 'ankle', 'foot', 'collar', 'shoulder', 'elbow', 'wrist', 'hand'].map((n) => [n, `${s}_${n}`]))),
  sided('cmu', 'CMU mocap, cgspeed BVH conversion (31 joints: Hips, LHipJoint, LowerBack, Spine1, Neck1, LFingers, …)',
    {
      pelvis: 'Hips',
      spine1: 'Spine',
      spine2: { from: 'Spine', to: 'Spine1', t: 0.65 },
      spine3: 'Spine1',
      neck: 'Neck1',
      head: 'Head',
    },
    (s) => ({
      hip: `${cap(s)}UpLeg`, knee: `${cap(s)}Leg`, ankle: `${cap(s)}Foot`, foot: `${cap(s)}ToeBase`,
      collar: { from: `${cap(s)}Shoulder`, to: `${cap(s)}Arm`, t: 0.45 },
      shoulder: `${cap(s)}Arm`, elbow: `${cap(s)}ForeArm`, wrist: `${cap(s)}Hand`, hand: `${letter(s)}Fingers`,
    })),
  sided('motionbuilder', 'MotionBuilder-style names (Hips, Ab, Chest, Neck, Head, LeftCollar, LeftShoulder, LeftElbow, LeftWrist, LeftHip, LeftKnee, LeftAnkle, LeftToes)',
    {
      pelvis: 'Hips',
      spine1: 'Ab',
      spine2: { from: 'Ab', to: 'Chest', t: 0.7 },
      spine3: 'Chest',
      neck: 'Neck',
      head: 'Head',
    },
    (s) => ({
      hip: `${cap(s)}Hip`, knee: `${cap(s)}Knee`, ankle: `${cap(s)}Ankle`, foot: [`${cap(s)}Toes`, `${cap(s)}Toe`],
      collar: { from: `${cap(s)}Collar`, to: `${cap(s)}Shoulder`, t: 0.45 },
      shoulder: `${cap(s)}Shoulder`, elbow: `${cap(s)}Elbow`, wrist: `${cap(s)}Wrist`,
      hand: [`${cap(s)}Hand`, `${cap(s)}Fingers`],
    })),
  sided('mixamo', 'Mixamo (mixamorig: prefix; Spine, Spine1, Spine2, LeftArm, LeftForeArm, LeftUpLeg, …)',
    { pelvis: 'Hips', spine1: 'Spine', spine2: 'Spine1', spine3: 'Spine2', neck: 'Neck', head: 'Head' },
    (s) => ({
      hip: `${cap(s)}UpLeg`, knee: `${cap(s)}Leg`, ankle: `${cap(s)}Foot`, foot: `${cap(s)}ToeBase`,
      collar: `${cap(s)}Shoulder`, shoulder: `${cap(s)}Arm`, elbow: `${cap(s)}ForeArm`, wrist: `${cap(s)}Hand`,
      hand: [`${cap(s)}HandMiddle1`, `${cap(s)}HandIndex1`],
    })),
  sided('blender', 'Blender / Rigify metarig names (spine, spine.001…, thigh.L, shin.L, upper_arm.L, …)',
    {
      pelvis: ['hips', 'pelvis', 'spine'],
      spine1: 'spine.001', spine2: 'spine.002', spine3: 'spine.003',
      neck: ['neck', 'spine.004'], head: ['head', 'spine.006'],
    },
    (s) => ({
      hip: `thigh.${letter(s)}`, knee: `shin.${letter(s)}`, ankle: `foot.${letter(s)}`, foot: `toe.${letter(s)}`,
      collar: `shoulder.${letter(s)}`, shoulder: `upper_arm.${letter(s)}`, elbow: `forearm.${letter(s)}`,
      wrist: `hand.${letter(s)}`, hand: [`f_middle.01.${letter(s)}`, `palm.02.${letter(s)}`],
    })),
  // The DeepMimic humanoid3d skeleton as deepmimic.ts builds it (its URDF's
  // joint names, plus fixed points for the head and toes). Its one chest joint
  // sits where SMPL's spine2 does (0.236 m above the root against 0.244 m), so
  // the chest's rotation drives spine2; spine1 and spine3 are points on the
  // pelvis and chest bones at SMPL's heights (0.109/0.236 of root → chest,
  // 0.053/0.224 of chest → neck) and follow them rigidly.
  sided('deepmimic', 'DeepMimic humanoid3d (root, chest, neck, right_hip, right_knee, right_ankle, right_shoulder, right_elbow, …; web/src/motion/deepmimic.ts)',
    {
      pelvis: 'root',
      spine1: { from: 'root', to: 'chest', t: 0.46 },
      spine2: 'chest',
      spine3: { from: 'chest', to: 'neck', t: 0.24 },
      neck: 'neck',
      head: 'head',
    },
    (s) => ({
      hip: `${s}_hip`, knee: `${s}_knee`, ankle: `${s}_ankle`, foot: `${s}_toe`,
      collar: { from: 'chest', to: `${s}_shoulder`, t: 0.45 },
      shoulder: `${s}_shoulder`, elbow: `${s}_elbow`, wrist: `${s}_wrist`,
    })),
])();

/** Name normalisation for matching: case-insensitive, namespace prefixes
 *  ("mixamorig:", "Armature|") and separators (. _ - space) dropped. */
export function normalizeJointName(name: string): string {
  const bare = name.replace(/^.*[:|]/, '');
  return bare.toLowerCase().replace(/[._\-\s]/g, '');
}

/** Heuristic keywords per SMPL joint (normalised names, side stripped). Checked in order. */
export const HEURISTIC_KEYWORDS: Record<string, readonly string[]> = {
  pelvis: ['hips', 'hip', 'pelvis', 'root'],
  spine1: ['spine', 'abdomen', 'ab', 'lowerback', 'spine1'],
  spine2: ['spine1', 'spine2', 'midback', 'torso'],
  spine3: ['chest', 'spine2', 'spine3', 'upperchest', 'upperback', 'thorax'],
  neck: ['neck', 'neck1', 'lowerneck'],
  head: ['head'],
  hip: ['upleg', 'upperleg', 'thigh', 'hip', 'femur'],
  knee: ['leg', 'lowerleg', 'knee', 'shin', 'calf', 'tibia'],
  ankle: ['foot', 'ankle'],
  foot: ['toebase', 'toe', 'toes', 'ball'],
  collar: ['shoulder', 'collar', 'clavicle'],
  shoulder: ['arm', 'upperarm', 'shoulder', 'humerus'],
  elbow: ['forearm', 'lowerarm', 'elbow'],
  wrist: ['hand', 'wrist'],
  hand: ['fingers', 'handmiddle1', 'middle1', 'hand'],
};
