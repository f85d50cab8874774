// BVH parsing (any channel order, End Sites, CRLF files) and evaluation of channels into
// local rotations and translations.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "platform/file_mapping.h"
#include "runtime/core/printable.h"
#include "runtime/export/bvh.h"
#include "runtime/motion/motion_limits.h"

namespace t2mx::exporter {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// The text's whitespace-separated tokens, one at a time: nothing is copied, so parsing costs
// the joints and the values (8 bytes per value of at least 2 bytes of text: <= 4x the file)
// instead of a string per token (the old tokenizer used ~33x the file).
class TokenCursor {
 public:
  TokenCursor(const char* text, std::size_t size) : text_(text), size_(size) { find_next(); }

  bool done() const { return start_ >= size_; }
  std::string_view token() const { return std::string_view(text_ + start_, length_); }
  int line() const { return line_; }
  void advance() {
    start_ += length_;
    find_next();
  }

 private:
  void find_next() {
    std::size_t i = start_;
    while (i < size_ && is_space(text_[i])) {
      if (text_[i] == '\n') ++line_;
      ++i;
    }
    start_ = i;
    while (i < size_ && !is_space(text_[i])) ++i;
    length_ = i - start_;
  }

  const char* text_;
  std::size_t size_;
  std::size_t start_ = 0;
  std::size_t length_ = 0;
  int line_ = 1;
};

bool parse_channel(std::string_view name, BvhChannel* channel) {
  static const char* const kNames[] = {"Xposition", "Yposition", "Zposition",
                                       "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i) {
    // Some exporters vary the case ("XPOSITION"); compare case-insensitively.
    if (name.size() == std::strlen(kNames[i]) && strncasecmp(name.data(), kNames[i], 9) == 0) {
      *channel = static_cast<BvhChannel>(i);
      return true;
    }
  }
  return false;
}

// strtod of a token (copied to a terminated buffer; a token too long for one is no number).
bool parse_double(std::string_view token, double* out) {
  char buffer[80];
  if (token.empty() || token.size() >= sizeof buffer) return false;
  std::memcpy(buffer, token.data(), token.size());
  buffer[token.size()] = '\0';
  char* end = nullptr;
  const double v = std::strtod(buffer, &end);
  if (end != buffer + token.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

class BvhParser {
 public:
  BvhParser(const char* text, std::size_t size, const char* what)
      : size_(size), cursor_(text, size), what_(what) {}

  Result<BvhMotion> parse() {
    if (size_ > kMaxBvhBytes) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: %zu bytes, more than the %zu a BVH may have", what_, size_,
                           kMaxBvhBytes);
    }
    T2MX_RETURN_IF_ERROR(expect("HIERARCHY"));
    T2MX_RETURN_IF_ERROR(expect("ROOT"));
    T2MX_RETURN_IF_ERROR(parse_joint(-1));
    if (at("ROOT")) return fail("a second ROOT (several hierarchies) is unsupported");
    T2MX_RETURN_IF_ERROR(expect("MOTION"));
    T2MX_RETURN_IF_ERROR(expect("Frames:"));
    double frames = 0;
    const int frames_line = cursor_.line();
    T2MX_RETURN_IF_ERROR(number(&frames, "Frames"));
    if (frames < 0 || frames != std::floor(frames)) {
      return fail_on_line(frames_line, "Frames is not a non-negative whole number");
    }
    if (frames > motion::kMaxFrames) {
      char problem[96];
      std::snprintf(problem, sizeof problem, "Frames %.0f is more than the %d a motion may have",
                    frames, motion::kMaxFrames);
      return fail_on_line(frames_line, problem);
    }
    T2MX_RETURN_IF_ERROR(expect("Frame"));
    T2MX_RETURN_IF_ERROR(expect("Time:"));
    const int time_line = cursor_.line();
    T2MX_RETURN_IF_ERROR(number(&motion_.frame_time, "Frame Time"));
    if (!(motion_.frame_time > 0)) return fail_on_line(time_line, "Frame Time is not positive");
    motion_.num_frames = static_cast<int>(frames);
    const std::size_t channels = static_cast<std::size_t>(motion_.channel_count());
    if (channels == 0 && motion_.num_frames > 0) {
      // Frames without a single channel would cost memory per frame for nothing in the file.
      return Status::error(StatusCode::kInvalidFile,
                           "%s: Frames %d, but no joint has a channel (nothing moves)", what_,
                           motion_.num_frames);
    }
    const std::size_t expected = static_cast<std::size_t>(motion_.num_frames) * channels;
    // Count first (nothing stored), so a short or long MOTION section is named as such.
    TokenCursor counter = cursor_;
    std::size_t available = 0;
    for (; !counter.done(); counter.advance()) ++available;
    if (available != expected) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: MOTION holds %zu values, Frames %d x %zu channels need %zu%s",
                           what_, available, motion_.num_frames, channels, expected,
                           available < expected ? " (truncated)" : "");
    }
    motion_.values.resize(expected);
    for (std::size_t i = 0; i < expected; ++i) {
      T2MX_RETURN_IF_ERROR(number(&motion_.values[i], "a frame value"));
    }
    return std::move(motion_);
  }

 private:
  bool at(const char* word) const { return !cursor_.done() && cursor_.token() == word; }

  Status fail_with(std::string_view token, int line, const char* problem) const {
    char shown[64];  // a token of binary junk is shown escaped (and cut short)
    escape_unprintable(token.data(), token.size(), shown, sizeof shown);
    return Status::error(StatusCode::kInvalidFile, "%s: line %d at '%s': %s", what_, line, shown,
                         problem);
  }
  Status fail(const char* problem) const {
    if (cursor_.done()) {
      return Status::error(StatusCode::kInvalidFile, "%s: at the end of the file: %s", what_,
                           problem);
    }
    return fail_with(cursor_.token(), cursor_.line(), problem);
  }
  // The token just consumed is gone from the cursor; name its line and what it was.
  Status fail_on_line(int line, const char* problem) const {
    return Status::error(StatusCode::kInvalidFile, "%s: line %d at '%s': %s", what_, line,
                         last_.c_str(), problem);
  }

  Status expect(const char* word) {
    if (!at(word)) {
      std::string problem = std::string("expected '") + word + "'";
      return fail(problem.c_str());
    }
    cursor_.advance();
    return Status::success();
  }

  Status number(double* out, const char* field) {
    if (cursor_.done()) {
      std::string problem = std::string("missing ") + field;
      return fail(problem.c_str());
    }
    if (!parse_double(cursor_.token(), out)) {
      std::string problem = std::string(field) + " is not a number";
      return fail(problem.c_str());
    }
    char shown[64];
    escape_unprintable(cursor_.token().data(), cursor_.token().size(), shown, sizeof shown);
    last_ = shown;
    cursor_.advance();
    return Status::success();
  }

  Status offset(float out[3]) {
    T2MX_RETURN_IF_ERROR(expect("OFFSET"));
    for (int k = 0; k < 3; ++k) {
      double v = 0;
      T2MX_RETURN_IF_ERROR(number(&v, "OFFSET"));
      out[k] = static_cast<float>(v);
    }
    return Status::success();
  }

  // After ROOT/JOINT: name tokens up to '{', then the body.
  Status parse_joint(int parent) {
    if (++depth_ > 1000) return fail("hierarchy nested deeper than 1000 joints");
    if (motion_.joints.size() >= kMaxBvhJoints) {
      char problem[64];
      std::snprintf(problem, sizeof problem, "more than %zu joints", kMaxBvhJoints);
      return fail(problem);
    }
    BvhJoint joint;
    joint.parent = parent;
    while (!cursor_.done() && cursor_.token() != "{") {
      if (!joint.name.empty()) joint.name += ' ';
      joint.name.append(cursor_.token().data(), cursor_.token().size());
      if (joint.name.size() > kMaxBvhJointNameBytes)
        return fail("joint name longer than 256 bytes");
      cursor_.advance();
    }
    if (joint.name.empty()) return fail("joint has no name");
    T2MX_RETURN_IF_ERROR(expect("{"));
    T2MX_RETURN_IF_ERROR(offset(joint.offset));
    if (at("CHANNELS")) {
      cursor_.advance();
      double count = 0;
      const int count_line = cursor_.line();
      T2MX_RETURN_IF_ERROR(number(&count, "CHANNELS count"));
      if (count < 0 || count > 6 || count != std::floor(count)) {
        return fail_on_line(count_line, "CHANNELS count must be 0..6");
      }
      for (int c = 0; c < static_cast<int>(count); ++c) {
        BvhChannel channel;
        if (cursor_.done() || !parse_channel(cursor_.token(), &channel)) {
          return fail("not a channel name (CHANNELS count and names disagree?)");
        }
        joint.channels.push_back(channel);
        cursor_.advance();
      }
    }
    int index = static_cast<int>(motion_.joints.size());
    motion_.joints.push_back(joint);
    while (true) {
      if (at("JOINT")) {
        cursor_.advance();
        T2MX_RETURN_IF_ERROR(parse_joint(index));
      } else if (at("End")) {
        cursor_.advance();
        T2MX_RETURN_IF_ERROR(expect("Site"));
        T2MX_RETURN_IF_ERROR(expect("{"));
        float end_site[3];
        T2MX_RETURN_IF_ERROR(offset(end_site));
        T2MX_RETURN_IF_ERROR(expect("}"));
        BvhJoint& self = motion_.joints[static_cast<std::size_t>(index)];
        self.has_end_site = true;
        std::memcpy(self.end_site, end_site, sizeof(end_site));
      } else if (at("}")) {
        cursor_.advance();
        --depth_;
        return Status::success();
      } else {
        return fail("expected JOINT, End Site or '}'");
      }
    }
  }

  std::size_t size_;
  TokenCursor cursor_;
  const char* what_;
  std::string last_;  // the last number read, escaped, for messages about its value
  int depth_ = 0;
  BvhMotion motion_;
};

