// The stand-in rig generator (see standin_rig.h). Every number below is a design choice of
// this file (rough adult proportions), not data from any body model.
#include "converter/rig/standin_rig.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/smplx_layout.h"

namespace t2mx::converter {
namespace {

constexpr int kJoints = motion::kNumJoints;
constexpr double kPi = 3.14159265358979323846;

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Vec3 operator*(double s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 normalized(Vec3 a) {
  return (1.0 / std::sqrt(dot(a, a))) * a;
}

// Rest joints of the left side and the centre line; the right side mirrors x.
Vec3 left_or_centre_joint(int j) {
  switch (j) {
    case 0:
      return {0, 0.93, 0};  // pelvis
    case 1:
      return {0.085, 0.86, 0};  // left_hip
    case 3:
      return {0, 1.04, -0.01};  // spine1
    case 4:
      return {0.095, 0.49, 0.01};  // left_knee
    case 6:
      return {0, 1.17, -0.005};  // spine2
    case 7:
      return {0.10, 0.08, -0.03};  // left_ankle
    case 9:
      return {0, 1.25, 0};  // spine3
    case 10:
      return {0.11, 0.025, 0.09};  // left_foot
    case 12:
      return {0, 1.47, -0.02};  // neck
    case 13:
      return {0.07, 1.40, -0.01};  // left_collar
    case 15:
      return {0, 1.58, 0.01};  // head
    case 16:
      return {0.18, 1.41, -0.02};  // left_shoulder
    case 18:
      return {0.44, 1.41, -0.03};  // left_elbow
    case 20:
      return {0.69, 1.41, -0.02};  // left_wrist
    case 22:
      return {0, 1.565, 0.03};  // jaw
    case 23:
      return {0.032, 1.645, 0.092};  // left_eye
    case 25:
      return {0.785, 1.41, 0.02};  // left_index1..3
    case 26:
      return {0.820, 1.41, 0.02};
    case 27:
      return {0.845, 1.41, 0.02};
    case 28:
      return {0.790, 1.41, 0.0};  // left_middle1..3
    case 29:
      return {0.830, 1.41, 0.0};
    case 30:
      return {0.858, 1.41, 0.0};
    case 31:
      return {0.770, 1.405, -0.04};  // left_pinky1..3
    case 32:
      return {0.795, 1.405, -0.04};
    case 33:
      return {0.813, 1.405, -0.04};
    case 34:
      return {0.780, 1.408, -0.02};  // left_ring1..3
    case 35:
      return {0.815, 1.408, -0.02};
    case 36:
      return {0.840, 1.408, -0.02};
    case 37:
      return {0.720, 1.395, 0.03};  // left_thumb1..3
    case 38:
      return {0.745, 1.390, 0.055};
    case 39:
      return {0.770, 1.385, 0.072};
    default:
      return {};
  }
}

// The left-side joint a right-side joint mirrors, or -1 for centre and left joints.
int mirrored_from(int j) {
  static const int kRightSide[] = {2, 5, 8, 11, 14, 17, 19, 21, 24};
  for (int right : kRightSide) {
    if (j == right) return j - 1;
  }
  if (j >= motion::kRightHandFirstJoint) return j - motion::kJointsPerHand;
  return -1;
}

Vec3 rest_joint(int j) {
  const int left = mirrored_from(j);
  if (left < 0) return left_or_centre_joint(j);
  const Vec3 p = left_or_centre_joint(left);
  return {-p.x, p.y, p.z};
}

// A rounded capsule from `a` (at joint `owner`) to `b`, elliptical in cross-section: radius
// `side` and `up` across the bone, scaled linearly from `scale_a` at a to `scale_b` at b, end
// caps `cap_a` / `cap_b` long. `child` is the joint the far end blends into (-1: none).
struct Part {
  int owner;
  int child;
  Vec3 a, b;
  double side, up, scale_a, scale_b, cap_a, cap_b;
  int around, rings, cap_rings;
};

// What the generator remembers per vertex for weights and blend shapes.
struct VertexInfo {
  int part;
  double t;     // position along the bone: <0 in cap a, 0..1 along it, >1 in cap b
  Vec3 radial;  // offset from the bone axis
};

struct MeshBuilder {
  std::vector<Vec3> positions;
  std::vector<VertexInfo> info;
  std::vector<std::uint32_t> faces;

  std::uint32_t add(Vec3 p, int part, double t, Vec3 radial) {
    positions.push_back(p);
    info.push_back({part, t, radial});
    return static_cast<std::uint32_t>(positions.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    faces.insert(faces.end(), {a, b, c});
  }
};

// Builds one part; returns the index of the ring at t = 0 (the ring the joint regressor averages).
std::uint32_t add_capsule(MeshBuilder& mesh, int part_index, const Part& part) {
  const Vec3 axis = part.b - part.a;
  const Vec3 d = normalized(axis);
  const Vec3 reference = std::fabs(d.y) > 0.9 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  const Vec3 u2 = normalized(reference - dot(reference, d) * d);
  const Vec3 u1 = cross(u2, d);
  struct Ring {
    Vec3 centre;
    double scale;
    double t;
  };
  std::vector<Ring> rings;
  for (int k = part.cap_rings; k >= 1; --k) {
    const double phi = 0.5 * kPi * k / (part.cap_rings + 1);
    rings.push_back({part.a - (part.cap_a * std::sin(phi)) * d, part.scale_a * std::cos(phi),
                     -std::sin(phi) * part.cap_a / std::sqrt(dot(axis, axis))});
  }
  const std::size_t first_cylinder_ring = rings.size();
  for (int i = 0; i < part.rings; ++i) {
    const double t = static_cast<double>(i) / (part.rings - 1);
    rings.push_back({part.a + t * axis, part.scale_a + t * (part.scale_b - part.scale_a), t});
  }
  for (int k = 1; k <= part.cap_rings; ++k) {
    const double phi = 0.5 * kPi * k / (part.cap_rings + 1);
    rings.push_back({part.b + (part.cap_b * std::sin(phi)) * d, part.scale_b * std::cos(phi),
                     1.0 + std::sin(phi) * part.cap_b / std::sqrt(dot(axis, axis))});
  }
  const double length = std::sqrt(dot(axis, axis));
  const std::uint32_t pole_a =
      mesh.add(part.a - part.cap_a * d, part_index, -part.cap_a / length, Vec3{});
  std::vector<std::uint32_t> ring_start;
  for (const Ring& ring : rings) {
    ring_start.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
    for (int k = 0; k < part.around; ++k) {
      const double theta = 2.0 * kPi * k / part.around;
      const Vec3 radial = (ring.scale * part.side * std::cos(theta)) * u1 +
                          (ring.scale * part.up * std::sin(theta)) * u2;
      mesh.add(ring.centre + radial, part_index, ring.t, radial);
    }
  }
  const std::uint32_t pole_b =
      mesh.add(part.b + part.cap_b * d, part_index, 1.0 + part.cap_b / length, Vec3{});
  const auto n = static_cast<std::uint32_t>(part.around);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t next = (k + 1) % n;
    mesh.triangle(pole_a, ring_start.front() + next, ring_start.front() + k);
    for (std::size_t r = 0; r + 1 < ring_start.size(); ++r) {
      const std::uint32_t p00 = ring_start[r] + k, p01 = ring_start[r] + next;
      const std::uint32_t p10 = ring_start[r + 1] + k, p11 = ring_start[r + 1] + next;
      mesh.triangle(p00, p01, p11);
      mesh.triangle(p00, p11, p10);
    }
    mesh.triangle(ring_start.back() + k, ring_start.back() + next, pole_b);
  }
  return ring_start[first_cylinder_ring];
}

// A UV sphere (for the eyes); returns the index of its first vertex.
std::uint32_t add_sphere(MeshBuilder& mesh, int part_index, Vec3 centre, double radius, int around,
                         int rings, std::uint32_t* count) {
  const std::uint32_t first = mesh.add(centre + Vec3{0, -radius, 0}, part_index, 0, {});
  std::vector<std::uint32_t> ring_start;
  for (int r = 1; r <= rings; ++r) {
    const double phi = -0.5 * kPi + kPi * r / (rings + 1);
    ring_start.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
    for (int k = 0; k < around; ++k) {
      const double theta = 2.0 * kPi * k / around;
      // Rings around +Y: theta = 0 at +Z, pi / 2 at +X.
      const Vec3 offset{radius * std::cos(phi) * std::sin(theta), radius * std::sin(phi),
                        radius * std::cos(phi) * std::cos(theta)};
      mesh.add(centre + offset, part_index, 0, offset);
    }
  }
  const std::uint32_t last = mesh.add(centre + Vec3{0, radius, 0}, part_index, 0, {});
  const auto n = static_cast<std::uint32_t>(around);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t next = (k + 1) % n;
    mesh.triangle(first, ring_start.front() + next, ring_start.front() + k);
    for (std::size_t r = 0; r + 1 < ring_start.size(); ++r) {
      const std::uint32_t p00 = ring_start[r] + k, p01 = ring_start[r] + next;
      const std::uint32_t p10 = ring_start[r + 1] + k, p11 = ring_start[r + 1] + next;
      mesh.triangle(p00, p01, p11);
      mesh.triangle(p00, p11, p10);
    }
    mesh.triangle(ring_start.back() + k, ring_start.back() + next, last);
  }
  *count = static_cast<std::uint32_t>(mesh.positions.size()) - first;
  return first;
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double gaussian(Vec3 p, Vec3 centre, double sigma) {
  const Vec3 d = p - centre;
  const double g = std::exp(-dot(d, d) / (2.0 * sigma * sigma));
  return g < 1e-3 ? 0.0 : g;  // cut the tail: an expression moves only the face
}

std::vector<Part> standin_parts() {
  std::vector<Part> parts;
  auto bone = [&](int owner, int child, Vec3 b, double side, double up, double scale_b,
                  double cap_a, double cap_b, int around, int rings, int cap_rings) {
    parts.push_back({owner, child, rest_joint(owner), b, side, up, 1.0, scale_b, cap_a, cap_b,
                     around, rings, cap_rings});
  };
  auto to_joint = [&](int owner, int child, double side, double up, double scale_b, double cap,
                      int around, int rings) {
    bone(owner, child, rest_joint(child), side, up, scale_b, cap, cap, around, rings, 3);
  };
  // Torso, neck, head and jaw.
  to_joint(0, 3, 0.15, 0.105, 1.0, 0.08, 16, 5);
  to_joint(3, 6, 0.14, 0.10, 1.05, 0.03, 16, 4);
  to_joint(6, 9, 0.15, 0.105, 1.07, 0.03, 16, 4);
  to_joint(9, 12, 0.16, 0.11, 0.55, 0.05, 16, 5);
  to_joint(12, 15, 0.05, 0.05, 1.0, 0.02, 12, 4);
  bone(15, -1, Vec3{0, 1.68, 0.01}, 0.08, 0.09, 1.0, 0.09, 0.09, 24, 7, 6);
  bone(22, -1, Vec3{0, 1.53, 0.08}, 0.028, 0.022, 0.9, 0.01, 0.022, 10, 4, 3);
  for (int side = 0; side < 2; ++side) {
    const int o = side;  // left joints, then right joints (+1)
    // Legs and feet.
    to_joint(1 + o, 4 + o, 0.075, 0.075, 0.7, 0.06, 12, 6);
    to_joint(4 + o, 7 + o, 0.052, 0.052, 0.7, 0.03, 12, 6);
    to_joint(7 + o, 10 + o, 0.042, 0.032, 0.95, 0.03, 12, 4);
    bone(10 + o, -1, rest_joint(10 + o) + Vec3{0, -0.005, 0.06}, 0.04, 0.02, 0.8, 0.02, 0.025, 12,
         3, 3);
    // Collar, arm, forearm, palm.
    to_joint(13 + o, 16 + o, 0.05, 0.045, 1.0, 0.03, 12, 4);
    to_joint(16 + o, 18 + o, 0.048, 0.048, 0.82, 0.04, 12, 6);
    to_joint(18 + o, 20 + o, 0.04, 0.038, 0.78, 0.03, 12, 6);
    const double sign = side == 0 ? 1.0 : -1.0;
    bone(20 + o, -1, rest_joint(20 + o) + Vec3{sign * 0.085, 0, -0.005}, 0.045, 0.016, 1.0, 0.015,
         0.012, 12, 4, 2);
  }
  // Fingers: three segments each, the last ending at the fingertip.
  for (int hand = 0; hand < 2; ++hand) {
    const int first = hand == 0 ? motion::kLeftHandFirstJoint : motion::kRightHandFirstJoint;
    for (int finger = 0; finger < 5; ++finger) {
      const bool thumb = finger == 4;
      const double radius = thumb ? 0.0105 : (finger == 2 ? 0.0078 : 0.0088);
      for (int segment = 0; segment < 3; ++segment) {
        const int joint = first + finger * 3 + segment;
        if (segment < 2) {
          bone(joint, joint + 1, rest_joint(joint + 1), radius, radius * 0.9, 0.92, 0.006, 0.006, 6,
               3, 2);
        } else {
          const Vec3 direction = normalized(rest_joint(joint) - rest_joint(joint - 1));
          const double tip = thumb ? 0.024 : (finger == 2 ? 0.018 : 0.022);
          bone(joint, -1, rest_joint(joint) + tip * direction, radius * 0.9, radius * 0.8, 0.85,
               0.006, 0.007, 6, 3, 2);
        }
      }
    }
  }
  return parts;
}

}  // namespace

rig::RigSource make_standin_rig() {
  const std::vector<Part> parts = standin_parts();
  MeshBuilder mesh;
  // Regressor ring of each joint: first vertex and vertex count.
  std::vector<std::uint32_t> regressor_first(kJoints, 0), regressor_count(kJoints, 0);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    regressor_first[parts[p].owner] = add_capsule(mesh, static_cast<int>(p), parts[p]);
    regressor_count[parts[p].owner] = static_cast<std::uint32_t>(parts[p].around);
  }
  const int eye_part = static_cast<int>(parts.size());
  std::uint32_t eye_first[2], eye_count[2];
  for (int e = 0; e < 2; ++e) {
    const int joint = motion::kLeftEyeJoint + e;
    eye_first[e] = add_sphere(mesh, eye_part + e, rest_joint(joint), 0.013, 10, 5, &eye_count[e]);
    regressor_first[joint] = eye_first[e];
    regressor_count[joint] = eye_count[e];
  }
  const auto num_vertices = static_cast<std::uint32_t>(mesh.positions.size());

