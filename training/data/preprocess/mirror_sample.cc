// Mirror augmentation with text rewriting (see mirror_sample.h).
#include "training/data/preprocess/mirror_sample.h"

#include <cctype>

#include "runtime/motion/mirror.h"

namespace t2mx::data {
namespace {

constexpr const char* kMirrorSuffix = "#mirror";

struct WordSwap {
  const char* from;
  const char* to;
};

// Lower-case forms. Each pair appears both ways except the non-canonical spellings.
constexpr WordSwap kSwaps[] = {
    {"left", "right"},
    {"right", "left"},
    {"leftward", "rightward"},
    {"rightward", "leftward"},
    {"leftwards", "rightwards"},
    {"rightwards", "leftwards"},
    {"leftmost", "rightmost"},
    {"rightmost", "leftmost"},
    {"lefthanded", "righthanded"},
    {"righthanded", "lefthanded"},
    {"clockwise", "counterclockwise"},
    {"counterclockwise", "clockwise"},
    {"anticlockwise", "clockwise"},
};

std::string lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// `replacement` (lower case) in the case pattern of `original`.
std::string match_case(const std::string& original, const std::string& replacement) {
  bool all_upper = original.size() > 1;
  for (char c : original) all_upper = all_upper && std::isupper(static_cast<unsigned char>(c));
  std::string out = replacement;
  if (all_upper) {
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  } else if (!original.empty() && std::isupper(static_cast<unsigned char>(original[0]))) {
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  }
  return out;
}

bool is_letter(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}

}  // namespace

std::string mirror_text(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 8);
  size_t i = 0;
  while (i < text.size()) {
    if (!is_letter(text[i])) {
      out += text[i++];
      continue;
    }
    size_t end = i;
    while (end < text.size() && is_letter(text[end])) ++end;
    std::string word = text.substr(i, end - i);
    // "counter-clockwise" / "anti-clockwise": one word split by a hyphen.
    const std::string low = lower(word);
    if ((low == "counter" || low == "anti") && end + 1 < text.size() && text[end] == '-') {
      size_t next = end + 1;
      while (next < text.size() && is_letter(text[next])) ++next;
      if (lower(text.substr(end + 1, next - end - 1)) == "clockwise") {
        out += match_case(word, "clockwise");
        i = next;
        continue;
      }
    }
    for (const WordSwap& swap : kSwaps) {
      if (low == swap.from) {
        word = match_case(word, swap.to);
        break;
      }
    }
    out += word;
    i = end;
  }
  return out;
}

std::string unmirrored_id(const std::string& id) {
  const std::string suffix = kMirrorSuffix;
  if (id.size() > suffix.size() &&
      id.compare(id.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return id.substr(0, id.size() - suffix.size());
  }
  return id;
}

Status mirror_sample(const MotionSample& in, MotionSample* out) {
  if (in.form != MotionForm::kSmplx) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "mirror_sample: %s is %s; only SMPL-X samples are mirrored", in.id.c_str(),
                         motion_form_name(in.form));
  }
  MotionSample m;
  T2MX_RETURN_IF_ERROR(motion::mirror_sequence(in.smplx.view(), &m.smplx));
  m.id = in.mirrored ? unmirrored_id(in.id) : in.id + kMirrorSuffix;
  m.source = in.source;
  m.quality = in.quality;
  m.split = in.split;
  m.mirrored = !in.mirrored;
  m.modalities = in.modalities;
  m.form = in.form;
  for (const std::string& text : in.texts) m.texts.push_back(mirror_text(text));
  m.labels = in.labels;
  for (LabelSpan& span : m.labels) span.label = mirror_text(span.label);
  *out = std::move(m);
  return Status::success();
}

}  // namespace t2mx::data
