// Sequence planner of the synthetic benchmark (see motion_plan.h).
#include "training/data/synth/motion_plan.h"

#include <algorithm>
#include <cmath>

#include "training/data/synth/body_actions.h"

namespace t2mx::synth {
namespace {

constexpr int kMinLabelFrames = 15;  // 0.5 s
constexpr int kHandMargin = 6;       // frames kept free between two gestures of one hand

int to_frames(float seconds) {
  return static_cast<int>(std::lround(seconds * kSynthFps));
}

Side draw_side(BodyAction action, SynthRandom* r) {
  if (!body_action_has_side(action)) return Side::kNone;
  if (body_action_allows_both(action) && r->chance(0.3f)) return Side::kBoth;
  return r->chance(0.5f) ? Side::kLeft : Side::kRight;
}

BodyAction draw_standing_action(SynthRandom* r) {
  for (;;) {
    const auto a = static_cast<BodyAction>(r->below(kNumBodyActions));
    if (a != BodyAction::kStandUp) return a;
  }
}

bool overlaps(const std::vector<SynthLabel>& labels, Part part, int start, int end, int margin) {
  for (const SynthLabel& l : labels) {
    if (l.part == part && start < l.end_frame + margin && l.start_frame < end + margin) return true;
  }
  return false;
}

SynthLabel make_label(Part part, int id, Side side, int start, int end, float intensity,
                      bool coupled, SynthRandom* r) {
  SynthLabel l;
  l.part = part;
  l.id = id;
  l.side = side;
  l.start_frame = start;
  l.end_frame = end;
  l.intensity = intensity;
  l.coupled = coupled;
  l.variation = r->uniform();
  return l;
}

// Body actions one after another from frame 0 (after a short lead-in), until the sequence is
// full. Returns the number of frames the plan needs (at least `wanted`, at most the maximum).
int plan_body(int wanted, bool lower_quality, SynthRandom* r, std::vector<SynthLabel>* labels) {
  const int max_actions = lower_quality ? 2 : 4;
  int t = to_frames(r->uniform(0.0f, 0.5f));
  int end = wanted;
  Posture posture = Posture::kStanding;
  for (int placed = 0; placed < max_actions; ++placed) {
    const BodyAction action =
        posture == Posture::kSeated ? BodyAction::kStandUp : draw_standing_action(r);
    // One draw per statement: the order of a call's arguments is unspecified (GCC and Clang
    // differ), and this order keeps the benchmark GCC wrote before it was made explicit.
    const float intensity = r->uniform(0.5f, 1.0f);
    const Side side = draw_side(action, r);
    SynthLabel l =
        make_label(Part::kBody, static_cast<int>(action), side, 0, 0, intensity, false, r);
    const DurationRange range = action_duration_range(action, l.variation, l.intensity);
    const int min_frames = to_frames(range.min_seconds);
    if (t + min_frames > end) {
      // The first action always fits: the sequence grows to hold it.
      if (placed > 0 || t + min_frames > kMaxSequenceFrames) break;
      end = t + min_frames;
    }
    const float longest = std::min(range.max_seconds, (end - t) / kSynthFps);
    const int frames = std::max(
        min_frames, to_frames(r->uniform(range.min_seconds, std::max(range.min_seconds, longest))));
    l.start_frame = t;
    l.end_frame = t + frames;
    labels->push_back(l);
    posture = posture_after(action);
    t = l.end_frame + to_frames(r->uniform(0.0f, 0.6f));
  }
  return end;
}

void add_coupled_hands(std::vector<SynthLabel>* labels, SynthRandom* r) {
  const std::vector<SynthLabel> body = *labels;
  auto add = [&](Side side, HandGesture g, int start, int end, float intensity) {
    if (end - start < kMinLabelFrames) return;
    if (side == Side::kLeft || side == Side::kBoth) {
      labels->push_back(make_label(Part::kLeftHand, static_cast<int>(g), Side::kLeft, start, end,
                                   intensity, true, r));
    }
    if (side == Side::kRight || side == Side::kBoth) {
      labels->push_back(make_label(Part::kRightHand, static_cast<int>(g), Side::kRight, start, end,
                                   intensity, true, r));
    }
  };
  for (const SynthLabel& b : body) {
    if (b.part != Part::kBody) continue;
    const int d = b.end_frame - b.start_frame;
    switch (b.body()) {
      case BodyAction::kClap:
        add(Side::kBoth, HandGesture::kOpenPalm, b.start_frame, b.end_frame, 1.0f);
        break;
      case BodyAction::kWave:
        add(b.side, HandGesture::kOpenPalm, b.start_frame, b.end_frame, 1.0f);
        break;
      case BodyAction::kPickUp:
        add(b.side, HandGesture::kGrasp, b.start_frame + d * 35 / 100, b.start_frame + d * 95 / 100,
            1.0f);
        break;
      case BodyAction::kThrow: {
        const int release = b.start_frame + d * 55 / 100;
        add(b.side, HandGesture::kGrasp, b.start_frame, release, 1.0f);
        add(b.side, HandGesture::kOpenPalm, release, b.end_frame, 1.0f);
        break;
      }
      case BodyAction::kCheer:
        add(Side::kBoth, HandGesture::kFist, b.start_frame, b.end_frame, 1.0f);
        break;
      default:
        break;
    }
  }
}

void add_coupled_face(std::vector<SynthLabel>* labels, SynthRandom* r) {
  const std::vector<SynthLabel> body = *labels;
  for (const SynthLabel& b : body) {
    if (b.part != Part::kBody) continue;
    FaceExpression e;
    if (b.body() == BodyAction::kCheer) {
      e = FaceExpression::kHappy;
    } else if (b.body() == BodyAction::kFlinch) {
      e = FaceExpression::kFearful;
    } else {
      continue;
    }
    if (overlaps(*labels, Part::kFace, b.start_frame, b.end_frame, 0)) continue;
    labels->push_back(make_label(Part::kFace, static_cast<int>(e), Side::kNone, b.start_frame,
                                 b.end_frame, r->uniform(0.75f, 1.0f), true, r));
  }
}

// Free gestures: each on the left, right or both hands, where those hands are free.
void add_free_gestures(int num_frames, int count, std::vector<SynthLabel>* labels, SynthRandom* r) {
  for (int g = 0; g < count; ++g) {
    const auto gesture = static_cast<HandGesture>(r->below(kNumHandGestures));
    const float pick = r->uniform();
    const Side side = pick < 0.4f ? Side::kLeft : (pick < 0.8f ? Side::kRight : Side::kBoth);
    const int length = to_frames(gesture == HandGesture::kCountFingers ? r->uniform(2.0f, 3.0f)
                                                                       : r->uniform(1.0f, 2.5f));
    const float intensity = r->uniform(0.75f, 1.0f);
    if (length > num_frames) continue;
    for (int attempt = 0; attempt < 8; ++attempt) {
      const int start = r->below(num_frames - length + 1);
      const int end = start + length;
      const bool left = side != Side::kRight, right = side != Side::kLeft;
      if ((left && overlaps(*labels, Part::kLeftHand, start, end, kHandMargin)) ||
          (right && overlaps(*labels, Part::kRightHand, start, end, kHandMargin))) {
        continue;
      }
      const float variation = r->uniform();
      if (left) {
        SynthLabel l = make_label(Part::kLeftHand, static_cast<int>(gesture), Side::kLeft, start,
                                  end, intensity, false, r);
        l.variation = variation;
        labels->push_back(l);
      }
      if (right) {
        SynthLabel l = make_label(Part::kRightHand, static_cast<int>(gesture), Side::kRight, start,
                                  end, intensity, false, r);
        l.variation = variation;
        labels->push_back(l);
      }
      break;
    }
  }
}

FaceExpression draw_expression(FaceExpression previous, SynthRandom* r) {
  for (;;) {
    const auto e = static_cast<FaceExpression>(r->below(kNumFaceExpressions));
    if (e != previous) return e;
  }
}

// Face-only sequences: expressions one after another, filling the sequence.
void add_face_sequence(int num_frames, SynthRandom* r, std::vector<SynthLabel>* labels) {
  int t = to_frames(r->uniform(0.0f, 0.4f));
  FaceExpression previous = FaceExpression::kCount;
  const int count = 1 + r->below(3);
  for (int k = 0; k < count; ++k) {
    const int length = std::min(to_frames(r->uniform(1.2f, 2.8f)), num_frames - t);
    if (length < kMinLabelFrames) break;
    const FaceExpression e = draw_expression(previous, r);
    labels->push_back(make_label(Part::kFace, static_cast<int>(e), Side::kNone, t, t + length,
                                 r->uniform(0.35f, 1.0f), false, r));
    previous = e;
    t += length + to_frames(r->uniform(0.1f, 0.5f));
  }
}

void add_free_expressions(int num_frames, int count, std::vector<SynthLabel>* labels,
                          SynthRandom* r) {
  for (int k = 0; k < count; ++k) {
    const FaceExpression e = draw_expression(FaceExpression::kCount, r);
    const int length = std::min(num_frames, to_frames(r->uniform(1.0f, 3.0f)));
    const float intensity = r->uniform(0.35f, 1.0f);
    for (int attempt = 0; attempt < 8; ++attempt) {
      const int start = r->below(num_frames - length + 1);
      if (overlaps(*labels, Part::kFace, start, start + length, 6)) continue;
      labels->push_back(make_label(Part::kFace, static_cast<int>(e), Side::kNone, start,
                                   start + length, intensity, false, r));
      break;
    }
  }
}

}  // namespace

SynthPlan plan_sequence(SynthSubset subset, SynthRandom* r) {
  const SubsetSpec& spec = subset_spec(subset);
  SynthPlan plan;
  const float seconds =
      spec.lower_quality || !spec.body ? r->uniform(2.0f, 6.0f) : r->uniform(2.0f, 10.0f);
  plan.num_frames = std::clamp(to_frames(seconds), kMinSequenceFrames, kMaxSequenceFrames);
  if (spec.body) plan.num_frames = plan_body(plan.num_frames, spec.lower_quality, r, &plan.labels);
  if (spec.hand) {
    add_coupled_hands(&plan.labels, r);
    add_free_gestures(plan.num_frames, spec.lower_quality ? r->below(2) : 1 + r->below(2),
                      &plan.labels, r);
  }
  if (spec.face) {
    if (spec.body) {
      add_coupled_face(&plan.labels, r);
      add_free_expressions(plan.num_frames, 1 + r->below(2), &plan.labels, r);
    } else {
      add_face_sequence(plan.num_frames, r, &plan.labels);
    }
  }
  std::stable_sort(plan.labels.begin(), plan.labels.end(),
                   [](const SynthLabel& a, const SynthLabel& b) {
                     if (a.start_frame != b.start_frame) return a.start_frame < b.start_frame;
                     return static_cast<int>(a.part) < static_cast<int>(b.part);
                   });
  return plan;
}

}  // namespace t2mx::synth
