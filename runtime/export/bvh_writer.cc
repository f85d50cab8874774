// BVH writing: t2mx's layout (Z/X/Y rotation channels, root positions) from plain
// skeleton + animation inputs, and the text serialiser.
#include <cmath>
#include <cstdio>

#include "runtime/export/bvh.h"
#include "runtime/export/npy.h"

namespace t2mx::exporter {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

void append_number(std::string* out, double v, int decimals) {
  char buffer[64];
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.000000"
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  out->append(buffer);
}

void write_joint(const BvhMotion& m, int index, int depth, int decimals, std::string* out) {
  const BvhJoint& j = m.joints[static_cast<std::size_t>(index)];
  std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  *out += indent + (j.parent < 0 ? "ROOT " : "JOINT ") + j.name + "\n" + indent + "{\n";
  *out += indent + "  OFFSET";
  for (float v : j.offset) {
    *out += ' ';
    append_number(out, v, decimals);
  }
  *out += "\n" + indent + "  CHANNELS " + std::to_string(j.channels.size());
  for (BvhChannel c : j.channels) *out += std::string(" ") + bvh_channel_name(c);
  *out += "\n";
  for (std::size_t c = 0; c < m.joints.size(); ++c) {
    if (m.joints[c].parent == index) write_joint(m, static_cast<int>(c), depth + 1, decimals, out);
  }
  if (j.has_end_site) {
    *out += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET";
    for (float v : j.end_site) {
      *out += ' ';
      append_number(out, v, decimals);
    }
    *out += "\n" + indent + "  }\n";
  }
  *out += indent + "}\n";
}

}  // namespace

void matrix_to_euler_zxy_degrees(const float r[9], double* z, double* x, double* y) {
  // R = Rz(a) Rx(b) Ry(c): R21 = sin b, R01 = -sin a cos b, R11 = cos a cos b,
  // R20 = -cos b sin c, R22 = cos b cos c.
  double sb = r[7] > 1.0f ? 1.0 : r[7] < -1.0f ? -1.0 : r[7];
  double b = std::asin(sb);
  double a, c;
  if (std::fabs(sb) < 0.9999995) {
    a = std::atan2(-static_cast<double>(r[1]), static_cast<double>(r[4]));
    c = std::atan2(-static_cast<double>(r[6]), static_cast<double>(r[8]));
  } else {  // gimbal lock: only a + c (or a - c) is defined; put it all in a
    a = std::atan2(static_cast<double>(r[3]), static_cast<double>(r[0]));
    c = 0.0;
  }
  *z = a * kDegreesPerRadian;
  *x = b * kDegreesPerRadian;
  *y = c * kDegreesPerRadian;
}

Result<BvhMotion> make_bvh_motion(const ExportSkeleton& skeleton, const ExportAnimation& animation,
                                  const BvhWriteOptions& options) {
  T2MX_RETURN_IF_ERROR(validate_skeleton(skeleton));
  T2MX_RETURN_IF_ERROR(validate_animation(skeleton, animation));
  if (!(options.units_per_metre > 0.0f)) {
    return Status::error(StatusCode::kInvalidArgument, "BVH units_per_metre %g is not positive",
                         options.units_per_metre);
  }
  const float scale = options.units_per_metre;
  const std::size_t n = skeleton.names.size();
  BvhMotion m;
  m.frame_time = 1.0 / animation.fps;
  m.num_frames = animation.num_frames;
  std::vector<int> child_count(n, 0);
  for (std::size_t j = 1; j < n; ++j) ++child_count[static_cast<std::size_t>(skeleton.parents[j])];
  // BVH lists joints depth first and the channel values follow that order, so the
  // file's joint order (order[i] = skeleton joint) differs from the skeleton's.
  std::vector<int> order;
  std::vector<int> file_index(n, -1);
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    int j = stack.back();
    stack.pop_back();
    file_index[static_cast<std::size_t>(j)] = static_cast<int>(order.size());
    order.push_back(j);
    for (int c = static_cast<int>(n) - 1; c > 0; --c) {
      if (skeleton.parents[static_cast<std::size_t>(c)] == j) stack.push_back(c);
    }
  }
  for (int j : order) {
    const std::size_t sj = static_cast<std::size_t>(j);
    BvhJoint joint;
    joint.name = skeleton.names[sj];
    int parent = skeleton.parents[sj];
    joint.parent = parent < 0 ? -1 : file_index[static_cast<std::size_t>(parent)];
    const auto& rest = skeleton.rest_positions[sj];
    for (std::size_t k = 0; k < 3; ++k) {
      float parent_rest =
          parent < 0 ? 0.0f : skeleton.rest_positions[static_cast<std::size_t>(parent)][k];
      joint.offset[k] = (rest[k] - parent_rest) * scale;
    }
    if (parent < 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    joint.channels.insert(joint.channels.end(),
                          {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation});
    if (child_count[sj] == 0) {
      joint.has_end_site = true;
      float length =
          std::sqrt(joint.offset[0] * joint.offset[0] + joint.offset[1] * joint.offset[1] +
                    joint.offset[2] * joint.offset[2]);
      for (int k = 0; k < 3; ++k) {
        // Half the incoming bone; a zero-length leaf points 1 cm up.
        joint.end_site[k] =
            length > 0.0f ? 0.5f * joint.offset[k] : (k == 1 ? 0.01f * scale : 0.0f);
      }
    }
    m.joints.push_back(joint);
  }
  const std::size_t channels = static_cast<std::size_t>(m.channel_count());
  m.values.resize(static_cast<std::size_t>(m.num_frames) * channels);
  for (std::size_t f = 0; f < static_cast<std::size_t>(m.num_frames); ++f) {
    double* row = m.values.data() + f * channels;
    const float* t = animation.root_translations.data() + f * 3;
    for (int k = 0; k < 3; ++k) {
      *row++ =
          (static_cast<double>(skeleton.rest_positions[0][static_cast<std::size_t>(k)]) + t[k]) *
          scale;
    }
    for (int j : order) {
      const float* r = animation.local_rotations.data() + (f * n + static_cast<std::size_t>(j)) * 9;
      matrix_to_euler_zxy_degrees(r, &row[0], &row[1], &row[2]);
      row += 3;
    }
  }
  return m;
}

std::string serialize_bvh(const BvhMotion& m, int decimals) {
  std::string out = "HIERARCHY\n";
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].parent < 0) write_joint(m, static_cast<int>(j), 0, decimals, &out);
  }
  out += "MOTION\nFrames: " + std::to_string(m.num_frames) + "\nFrame Time: ";
  append_number(&out, m.frame_time, 9);
  out += "\n";
  const std::size_t channels = static_cast<std::size_t>(m.channel_count());
  for (std::size_t f = 0; f < static_cast<std::size_t>(m.num_frames); ++f) {
    for (std::size_t c = 0; c < channels; ++c) {
      if (c > 0) out += ' ';
      append_number(&out, m.values[f * channels + c], decimals);
    }
    out += "\n";
  }
  return out;
}

Status write_bvh_file(const char* path, const BvhMotion& motion, int decimals) {
  std::string text = serialize_bvh(motion, decimals);
  return write_binary_file(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace t2mx::exporter
