// Extractor kind names (extractor_kind.h).
#include "training/eval/extractor_kind.h"

namespace t2mx::eval {

const char* extractor_kind_name(ExtractorKind kind) {
  switch (kind) {
    case ExtractorKind::kTextMotion:
      return "text_motion";
    case ExtractorKind::kBodyHand:
      return "body_hand";
    case ExtractorKind::kBodyFace:
      return "body_face";
    case ExtractorKind::kHandFace:
      return "hand_face";
  }
  return "unknown";
}

}  // namespace t2mx::eval
