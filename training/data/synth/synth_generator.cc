// The synthetic benchmark generator (see synth_generator.h).
#include "training/data/synth/synth_generator.h"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "training/data/preprocess/label_combinations.h"
#include "training/data/synth/caption.h"
#include "training/data/synth/joint_limits.h"
#include "training/data/synth/motion_plan.h"
#include "training/data/synth/motion_renderer.h"
#include "training/data/synth/standin_skeleton.h"
#include "training/data/synth/synth_random.h"

namespace t2mx::synth {
namespace {

constexpr float kRootJitterHorizontal = 0.006f;  // metres
constexpr float kRootJitterVertical = 0.004f;
constexpr float kBodyJitter = 0.008f;  // radians
constexpr float kHandJitter = 0.02f;
constexpr float kExpressionDamping = 0.55f;
constexpr int kExpressionSmoothing = 7;  // frames

void jitter(float* v, int n, float sigma, SynthRandom* r) {
  for (int i = 0; i < n; ++i) v[i] += sigma * r->normal();
}

void degrade(SynthSample* s, SynthRandom* r) {
  std::vector<motion::SmplxFrame>& frames = s->sequence.frames;
  for (motion::SmplxFrame& f : frames) {
    f.translation[0] += kRootJitterHorizontal * r->normal();
    f.translation[1] += kRootJitterVertical * r->normal();
    f.translation[2] += kRootJitterHorizontal * r->normal();
    jitter(f.global_orient, 3, kBodyJitter, r);
    jitter(&f.body_pose[0][0], motion::kBodyPoseJoints * 3, kBodyJitter, r);
    jitter(&f.left_hand_pose[0][0], motion::kJointsPerHand * 3, kHandJitter, r);
    jitter(&f.right_hand_pose[0][0], motion::kJointsPerHand * 3, kHandJitter, r);
    clamp_frame_to_limits(&f);
  }
  // Damped, sluggish face: scale, then a centred moving average (edges clamped).
  const int n = static_cast<int>(frames.size());
  const int half = kExpressionSmoothing / 2;
  std::vector<float> face(static_cast<std::size_t>(n) * (motion::kDefaultExpression + 1));
  for (int t = 0; t < n; ++t) {
    float* out = &face[static_cast<std::size_t>(t) * (motion::kDefaultExpression + 1)];
    for (int k = -half; k <= half; ++k) {
      const motion::SmplxFrame& src = frames[std::clamp(t + k, 0, n - 1)];
      for (int c = 0; c < motion::kDefaultExpression; ++c) out[c] += src.expression[c];
      out[motion::kDefaultExpression] += src.jaw_pose[0];
    }
  }
  const float scale = kExpressionDamping / kExpressionSmoothing;
  for (int t = 0; t < n; ++t) {
    const float* in = &face[static_cast<std::size_t>(t) * (motion::kDefaultExpression + 1)];
    for (int c = 0; c < motion::kDefaultExpression; ++c) frames[t].expression[c] = scale * in[c];
    frames[t].jaw_pose[0] = scale * in[motion::kDefaultExpression];
  }
  for (SynthLabel& l : s->labels) {
    if (l.part == Part::kFace) l.intensity *= kExpressionDamping;
  }
}

data::Split split_of(std::uint64_t sequence_seed) {
  const std::uint64_t bucket = mix64(sequence_seed ^ 0x5851F42D4C957F2Dull) % 10;
  if (bucket == 0) return data::Split::kTest;
  if (bucket == 1) return data::Split::kVal;
  return data::Split::kTrain;
}

}  // namespace

SynthOptions::SynthOptions() : skeleton(standin_design_skeleton()) {}

SynthSample generate_sample(const SynthOptions& options, std::uint64_t index) {
  const std::uint64_t seed = sequence_seed(options.seed, index);
  SynthRandom root(seed);
  SynthRandom subset_random = root.fork();
  SynthRandom plan_random = root.fork();
  SynthRandom caption_random = root.fork();
  SynthRandom degrade_random = root.fork();

  SynthSample s;
  char id[32];
  std::snprintf(id, sizeof(id), "synth_%08llu", static_cast<unsigned long long>(index));
  s.id = id;
  s.index = index;
  s.subset = draw_subset(options.subsets, &subset_random);
  const SubsetSpec& spec = subset_spec(s.subset);
  SynthPlan plan = plan_sequence(s.subset, &plan_random);
  RenderedMotion motion = render_plan(plan, spec.body, spec.hand, spec.face, options.skeleton);
  s.sequence = std::move(motion.sequence);
  s.airborne = std::move(motion.airborne);
  s.labels = std::move(plan.labels);
  s.split = split_of(seed);
  if (options.split_rule == SplitRule::kLabelCombination) {
    bool held_out = false;
    for (const std::string& c : data::label_combinations(to_label_spans(s.labels)))
      held_out = held_out || data::combination_held_out(c, options.seed, options.held_out_share);
    // The other sequences keep their seed's bucket, test folded into train (8 : 1).
    s.split = held_out ? data::Split::kTest
                       : (s.split == data::Split::kVal ? data::Split::kVal : data::Split::kTrain);
  }
  if (spec.lower_quality && options.degrade) degrade(&s, &degrade_random);
  s.caption = make_caption(
      s.labels, spec.lower_quality ? CaptionStyle::kBasic : CaptionStyle::kRich, &caption_random);
  return s;
}

std::vector<SynthSample> generate_samples(const SynthOptions& options, std::uint64_t first,
                                          int count, int threads) {
  std::vector<SynthSample> samples(static_cast<std::size_t>(std::max(count, 0)));
  threads = std::clamp(threads, 1, std::max(count, 1));
  auto work = [&](int worker) {
    for (int i = worker; i < count; i += threads) samples[i] = generate_sample(options, first + i);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
  return samples;
}

data::MotionSample to_motion_sample(const SynthSample& s) {
  const SubsetSpec& spec = subset_spec(s.subset);
  data::MotionSample m;
  m.id = s.id;
  m.source = std::string("synth/") + spec.name;
  m.quality = spec.lower_quality ? data::Quality::kLower : data::Quality::kHigh;
  m.split = s.split;
  m.texts.push_back(s.caption);
  m.modalities.body = spec.body;
  m.modalities.hand = spec.hand;
  m.modalities.face = spec.face;
  m.form = data::MotionForm::kSmplx;
  m.smplx = s.sequence;
  m.labels = to_label_spans(s.labels);
  return m;
}

std::vector<data::LabelSpan> to_label_spans(const std::vector<SynthLabel>& labels) {
  std::vector<data::LabelSpan> out;
  for (const SynthLabel& l : labels) {
    data::LabelSpan span;
    span.begin_frame = l.start_frame;
    span.end_frame = l.end_frame;
    span.intensity = l.intensity;
    span.label = label_name(l);
    switch (l.part) {
      case Part::kBody:
        span.track = data::LabelTrack::kBodyAction;
        if (l.side != Side::kNone) span.label += std::string(":") + side_name(l.side);
        break;
      case Part::kLeftHand:
      case Part::kRightHand:
        span.track = data::LabelTrack::kHandGesture;
        span.label += std::string(":") + part_name(l.part);
        break;
      case Part::kFace:
        span.track = data::LabelTrack::kFaceExpression;
        break;
    }
    out.push_back(span);
  }
  return out;
}

}  // namespace t2mx::synth