  rig::RigSource source;
  source.name = "t2mx_standin";
  source.provenance =
      "generated by converter/rig/standin_rig.cc (t2mx-convert standin-rig); no licensed data, "
      "free to redistribute with t2mx";
  source.num_vertices = num_vertices;
  for (const Vec3& p : mesh.positions) {
    source.template_vertices.insert(
        source.template_vertices.end(),
        {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  }
  source.joint_names.assign(motion::kSmplxJointNames, motion::kSmplxJointNames + kJoints);
  source.faces = mesh.faces;

  // Joint regressor: the mean of the joint's ring (its centre, by symmetry).
  std::vector<float> regressor(static_cast<std::size_t>(kJoints) * num_vertices, 0.0f);
  for (int j = 0; j < kJoints; ++j) {
    for (std::uint32_t i = 0; i < regressor_count[j]; ++i) {
      regressor[j * num_vertices + regressor_first[j] + i] = 1.0f / regressor_count[j];
    }
  }
  source.joint_regressor = rig::sparse_rows_from_dense(regressor.data(), kJoints, num_vertices);

  // Skin weights: the owner, blended half-and-half with the parent at the joint and with the
  // child at the far end, smoothly over the last quarter of the bone.
  std::vector<float> weights(static_cast<std::size_t>(num_vertices) * kJoints, 0.0f);
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    const VertexInfo& info = mesh.info[v];
    float* row = &weights[static_cast<std::size_t>(v) * kJoints];
    if (info.part >= eye_part) {
      row[motion::kLeftEyeJoint + (info.part - eye_part)] = 1.0f;
      continue;
    }
    const Part& part = parts[info.part];
    const int parent = motion::kSmplxParents[part.owner];
    const double to_parent = parent < 0 ? 0.0 : 0.5 * (1.0 - smoothstep(0.0, 0.25, info.t));
    const double to_child = part.child < 0 ? 0.0 : 0.5 * smoothstep(0.75, 1.0, info.t);
    if (parent >= 0) row[parent] += static_cast<float>(to_parent);
    if (part.child >= 0) row[part.child] += static_cast<float>(to_child);
    row[part.owner] += static_cast<float>(1.0 - to_parent - to_child);
  }
  source.skin_weights = rig::sparse_rows_from_dense(weights.data(), num_vertices, kJoints);

  // Shape blend shapes (metres per unit beta), dense (V, 3, 3) as SMPL-X stores shapedirs.
  constexpr int kShape = 3;
  std::vector<float> shapedirs(static_cast<std::size_t>(num_vertices) * 3 * kShape, 0.0f);
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    const Vec3 p = mesh.positions[v];
    const VertexInfo& info = mesh.info[v];
    float* d = &shapedirs[static_cast<std::size_t>(v) * 3 * kShape];
    // height: 8 % taller per unit, feet stay on the floor.
    d[1 * kShape + 0] = static_cast<float>(0.08 * p.y);
    // girth: 15 % wider bones per unit (eyes keep their size).
    if (info.part < eye_part) {
      d[0 * kShape + 1] = static_cast<float>(0.15 * info.radial.x);
      d[1 * kShape + 1] = static_cast<float>(0.15 * info.radial.y);
      d[2 * kShape + 1] = static_cast<float>(0.15 * info.radial.z);
    }
    // shoulder_width: arms and hands move 3 cm outwards per unit.
    const int owner = info.part < eye_part ? parts[info.part].owner : -1;
    const bool arm = owner >= 16 && owner != 22 && owner != 23 && owner != 24;
    const bool collar_far = (owner == 13 || owner == 14) && info.t > 0.0;
    if (arm || collar_far) {
      const double amount = arm ? 1.0 : std::clamp(info.t, 0.0, 1.0);
      d[0 * kShape + 2] = static_cast<float>((p.x > 0 ? 0.03 : -0.03) * amount);
    }
  }
  source.shape = rig::blend_shapes_from_smplx(shapedirs.data(), num_vertices, kShape, 0, kShape);
  source.shape.component_names = {"height", "girth", "shoulder_width"};

