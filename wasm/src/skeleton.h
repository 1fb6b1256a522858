// The SMPL 24-joint skeleton the physical character is built from: topology,
// the built-in neutral joints, validation and left/right symmetrisation.
#ifndef MOCON_SKELETON_H_
#define MOCON_SKELETON_H_

#include <array>
#include <string>

namespace mocon {

constexpr int kSmplJoints = 24;

enum SmplJoint {
  kPelvis = 0, kLeftHip, kRightHip, kSpine1, kLeftKnee, kRightKnee, kSpine2,
  kLeftAnkle, kRightAnkle, kSpine3, kLeftFoot, kRightFoot, kNeck, kLeftCollar,
  kRightCollar, kHead, kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow,
  kLeftWrist, kRightWrist, kLeftHand, kRightHand
};

extern const char* const kSmplNames[kSmplJoints];
extern const int kSmplParents[kSmplJoints];

// Left/right partner of each joint (itself for the central chain).
int smpl_mirror(int joint);

using Vec3 = std::array<double, 3>;

// Joint locations in SMPL's own T-pose frame: +y up, +x to the subject's
// left, +z forward, metres.
struct Skeleton {
  std::array<Vec3, kSmplJoints> joints;
};

// The neutral mean-shape joints of wasm/data/smpl_neutral.json.
Skeleton neutral_skeleton();

// "" if the skeleton is usable, else what is wrong (which joint or bone).
std::string validate_skeleton(const Skeleton& s);

// Neural MoCon (Huang et al., CVPR 2022), supplementary Sec. 1.1:
// bones of symmetric parts differ slightly; average them.
// Every bone (child - parent offset) of a left/right pair becomes the mean of
// the left bone and the mirrored right bone, so lengths and directions match;
// bones of the central chain lose their sideways (x) component. Joints are
// then rebuilt from the pelvis down, so the pelvis stays where it was.
Skeleton symmetrise(const Skeleton& s);

}  // namespace mocon

#endif  // MOCON_SKELETON_H_