void axis_rotation(BvhChannel channel, double degrees, float r[9]) {
  double rad = degrees * (M_PI / 180.0);
  float c = static_cast<float>(std::cos(rad)), s = static_cast<float>(std::sin(rad));
  const float x[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  const float y[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  const float z[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  const float* m = channel == BvhChannel::kXrotation   ? x
                   : channel == BvhChannel::kYrotation ? y
                                                       : z;
  std::memcpy(r, m, 9 * sizeof(float));
}

void mat_mul(const float a[9], const float b[9], float out[9]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
}

}  // namespace

const char* bvh_channel_name(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

int BvhMotion::channel_count() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

int BvhMotion::channel_offset(int joint) const {
  int n = 0;
  for (int j = 0; j < joint; ++j)
    n += static_cast<int>(joints[static_cast<std::size_t>(j)].channels.size());
  return n;
}

int BvhMotion::find_joint(const std::string& name) const {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

Result<BvhMotion> parse_bvh(const char* text, std::size_t size, const char* what) {
  BvhParser parser(text, size, what);
  return parser.parse();
}

Result<BvhMotion> read_bvh_file(const char* path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path));
  return parse_bvh(reinterpret_cast<const char*>(file.data()), file.size(), path);
}

BvhChannelLayout bvh_channel_layout(const BvhMotion& motion) {
  BvhChannelLayout layout;
  layout.first_channel.reserve(motion.joints.size());
  int n = 0;
  for (const BvhJoint& j : motion.joints) {
    layout.first_channel.push_back(n);
    n += static_cast<int>(j.channels.size());
  }
  layout.channels_per_frame = n;
  return layout;
}

namespace {

const double* joint_values(const BvhMotion& motion, const BvhChannelLayout& layout, int frame,
                           int joint) {
  return motion.values.data() +
         static_cast<std::size_t>(frame) * static_cast<std::size_t>(layout.channels_per_frame) +
         static_cast<std::size_t>(layout.first_channel[static_cast<std::size_t>(joint)]);
}

}  // namespace

void bvh_local_rotation(const BvhMotion& motion, const BvhChannelLayout& layout, int frame,
                        int joint, float rotation[9]) {
  const BvhJoint& j = motion.joints[static_cast<std::size_t>(joint)];
  const double* values = joint_values(motion, layout, frame, joint);
  float r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    BvhChannel ch = j.channels[c];
    if (ch != BvhChannel::kXrotation && ch != BvhChannel::kYrotation &&
        ch != BvhChannel::kZrotation) {
      continue;
    }
    float axis[9], product[9];
    axis_rotation(ch, values[c], axis);
    mat_mul(r, axis, product);
    std::memcpy(r, product, sizeof(r));
  }
  std::memcpy(rotation, r, sizeof(r));
}

void bvh_local_translation(const BvhMotion& motion, const BvhChannelLayout& layout, int frame,
                           int joint, float translation[3]) {
  const BvhJoint& j = motion.joints[static_cast<std::size_t>(joint)];
  const double* values = joint_values(motion, layout, frame, joint);
  std::memcpy(translation, j.offset, 3 * sizeof(float));
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    int k = static_cast<int>(j.channels[c]);
    if (k <= 2) translation[k] = static_cast<float>(values[c]);
  }
}

void bvh_local_rotation(const BvhMotion& motion, int frame, int joint, float rotation[9]) {
  bvh_local_rotation(motion, bvh_channel_layout(motion), frame, joint, rotation);
}

void bvh_local_translation(const BvhMotion& motion, int frame, int joint, float translation[3]) {
  bvh_local_translation(motion, bvh_channel_layout(motion), frame, joint, translation);
}

}  // namespace t2mx::exporter
