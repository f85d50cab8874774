// Captions of the synthetic benchmark: the phrase table is unambiguous, every label is named in
// its caption, and no caption names a label or a part that the sequence does not have.
#include <gtest/gtest.h>

#include <set>

#include "tests/synth/synth_test_support.h"
#include "training/data/synth/caption.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

using testing::all_nameable_labels;
using testing::contains_phrase;
using testing::lower;
using testing::NameableLabel;

bool same(const NameableLabel& n, const CaptionItem& item) {
  const Part part = item.part == Part::kRightHand ? Part::kLeftHand : item.part;
  return n.part == part && n.id == item.id && n.side == item.side;
}

bool names(const std::string& caption, const NameableLabel& n) {
  for (const std::string& p : n.phrases) {
    if (contains_phrase(caption, p)) return true;
  }
  return false;
}

std::vector<SynthSample> mixed_samples(int count, std::uint64_t seed) {
  SynthOptions options;
  options.seed = seed;
  return generate_samples(options, 0, count, 2);
}

TEST(SynthCaption, PhraseTableIsUnambiguous) {
  const std::vector<NameableLabel> all = all_nameable_labels();
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = 0; b < all.size(); ++b) {
      if (a == b) continue;
      for (const std::string& pa : all[a].phrases) {
        for (const std::string& pb : all[b].phrases) {
          EXPECT_FALSE(contains_phrase(pb, pa))
              << "\"" << pa << "\" occurs inside \"" << pb << "\"";
        }
      }
    }
  }
}

TEST(SynthCaption, EveryLabelIsNamedInItsCaption) {
  const std::vector<NameableLabel> all = all_nameable_labels();
  for (const SynthSample& s : mixed_samples(testing::scaled_count(600), 11)) {
    const std::string caption = lower(s.caption);
    for (const CaptionItem& item : caption_items(s.labels)) {
      bool found = false;
      for (const NameableLabel& n : all) {
        if (same(n, item)) found = names(caption, n);
      }
      EXPECT_TRUE(found) << s.id << ": label " << static_cast<int>(item.part) << "/" << item.id
                         << " side " << side_name(item.side) << " not in \"" << s.caption << "\"";
    }
  }
}

TEST(SynthCaption, NoCaptionNamesAnAbsentLabelOrPart) {
  const std::vector<NameableLabel> all = all_nameable_labels();
  const char* const kHandWords[] = {"hand", "hands", "finger", "fingers", "palm", "thumb", "fist"};
  int checked = 0;
  for (const SynthSample& s : mixed_samples(testing::scaled_count(600), 12)) {
    const std::string caption = lower(s.caption);
    const std::vector<CaptionItem> items = caption_items(s.labels);
    bool any_hand = false;
    for (const CaptionItem& item : items)
      any_hand |= item.part != Part::kBody && item.part != Part::kFace;
    for (const NameableLabel& n : all) {
      bool present = false;
      for (const CaptionItem& item : items) present |= same(n, item);
      if (!present) {
        EXPECT_FALSE(names(caption, n))
            << s.id << ": \"" << s.caption << "\" names an absent " << n.phrases[0];
      }
    }
    if (!any_hand) {
      for (const char* word : kHandWords) {
        EXPECT_FALSE(contains_phrase(caption, word)) << s.id << ": \"" << s.caption << "\"";
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, testing::scaled_count(600));
}

TEST(SynthCaption, LaterLabelsAreJoinedWithThen) {
  // Two body actions one after the other, and a smile two seconds in.
  std::vector<SynthLabel> labels(3);
  labels[0] = {
      Part::kBody, static_cast<int>(BodyAction::kWalkForward), Side::kNone, 0, 90, 1, false, 0};
  labels[1] = {
      Part::kFace, static_cast<int>(FaceExpression::kHappy), Side::kNone, 60, 120, 0.9f, false, 0};
  labels[2] = {
      Part::kBody, static_cast<int>(BodyAction::kSitDown), Side::kNone, 100, 160, 1, false, 0};
  SynthRandom random(1);
  EXPECT_EQ(make_caption(labels, CaptionStyle::kBasic, &random),
            "A person walks forward and then smiles and then sits down.");
  labels[1].intensity = 0.3f;
  labels[1].start_frame = 5;
  std::sort(labels.begin(), labels.end(),
            [](const SynthLabel& a, const SynthLabel& b) { return a.start_frame < b.start_frame; });
  for (int seed = 0; seed < 20; ++seed) {
    SynthRandom r(seed);
    const std::string rich = lower(make_caption(labels, CaptionStyle::kRich, &r));
    EXPECT_TRUE(contains_phrase(rich, "slightly")) << rich;
  }
}

TEST(SynthCaption, BothHandsAreNamedOnce) {
  std::vector<SynthLabel> labels(2);
  labels[0] = {
      Part::kLeftHand, static_cast<int>(HandGesture::kFist), Side::kLeft, 10, 50, 1, false, 0};
  labels[1] = {
      Part::kRightHand, static_cast<int>(HandGesture::kFist), Side::kRight, 10, 50, 1, false, 0};
  SynthRandom random(3);
  EXPECT_EQ(make_caption(labels, CaptionStyle::kBasic, &random),
            "A person makes a fist with both hands.");
  labels[1].end_frame = 60;  // not the same frames: two phrases
  SynthRandom again(3);
  EXPECT_EQ(make_caption(labels, CaptionStyle::kBasic, &again),
            "A person makes a fist with the left hand and makes a fist with the right hand.");
}

TEST(SynthCaption, RichCaptionsVary) {
  std::set<std::string> captions;
  std::vector<SynthLabel> labels(1);
  labels[0] = {Part::kBody, static_cast<int>(BodyAction::kWave), Side::kLeft, 0, 60, 1, false, 0};
  for (int seed = 0; seed < 40; ++seed) {
    SynthRandom r(seed);
    captions.insert(make_caption(labels, CaptionStyle::kRich, &r));
  }
  EXPECT_GE(captions.size(), 8u);
}

}  // namespace
}  // namespace t2mx::synth
