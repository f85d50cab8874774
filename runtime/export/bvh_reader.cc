// BVH parsing (any channel order, End Sites, CRLF files) and evaluation of channels into
// local rotations and translations.
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "platform/file_mapping.h"
#include "runtime/core/printable.h"
#include "runtime/export/bvh.h"

namespace t2mx::exporter {
namespace {

struct Token {
  std::string text;
  int line = 0;
};

std::vector<Token> tokenize(const char* text, std::size_t size) {
  std::vector<Token> tokens;
  int line = 1;
  std::size_t i = 0;
  while (i < size) {
    char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    std::size_t start = i;
    while (i < size && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' && text[i] != '\n' &&
           text[i] != '\f' && text[i] != '\v') {
      ++i;
    }
    tokens.push_back(Token{std::string(text + start, i - start), line});
  }
  return tokens;
}

bool parse_channel(const std::string& name, BvhChannel* channel) {
  static const char* const kNames[] = {"Xposition", "Yposition", "Zposition",
                                       "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i) {
    // Some exporters vary the case ("XPOSITION"); compare case-insensitively.
    if (name.size() == std::strlen(kNames[i]) && strncasecmp(name.c_str(), kNames[i], 9) == 0) {
      *channel = static_cast<BvhChannel>(i);
      return true;
    }
  }
  return false;
}

class BvhParser {
 public:
  BvhParser(std::vector<Token> tokens, const char* what)
      : tokens_(std::move(tokens)), what_(what) {}

  Result<BvhMotion> parse() {
    T2MX_RETURN_IF_ERROR(expect("HIERARCHY"));
    T2MX_RETURN_IF_ERROR(expect("ROOT"));
    T2MX_RETURN_IF_ERROR(parse_joint(-1));
    if (at("ROOT")) return fail("a second ROOT (several hierarchies) is unsupported");
    T2MX_RETURN_IF_ERROR(expect("MOTION"));
    T2MX_RETURN_IF_ERROR(expect("Frames:"));
    double frames = 0;
    T2MX_RETURN_IF_ERROR(number(&frames, "Frames"));
    if (frames < 0 || frames != std::floor(frames) || frames > 1e8) {
      return fail_at(pos_ - 1, "Frames is not a non-negative whole number");
    }
    T2MX_RETURN_IF_ERROR(expect("Frame"));
    T2MX_RETURN_IF_ERROR(expect("Time:"));
    T2MX_RETURN_IF_ERROR(number(&motion_.frame_time, "Frame Time"));
    if (!(motion_.frame_time > 0)) return fail_at(pos_ - 1, "Frame Time is not positive");
    motion_.num_frames = static_cast<int>(frames);
    std::size_t channels = static_cast<std::size_t>(motion_.channel_count());
    std::size_t expected = static_cast<std::size_t>(motion_.num_frames) * channels;
    std::size_t available = tokens_.size() - pos_;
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
  bool at(const char* word) const { return pos_ < tokens_.size() && tokens_[pos_].text == word; }

  Status fail_at(std::size_t index, const char* problem) const {
    if (index >= tokens_.size()) {
      return Status::error(StatusCode::kInvalidFile, "%s: at the end of the file: %s", what_,
                           problem);
    }
    char shown[64];  // a token of binary junk is shown escaped (and cut short)
    escape_unprintable(tokens_[index].text.data(), tokens_[index].text.size(), shown, sizeof shown);
    return Status::error(StatusCode::kInvalidFile, "%s: line %d at '%s': %s", what_,
                         tokens_[index].line, shown, problem);
  }
  Status fail(const char* problem) const { return fail_at(pos_, problem); }

  Status expect(const char* word) {
    if (!at(word)) {
      std::string problem = std::string("expected '") + word + "'";
      return fail(problem.c_str());
    }
    ++pos_;
    return Status::success();
  }

  Status number(double* out, const char* field) {
    if (pos_ >= tokens_.size()) {
      std::string problem = std::string("missing ") + field;
      return fail(problem.c_str());
    }
    const std::string& t = tokens_[pos_].text;
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !std::isfinite(v)) {
      std::string problem = std::string(field) + " is not a number";
      return fail(problem.c_str());
    }
    *out = v;
    ++pos_;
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
    BvhJoint joint;
    joint.parent = parent;
    while (pos_ < tokens_.size() && tokens_[pos_].text != "{") {
      if (!joint.name.empty()) joint.name += ' ';
      joint.name += tokens_[pos_++].text;
    }
    if (joint.name.empty()) return fail("joint has no name");
    T2MX_RETURN_IF_ERROR(expect("{"));
    T2MX_RETURN_IF_ERROR(offset(joint.offset));
    if (at("CHANNELS")) {
      ++pos_;
      double count = 0;
      T2MX_RETURN_IF_ERROR(number(&count, "CHANNELS count"));
      if (count < 0 || count > 6 || count != std::floor(count)) {
        return fail_at(pos_ - 1, "CHANNELS count must be 0..6");
      }
      for (int c = 0; c < static_cast<int>(count); ++c) {
        BvhChannel channel;
        if (pos_ >= tokens_.size() || !parse_channel(tokens_[pos_].text, &channel)) {
          return fail("not a channel name (CHANNELS count and names disagree?)");
        }
        joint.channels.push_back(channel);
        ++pos_;
      }
    }
    int index = static_cast<int>(motion_.joints.size());
    motion_.joints.push_back(joint);
    while (true) {
      if (at("JOINT")) {
        ++pos_;
        T2MX_RETURN_IF_ERROR(parse_joint(index));
      } else if (at("End")) {
        ++pos_;
        T2MX_RETURN_IF_ERROR(expect("Site"));
        T2MX_RETURN_IF_ERROR(expect("{"));
        float end_site[3];
        T2MX_RETURN_IF_ERROR(offset(end_site));
        T2MX_RETURN_IF_ERROR(expect("}"));
        BvhJoint& self = motion_.joints[static_cast<std::size_t>(index)];
        self.has_end_site = true;
        std::memcpy(self.end_site, end_site, sizeof(end_site));
      } else if (at("}")) {
        ++pos_;
        --depth_;
        return Status::success();
      } else {
        return fail("expected JOINT, End Site or '}'");
      }
    }
  }

  std::vector<Token> tokens_;
  const char* what_;
  std::size_t pos_ = 0;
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
  BvhParser parser(tokenize(text, size), what);
  return parser.parse();
}

Result<BvhMotion> read_bvh_file(const char* path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path));
  return parse_bvh(reinterpret_cast<const char*>(file.data()), file.size(), path);
}

void bvh_local_rotation(const BvhMotion& motion, int frame, int joint, float rotation[9]) {
  const BvhJoint& j = motion.joints[static_cast<std::size_t>(joint)];
  const double* values =
      motion.values.data() +
      static_cast<std::size_t>(frame) * static_cast<std::size_t>(motion.channel_count()) +
      static_cast<std::size_t>(motion.channel_offset(joint));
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

void bvh_local_translation(const BvhMotion& motion, int frame, int joint, float translation[3]) {
  const BvhJoint& j = motion.joints[static_cast<std::size_t>(joint)];
  const double* values =
      motion.values.data() +
      static_cast<std::size_t>(frame) * static_cast<std::size_t>(motion.channel_count()) +
      static_cast<std::size_t>(motion.channel_offset(joint));
  std::memcpy(translation, j.offset, 3 * sizeof(float));
  for (std::size_t c = 0; c < j.channels.size(); ++c) {
    int k = static_cast<int>(j.channels[c]);
    if (k <= 2) translation[k] = static_cast<float>(values[c]);
  }
}

}  // namespace t2mx::exporter
