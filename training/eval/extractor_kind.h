// Which feature extractor (feature_extractor.h): the text-motion one and the three pair ones.
// Torch-free, so the quality report (quality_report.h) can name pairs without the extractors.
#pragma once

namespace t2mx::eval {

enum class ExtractorKind { kTextMotion = 0, kBodyHand = 1, kBodyFace = 2, kHandFace = 3 };
inline constexpr int kNumExtractorKinds = 4;
const char* extractor_kind_name(ExtractorKind kind);  // "text_motion", "body_hand", ...

// Pair matching's pairs, in the order every report lists them.
inline constexpr int kNumPairs = 3;
inline constexpr ExtractorKind kPairKinds[kNumPairs] = {
    ExtractorKind::kBodyHand, ExtractorKind::kBodyFace, ExtractorKind::kHandFace};

}  // namespace t2mx::eval
