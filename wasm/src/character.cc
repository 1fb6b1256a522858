// Character construction. Conventions that make the rest of the system simple:
//  - Every body frame is the SMPL T-pose frame (+y up, +x left, +z forward);
//    only the root turns it into MuJoCo's z-up world (+90 deg about x, as in
//    AMASS). So a ball joint's qpos quaternion IS the SMPL local rotation of
//    that joint, and the root quaternion IS SMPL's global orientation.
//  - Each body's origin is its SMPL joint; SMPL's toe and hand joints become
//    sites of the ankle and wrist links they are merged into.
#include "character.h"

#include "sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

namespace mocon {

const int kMovableSmpl[kMovableJoints] = {kLeftHip,      kRightHip,      kSpine1,     kLeftKnee,  kRightKnee,
                                          kSpine2,       kLeftAnkle,     kRightAnkle, kSpine3,    kNeck,
                                          kLeftCollar,   kRightCollar,   kHead,       kLeftShoulder,
                                          kRightShoulder, kLeftElbow,    kRightElbow};

namespace {

// Table 1 of Neural MoCon (Huang et al., CVPR 2022, supplementary), per SMPL
// joint (the link is the body whose origin is the joint)
// and Table 3 (sampling bounds, radians, -x +x -y +y -z +z).
struct LinkSpec {
  int smpl;
  double mass, kp, kd, limit;
  double bounds[6];
};
constexpr double P = 1.57;
const LinkSpec kLinks[] = {
    {kLeftHip, 5.0, 500, 50, 300, {-2.0, 2.0, -0.57, 0.57, -0.27, 0.27}},
    {kRightHip, 5.0, 500, 50, 300, {-2.0, 2.0, -0.57, 0.57, -0.27, 0.27}},
    {kSpine1, 5.0, 500, 50, 300, {-P, P, -P, P, -P, P}},  // Lower Back
    {kLeftKnee, 3.0, 400, 40, 200, {-0.3, P, -0.27, 0.27, 0, 0}},
    {kRightKnee, 3.0, 400, 40, 200, {-0.3, P, -0.27, 0.27, 0, 0}},
    {kSpine2, 5.0, 500, 50, 300, {-P, P, -P, P, -P, P}},  // Upper Back
    {kLeftAnkle, 1.0, 300, 30, 100, {-0.57, 0.57, -0.57, 1.2, -0.57, 0.57}},
    {kRightAnkle, 1.0, 300, 30, 100, {-0.57, 0.57, -1.2, 0.57, -0.57, 0.57}},
    {kSpine3, 8.0, 500, 50, 300, {-P, P, -P, P, -P, P}},  // Chest
    {kNeck, 0.5, 200, 20, 100, {-0.57, 0.57, 0, 0, 0, 0}},  // Lower Neck
    {kLeftCollar, 1.0, 400, 40, 200, {-P, P, -P, P, -P, P}},
    {kRightCollar, 1.0, 400, 40, 200, {-P, P, -P, P, -P, P}},
    {kHead, 3.0, 200, 20, 100, {-0.57, 0.57, -0.57, 0.57, 0, 0}},  // Upper Neck
    {kLeftShoulder, 2.0, 400, 40, 200, {-P, P, -P, P, -P, P}},
    {kRightShoulder, 2.0, 400, 40, 200, {-P, P, -P, P, -P, P}},
    {kLeftElbow, 1.0, 300, 30, 150, {-P, P, -P, P, -P, P}},
    {kRightElbow, 1.0, 300, 30, 150, {-P, P, -P, P, -P, P}},
    {kLeftWrist, 0.5, 0, 0, 0, {0, 0, 0, 0, 0, 0}},  // fixed
    {kRightWrist, 0.5, 0, 0, 0, {0, 0, 0, 0, 0, 0}},
};
constexpr double kLinkInertia = 0.001;  // Table 1: every link, diagonal, kg m^2
// Rotor inertia on every ball-joint DoF (kg m^2). MuJoCo's Euler integrator
// applies joint damping (our implicit Kd) after the constraint solve, so on a
// 0.001 kg m^2 link the contact forces the solver chose barely move it: the
// feet dug 13-20 mm into the floor and slid. Armature is inside the solver's
// mass matrix; 0.05 is about h * Kd of Table 1's joints (0.04-0.1) and cut the
// feet's depth to 3 mm (docs/character.md).
constexpr double kJointArmature = 0.05;

const LinkSpec* link_of(int smpl) {
  for (const LinkSpec& l : kLinks) {
    if (l.smpl == smpl) return &l;
  }
  return nullptr;
}

bool is_body(int smpl) {
  return smpl != kLeftFoot && smpl != kRightFoot && smpl != kLeftHand && smpl != kRightHand;
}

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scl(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.15g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
std::string vec(const Vec3& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

// One MuJoCo step: the 1/240 s control step over its substeps.
double step_seconds(const CharacterOptions& o) { return 1.0 / (240.0 * o.substeps); }

// One collision shape in its body's frame. Sizes follow MuJoCo: sphere
// {r}, capsule {r} between from/to, box half-sizes with the box z along zaxis.
struct Shape {
  enum Type { kSphere, kCapsule, kBox } type;
  Vec3 pos{}, from{}, to{}, half{}, zaxis{0, 0, 1};
  double radius = 0;
  Vec3 centre() const { return type == kCapsule ? scl(add(from, to), 0.5) : pos; }
};

Shape sphere(const Vec3& c, double r) {
  Shape s{Shape::kSphere};
  s.pos = c;
  s.radius = r;
  return s;
}
Shape capsule(const Vec3& a, const Vec3& b, double r) {
  Shape s{Shape::kCapsule};
  s.from = a;
  s.to = b;
  s.radius = r;
  return s;
}
// A box of cross-section 2w x 2w along the segment a-b.
Shape bone_box(const Vec3& a, const Vec3& b, double w) {
  Shape s{Shape::kBox};
  s.pos = scl(add(a, b), 0.5);
  s.zaxis = sub(b, a);
  s.half = {w, w, 0.5 * norm(s.zaxis)};
  return s;
}

// Link shapes of Table 1 (sphere / capsule / box per link), sized from the
// bones. Radii are those of the neutral body, scaled with stature; ends of
// limb capsules are pulled in so neighbouring links meet instead of overlap.
Shape link_shape(int j, const Skeleton& sk, double s) {
  auto rel = [&](int k) { return sub(sk.joints[k], sk.joints[j]); };
  auto along = [&](int k, double t) { return scl(rel(k), t); };
  switch (j) {
    case kPelvis:
      return capsule(add(rel(kLeftHip), {0, 0.05 * s, 0}), add(rel(kRightHip), {0, 0.05 * s, 0}), 0.07 * s);
    case kSpine1: return sphere(along(kSpine2, 0.5), 0.08 * s);
    case kSpine2: return sphere(along(kSpine3, 0.5), 0.085 * s);
    case kSpine3: return sphere(along(kNeck, 0.45), 0.11 * s);
    case kNeck: return capsule({0, 0, 0}, rel(kHead), 0.04 * s);
    case kHead: return capsule({0, 0.06 * s, 0.015 * s}, {0, 0.12 * s, 0.015 * s}, 0.09 * s);
    case kLeftCollar: return capsule({0, 0, 0}, along(kLeftShoulder, 0.8), 0.04 * s);
    case kRightCollar: return capsule({0, 0, 0}, along(kRightShoulder, 0.8), 0.04 * s);
    case kLeftShoulder: return bone_box(along(kLeftElbow, 0.05), along(kLeftElbow, 0.95), 0.045 * s);
    case kRightShoulder: return bone_box(along(kRightElbow, 0.05), along(kRightElbow, 0.95), 0.045 * s);
    case kLeftElbow: return bone_box(along(kLeftWrist, 0.05), along(kLeftWrist, 0.95), 0.04 * s);
    case kRightElbow: return bone_box(along(kRightWrist, 0.05), along(kRightWrist, 0.95), 0.04 * s);
    case kLeftWrist: return sphere(along(kLeftHand, 0.5), 0.045 * s);
    case kRightWrist: return sphere(along(kRightHand, 0.5), 0.045 * s);
    case kLeftHip: return capsule(along(kLeftKnee, 0.1), along(kLeftKnee, 0.9), 0.065 * s);
    case kRightHip: return capsule(along(kRightKnee, 0.1), along(kRightKnee, 0.9), 0.065 * s);
    case kLeftKnee: return capsule(along(kLeftAnkle, 0.05), along(kLeftAnkle, 0.85), 0.05 * s);
    case kRightKnee: return capsule(along(kRightAnkle, 0.05), along(kRightAnkle, 0.85), 0.05 * s);
    case kLeftAnkle:
    case kRightAnkle: {
      // Flat-soled box from heel to toe, axis-aligned in the T-pose frame so
      // both feet stand flat on the ground in the rest pose.
      const Vec3 toe = rel(j == kLeftAnkle ? kLeftFoot : kRightFoot);
      const double y0 = toe[1] - 0.025 * s, y1 = 0.01 * s;
      const double z0 = -0.06 * s, z1 = toe[2] + 0.045 * s;
      Shape b{Shape::kBox};
      b.pos = {0.5 * toe[0], 0.5 * (y0 + y1), 0.5 * (z0 + z1)};
      b.half = {0.045 * s, 0.5 * (y1 - y0), 0.5 * (z1 - z0)};
      b.zaxis = {0, 0, 1};
      return b;
    }
    default: return sphere({0, 0, 0}, 0.01);  // not reached: feet/hands are not bodies
  }
}

// Lowest point of a shape in the body frame (y), for putting the feet on z = 0.
double lowest_y(const Shape& sh) {
  switch (sh.type) {
    case Shape::kSphere: return sh.pos[1] - sh.radius;
    case Shape::kCapsule: return std::fmin(sh.from[1], sh.to[1]) - sh.radius;
    case Shape::kBox: return sh.pos[1] - sh.half[1];  // feet boxes are axis-aligned
  }
  return 0;
}

std::string shape_xml(const Shape& sh) {
  switch (sh.type) {
    case Shape::kSphere: return "<geom type=\"sphere\" size=\"" + num(sh.radius) + "\" pos=\"" + vec(sh.pos) + "\"/>";
    case Shape::kCapsule:
      return "<geom type=\"capsule\" size=\"" + num(sh.radius) + "\" fromto=\"" + vec(sh.from) + " " + vec(sh.to) +
             "\"/>";
    case Shape::kBox:
      return "<geom type=\"box\" size=\"" + vec(sh.half) + "\" pos=\"" + vec(sh.pos) + "\" zaxis=\"" +
             vec(sh.zaxis) + "\"/>";
  }
  return "";
}

double stature(const Skeleton& sk) {
  return sk.joints[kHead][1] - std::fmin(sk.joints[kLeftFoot][1], sk.joints[kLeftAnkle][1]);
}

struct BuildInput {
  const Skeleton& sk;
  const CharacterOptions& opt;
  double scale;
  double pelvis_mass;
  const std::vector<std::pair<int, int>>& excludes;  // SMPL body pairs
};

void body_xml(const BuildInput& in, int j, int depth, std::string* out) {
  const std::string pad(2 * depth, ' ');
  const Vec3 pos = j == kPelvis ? Vec3{0, 0, 0} : sub(in.sk.joints[j], in.sk.joints[kSmplParents[j]]);
  const Shape sh = link_shape(j, in.sk, in.scale);
  const LinkSpec* link = link_of(j);
  *out += pad + "<body name=\"" + kSmplNames[j] + "\"";
  if (j == kPelvis) {
    // placed by the caller via the root_pos / root_quat tokens
    *out += " pos=\"@ROOT_POS@\" quat=\"0.70710678118654757 0.70710678118654746 0 0\">\n";
    *out += pad + "  <freejoint name=\"root\"/>\n";
  } else {
    *out += " pos=\"" + vec(pos) + "\">\n";
    if (link->kp > 0) {
      const double kd = link->kd * in.opt.gain_scale;
      const double h = step_seconds(in.opt);
      const bool in_mass = in.opt.implicit_damping && in.opt.damping_in_mass;
      *out += pad + "  <joint name=\"" + kSmplNames[j] + "\" type=\"ball\" armature=\"" +
              num(kJointArmature + (in_mass ? h * kd : 0.0)) + "\"";
      if (mujoco_damps_joints(in.opt)) *out += " damping=\"" + num(kd) + "\"";
      *out += "/>\n";
    }
  }
  const double mass = j == kPelvis ? in.pelvis_mass : link->mass;
  *out += pad + "  <inertial pos=\"" + vec(sh.centre()) + "\" mass=\"" + num(mass) + "\" diaginertia=\"" +
          num(kLinkInertia) + " " + num(kLinkInertia) + " " + num(kLinkInertia) + "\"/>\n";
  std::string geom = shape_xml(sh);
  // contype 0: no contact with another geom of contype 0 (the body's), still
  // with the world's (contype 1 against our conaffinity 1)
  if (!in.opt.self_contacts) geom.insert(std::string("<geom ").size(), "contype=\"0\" ");
  *out += pad + "  " + geom + "\n";
  for (int c = 0; c < kSmplJoints; c++) {
    if (kSmplParents[c] != j) continue;
    if (is_body(c)) {
      body_xml(in, c, depth + 1, out);
    } else {
      *out += pad + "  <site name=\"" + std::string(kSmplNames[c]) + "\" pos=\"" + vec(sub(in.sk.joints[c], in.sk.joints[j])) +
              "\" size=\"0.01\"/>\n";
    }
  }
  *out += pad + "</body>\n";
}

std::string make_mjcf(const BuildInput& in, double root_height) {
  const CharacterOptions& o = in.opt;
  const bool rolling = o.rolling_friction > 0;
  std::string x;
  x += "<mujoco model=\"mocon-character\">\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  // PGS, as PyBullet's sequential-impulse solver is, with Table 2's 10
  // iterations: 1.65-1.95x the sampler's throughput of Newton, tracking within the
  // spread between seeds (docs/character.md).
  // the tolerance is written only when it is not MuJoCo's default, so the
  // default character's MJCF (and the run keys made from it) stay as they were
  const CharacterOptions defaults;
  const std::string tolerance =
      o.solver_tolerance == defaults.solver_tolerance ? "" : " tolerance=\"" + num(o.solver_tolerance) + "\"";
  x += "  <option timestep=\"" + num(step_seconds(o)) + "\" gravity=\"0 0 -9.81\" iterations=\"" +
       std::to_string(o.solver_iterations) + "\"" + tolerance + " solver=\"PGS\" integrator=\"Euler\"/>\n";
  x += "  <default><geom condim=\"" + std::string(rolling ? "6" : "3") + "\" friction=\"" + num(o.friction) +
       " 0.005 " + num(rolling ? o.rolling_friction : 0.0001) + "\" solref=\"0.005 1\" solimp=\"0.95 0.99 0.001\" rgba=\"0.8 0.6 0.4 1\"/></default>\n";
  if (o.scene) x += scene_assets_xml(*o.scene);
  x += "  <worldbody>\n";
  x += o.scene ? scene_geoms_xml(*o.scene) : "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" rgba=\"0.9 0.9 0.9 1\"/>\n";
  std::string bodies;
  body_xml(in, kPelvis, 2, &bodies);
  const std::string token = "@ROOT_POS@";
  bodies.replace(bodies.find(token), token.size(), "0 0 " + num(root_height));
  x += bodies;
  x += "  </worldbody>\n";
  if (!in.excludes.empty()) {
    x += "  <contact>\n";
    for (const auto& [a, b] : in.excludes) {
      x += std::string("    <exclude body1=\"") + kSmplNames[a] + "\" body2=\"" + kSmplNames[b] + "\"/>\n";
    }
    x += "  </contact>\n";
  }
  x += "</mujoco>\n";
  return x;
}

mjModel* compile(const std::string& xml, std::string* error) {
  mjModel* m = compile_mjcf(xml, error);
  if (!m) *error = "character MJCF did not compile: " + *error;
  return m;
}

// Body pairs (as SMPL indices) whose shapes touch or nearly touch in the rest
// pose: MuJoCo already skips parent-child pairs, these are the rest (siblings,
// grandparents) that would otherwise fight from the first step. Measured with
// MuJoCo's own collision detection, 1 cm of margin.
std::vector<std::pair<int, int>> rest_overlaps(mjModel* m) {
  std::vector<std::pair<int, int>> pairs;
  mjData* d = mj_makeData(m);
  for (int g = 0; g < m->ngeom; g++) m->geom_margin[g] = 0.01;
  mj_forward(m, d);
  std::set<std::pair<int, int>> seen;
  for (int c = 0; c < d->ncon; c++) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
    if (b1 == 0 || b2 == 0) continue;  // the floor
    const char* n1 = mj_id2name(m, mjOBJ_BODY, b1);
    const char* n2 = mj_id2name(m, mjOBJ_BODY, b2);
    int s1 = -1, s2 = -1;
    for (int j = 0; j < kSmplJoints; j++) {
      if (std::string(kSmplNames[j]) == n1) s1 = j;
      if (std::string(kSmplNames[j]) == n2) s2 = j;
    }
    auto key = std::minmax(s1, s2);
    if (seen.insert(key).second) pairs.push_back(key);
  }
  mj_deleteData(d);
  return pairs;
}

void json_vec(std::string* o, const double* v, int n) {
  *o += "[";
  for (int i = 0; i < n; i++) *o += (i ? "," : "") + num(v[i]);
  *o += "]";
}

// The viewer's description, read from the compiled model (so it is exactly
// what MuJoCo simulates): bodies with parent and local pose, geoms in their
// body's frame, the movable joints in target-pose order, sites.
std::string make_json(const Character& ch) {
  const mjModel* m = ch.model;
  static const char* kGeomType[] = {"plane", "hfield", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"};
  double total = 0;
  for (int b = 1; b < m->nbody; b++) total += m->body_mass[b];
  std::string o = "{\"version\":1,\"frame\":\"body frames are the SMPL T-pose frame; world z-up\",";
  o += "\"total_mass\":" + num(total) + ",\"nq\":" + std::to_string(m->nq) + ",\"nv\":" + std::to_string(m->nv) + ",";
  o += "\"timestep\":" + num(m->opt.timestep) + ",\"substeps\":" + std::to_string(ch.options.substeps) + ",";
  o += "\"bodies\":[";
  for (int b = 0; b < m->nbody; b++) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    int smpl = -1;
    for (int j = 0; j < kSmplJoints && b > 0; j++) {
      if (std::string(kSmplNames[j]) == name) smpl = j;
    }
    o += std::string(b ? "," : "") + "{\"name\":\"" + (name ? name : "") + "\",\"parent\":" +
         std::to_string(b ? m->body_parentid[b] : -1) + ",\"smpl\":" + std::to_string(smpl) +
         ",\"mass\":" + num(m->body_mass[b]) + ",\"pos\":";
    json_vec(&o, m->body_pos + 3 * b, 3);
    o += ",\"quat\":";
    json_vec(&o, m->body_quat + 4 * b, 4);
    o += "}";
  }
  o += "],\"geoms\":[";
  for (int g = 0; g < m->ngeom; g++) {
    o += std::string(g ? "," : "") + "{\"body\":" + std::to_string(m->geom_bodyid[g]) + ",\"type\":\"" +
         kGeomType[m->geom_type[g]] + "\",\"size\":";
    json_vec(&o, m->geom_size + 3 * g, 3);
    o += ",\"pos\":";
    json_vec(&o, m->geom_pos + 3 * g, 3);
    o += ",\"quat\":";
    json_vec(&o, m->geom_quat + 4 * g, 4);
    o += "}";
  }
  o += "],\"joints\":[";
  for (int i = 0; i < kMovableJoints; i++) {
    const PdJoint& p = ch.pd[i];
    o += std::string(i ? "," : "") + "{\"name\":\"" + kSmplNames[p.smpl] + "\",\"smpl\":" + std::to_string(p.smpl) +
         ",\"qposadr\":" + std::to_string(p.qposadr) + ",\"dofadr\":" + std::to_string(p.dofadr) +
         ",\"kp\":" + num(p.kp) + ",\"kd\":" + num(p.kd) + ",\"force_limit\":" + num(p.force_limit) + ",\"lower\":";
    json_vec(&o, p.lower, 3);
    o += ",\"upper\":";
    json_vec(&o, p.upper, 3);
    o += "}";
  }
  o += "],\"sites\":[";
  for (int s = 0; s < m->nsite; s++) {
    o += std::string(s ? "," : "") + "{\"name\":\"" + mj_id2name(m, mjOBJ_SITE, s) + "\",\"body\":" +
         std::to_string(m->site_bodyid[s]) + ",\"pos\":";
    json_vec(&o, m->site_pos + 3 * s, 3);
    o += "}";
  }
  o += "]}";
  return o;
}

}  // namespace

std::unique_ptr<Character> build_character(const Skeleton& skeleton, const CharacterOptions& options,
                                           std::string* error) {
  if (std::string why = validate_skeleton(skeleton); !why.empty()) {
    *error = "skeleton: " + why;
    return nullptr;
  }
  if (!(options.total_mass > 0) || !(options.friction >= 0) || !(options.rolling_friction >= 0) ||
      options.substeps < 1 || options.substeps > 16 || !(options.gain_scale > 0 && options.gain_scale <= 10) ||
      !(options.force_scale > 0 && options.force_scale <= 10) || options.solver_iterations < 1 || options.solver_iterations > 1000 || !(options.solver_tolerance >= 0)) {
    *error = "character options: total_mass > 0, friction >= 0, rolling_friction >= 0, substeps 1..16, "
             "gain_scale in (0, 10], force_scale in (0, 10], solver_iterations 1..1000, solver_tolerance >= 0 expected";
    return nullptr;
  }
  auto ch = std::make_unique<Character>();
  ch->rest = symmetrise(skeleton);
  ch->options = options;
  const Skeleton& sk = ch->rest;

  double links_mass = 0;
  for (const LinkSpec& l : kLinks) links_mass += l.mass;
  if (options.total_mass <= links_mass) {
    *error = "character options: total_mass must exceed the links' " + num(links_mass) + " kg";
    return nullptr;
  }
  const double scale = stature(sk) / stature(symmetrise(neutral_skeleton()));
  if (!(scale > 0.2 && scale < 5)) {
    *error = "skeleton: head joint must be above the feet (stature " + num(stature(sk)) + " m)";
    return nullptr;
  }

  // Feet on the ground: the pelvis goes as high above z = 0 as the soles are
  // below it (body y is world z for the T-pose root orientation).
  double sole = 0;
  for (int j : {kLeftAnkle, kRightAnkle}) {
    sole = std::fmin(sole, sk.joints[j][1] - sk.joints[kPelvis][1] + lowest_y(link_shape(j, sk, scale)));
  }

  std::vector<std::pair<int, int>> excludes;
  BuildInput in{sk, options, scale, options.total_mass - links_mass, excludes};
  mjModel* probe = compile(make_mjcf(in, -sole), error);
  if (!probe) return nullptr;
  excludes = rest_overlaps(probe);
  mj_deleteModel(probe);

  ch->mjcf = make_mjcf(in, -sole);
  ch->model = compile(ch->mjcf, error);
  if (!ch->model) return nullptr;
  if (options.scene) scene_fill_model(*options.scene, ch->model);

  for (int i = 0; i < kMovableJoints; i++) {
    const LinkSpec* l = link_of(kMovableSmpl[i]);
    const int jnt = mj_name2id(ch->model, mjOBJ_JOINT, kSmplNames[l->smpl]);
    PdJoint& p = ch->pd[i];
    const double g = options.gain_scale;
    p = PdJoint{l->smpl, ch->model->jnt_qposadr[jnt], ch->model->jnt_dofadr[jnt], l->kp * g, l->kd * g, l->limit * options.force_scale, {}, {}};
    for (int k = 0; k < 3; k++) {
      p.lower[k] = l->bounds[2 * k];
      p.upper[k] = l->bounds[2 * k + 1];
    }
  }
  ch->json = make_json(*ch);
  return ch;
}

}  // namespace mocon
