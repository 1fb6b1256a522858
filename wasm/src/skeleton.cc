#include "skeleton.h"

#include <cmath>

#include "smpl_neutral.inc"  // generated from wasm/data/smpl_neutral.json

static_assert(MOCON_SMPL_COUNT == mocon::kSmplJoints, "smpl_neutral.json must list 24 joints");

namespace mocon {

const char* const kSmplNames[kSmplJoints] = {MOCON_SMPL_NAMES};
const int kSmplParents[kSmplJoints] = {MOCON_SMPL_PARENTS};

int smpl_mirror(int joint) {
  static const int mirror[kSmplJoints] = {0,  2,  1,  3,  5,  4,  6,  8,  7,  9,  11, 10,
                                          12, 14, 13, 15, 17, 16, 19, 18, 21, 20, 23, 22};
  return mirror[joint];
}

Skeleton neutral_skeleton() {
  static const double joints[kSmplJoints][3] = {MOCON_SMPL_JOINTS};
  Skeleton s;
  for (int j = 0; j < kSmplJoints; j++) s.joints[j] = {joints[j][0], joints[j][1], joints[j][2]};
  return s;
}

std::string validate_skeleton(const Skeleton& s) {
  for (int j = 0; j < kSmplJoints; j++) {
    for (int k = 0; k < 3; k++) {
      if (!std::isfinite(s.joints[j][k])) {
        return std::string("joint ") + kSmplNames[j] + " (" + std::to_string(j) +
               ") has a non-finite coordinate";
      }
      if (std::fabs(s.joints[j][k]) > 10) {
        return std::string("joint ") + kSmplNames[j] + " lies " +
               std::to_string(s.joints[j][k]) + " m from the origin (expected metres, |x| <= 10)";
      }
    }
  }
  for (int j = 1; j < kSmplJoints; j++) {
    const Vec3& a = s.joints[kSmplParents[j]];
    const Vec3& b = s.joints[j];
    const double len = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                 (a[2] - b[2]) * (a[2] - b[2]));
    if (len < 1e-3) {
      return std::string("bone ") + kSmplNames[kSmplParents[j]] + " -> " + kSmplNames[j] +
             " has length " + std::to_string(len) + " m (expected at least 1 mm)";
    }
  }
  return "";
}

Skeleton symmetrise(const Skeleton& s) {
  std::array<Vec3, kSmplJoints> bone{};
  for (int j = 1; j < kSmplJoints; j++) {
    for (int k = 0; k < 3; k++) bone[j][k] = s.joints[j][k] - s.joints[kSmplParents[j]][k];
  }
  std::array<Vec3, kSmplJoints> sym = bone;
  for (int j = 1; j < kSmplJoints; j++) {
    const int m = smpl_mirror(j);
    if (m == j) {
      sym[j][0] = 0;
    } else {
      sym[j][0] = 0.5 * (bone[j][0] - bone[m][0]);
      sym[j][1] = 0.5 * (bone[j][1] + bone[m][1]);
      sym[j][2] = 0.5 * (bone[j][2] + bone[m][2]);
    }
  }
  Skeleton out;
  out.joints[kPelvis] = s.joints[kPelvis];
  for (int j = 1; j < kSmplJoints; j++) {  // parents precede children in SMPL order
    for (int k = 0; k < 3; k++) out.joints[j][k] = out.joints[kSmplParents[j]][k] + sym[j][k];
  }
  return out;
}

}  // namespace mocon