  // Expression blend shapes on the face, the jaw and the eyes.
  constexpr int kExpression = 5;
  const Vec3 mouth_corner[2] = {{0.028, 1.565, 0.094}, {-0.028, 1.565, 0.094}};
  const Vec3 brow[2] = {{0.033, 1.668, 0.094}, {-0.033, 1.668, 0.094}};
  std::vector<float> expressiondirs(static_cast<std::size_t>(num_vertices) * 3 * kExpression, 0.0f);
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    const Vec3 p = mesh.positions[v];
    const VertexInfo& info = mesh.info[v];
    float* d = &expressiondirs[static_cast<std::size_t>(v) * 3 * kExpression];
    auto add = [&](int component, Vec3 delta) {
      d[0 * kExpression + component] += static_cast<float>(delta.x);
      d[1 * kExpression + component] += static_cast<float>(delta.y);
      d[2 * kExpression + component] += static_cast<float>(delta.z);
    };
    if (info.part >= eye_part) {
      // eyes_closed: squash the eye vertically onto its centre line.
      const Vec3 centre = rest_joint(motion::kLeftEyeJoint + (info.part - eye_part));
      add(4, Vec3{0, -0.85 * (p.y - centre.y), 0});
      continue;
    }
    const int owner = parts[info.part].owner;
    if (owner == 22) {
      add(2, Vec3{0, -0.015, -0.004});  // jaw_open: the chin drops
      continue;
    }
    if (owner != 15 || p.z < 0.03) continue;  // the rest only moves the front of the head
    for (int s = 0; s < 2; ++s) {
      const double corner = gaussian(p, mouth_corner[s], 0.012);
      const double outwards = s == 0 ? 1.0 : -1.0;
      add(0, corner * Vec3{0.004 * outwards, 0.01, -0.003});       // smile: corners up and back
      add(1, corner * Vec3{0.0, -0.009, 0.0});                     // frown: corners down
      add(3, gaussian(p, brow[s], 0.016) * Vec3{0, 0.01, 0.002});  // brows_up
    }
    if (p.y < 1.56) add(2, smoothstep(1.56, 1.50, p.y) * Vec3{0, -0.012, 0});  // lower face
  }
  source.expression = rig::blend_shapes_from_smplx(expressiondirs.data(), num_vertices, kExpression,
                                                   0, kExpression);
  source.expression.component_names = {"smile", "frown", "jaw_open", "brows_up", "eyes_closed"};
  return source;
}

}  // namespace t2mx::converter
