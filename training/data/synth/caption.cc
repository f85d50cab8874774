// Caption templates and assembly (see caption.h).
#include "training/data/synth/caption.h"

#include <algorithm>
#include <cctype>

namespace t2mx::synth {
namespace {

constexpr int kThenFrames = 15;  // 0.5 s

const char* const kSubjects[] = {"a person", "someone", "the person",
                                 "a man",    "a woman", "a figure"};
const char* const kThen[] = {", then ", " and then ", ", after that ", ", and afterwards "};
const char* const kAnd[] = {" and ", ", and ", " and also "};

template <std::size_t N>
const char* pick(const char* const (&options)[N], SynthRandom* r) {
  return options[r->below(static_cast<int>(N))];
}

std::string phrase_of(const CaptionItem& item, int index) {
  switch (item.part) {
    case Part::kBody:
      return expand_phrase(body_action_phrase(static_cast<BodyAction>(item.id), index), item.side);
    case Part::kLeftHand:
    case Part::kRightHand:
      return expand_phrase(hand_gesture_phrase(static_cast<HandGesture>(item.id), index),
                           item.side);
    case Part::kFace:
      break;
  }
  return face_expression_phrase(static_cast<FaceExpression>(item.id), index);
}

}  // namespace

std::vector<CaptionItem> caption_items(const std::vector<SynthLabel>& labels) {
  std::vector<CaptionItem> items;
  std::vector<bool> used(labels.size(), false);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (used[i]) continue;
    const SynthLabel& l = labels[i];
    CaptionItem item{l.part, l.id, l.side, l.start_frame, l.intensity};
    if (l.part == Part::kLeftHand || l.part == Part::kRightHand) {
      const Part other = l.part == Part::kLeftHand ? Part::kRightHand : Part::kLeftHand;
      for (std::size_t k = i + 1; k < labels.size(); ++k) {
        const SynthLabel& m = labels[k];
        if (!used[k] && m.part == other && m.id == l.id && m.start_frame == l.start_frame &&
            m.end_frame == l.end_frame) {
          used[k] = true;
          item.part = Part::kLeftHand;
          item.side = Side::kBoth;
          break;
        }
      }
    }
    used[i] = true;
    items.push_back(item);
  }
  std::stable_sort(items.begin(), items.end(), [](const CaptionItem& a, const CaptionItem& b) {
    return a.start_frame < b.start_frame;
  });
  return items;
}

std::string make_caption(const std::vector<SynthLabel>& labels, CaptionStyle style,
                         SynthRandom* r) {
  std::vector<CaptionItem> items = caption_items(labels);
  const bool rich = style == CaptionStyle::kRich;
  if (rich) {
    // Items that start together may be named in any order.
    for (std::size_t i = 0; i + 1 < items.size(); ++i) {
      if (items[i + 1].start_frame - items[i].start_frame < kThenFrames && r->chance(0.5f)) {
        std::swap(items[i], items[i + 1]);
        ++i;
      }
    }
  }
  std::string text = rich ? pick(kSubjects, r) : "a person";
  if (items.empty()) text += " stands still";
  int previous_start = -1000000;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const CaptionItem& item = items[i];
    if (i == 0) {
      text += " ";
    } else if (item.start_frame - previous_start >= kThenFrames) {
      text += rich ? pick(kThen, r) : " and then ";
    } else {
      text += rich ? pick(kAnd, r) : " and ";
    }
    if (rich && item.part == Part::kFace && item.intensity < kSlightIntensity &&
        static_cast<FaceExpression>(item.id) != FaceExpression::kNeutral) {
      text += "slightly ";
    }
    text += phrase_of(item, rich ? r->below(kPhrasesPerLabel) : 0);
    previous_start = std::max(previous_start, item.start_frame);
  }
  text += ".";
  text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
  return text;
}

}  // namespace t2mx::synth
