// How visible is the seam where continue_with() joins the next sentence? For 20 sentence pairs
// in the synthetic benchmark's phrasing, sentence A is generated, then B continues it; the
// peak joint acceleration at the seam (the second differences touching its two frames) is
// compared with the 95th percentile of the clips' own per-frame peak accelerations. Goal
// (issue "The streaming session"): seam <= own p95 in >= 18 of 20 pairs, on a converted
// trained model (random weights say nothing about seams): set T2MX_SEAM_MODEL=model.t2mx.
// Two joins: after A ended (the harder: A's decoders flushed) and while A runs (after its
// first second of frames). T2MX_SEAM_DETAIL=1 also prints, for every seam and control, each
// frame's peak over p95 from 8 frames before to the window's end (which frame the peak is at).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "runtime/model/model.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/rig/rig.h"
#include "runtime/session/motion_session.h"

namespace t2mx::session {
namespace {

constexpr const char* kPairs[20][2] = {
    {"a person walks forward", "then the person turns left"},
    {"a person waves the right arm and smiles", "then the person sits down"},
    {"someone jumps up", "then the person squats down"},
    {"a person runs forward", "then the person stops and claps"},
    {"a person turns around", "then the person walks backward"},
    {"a person squats", "then the person stands up and looks happy"},
    {"a person sits down and looks sad", "then the person stands up"},
    {"a person kicks with the left leg", "then the person bows"},
    {"a person raises the left arm", "then the person waves the right arm"},
    {"a person picks something up with the right arm", "then the person throws it"},
    {"a person stretches upwards", "then the person dances in place"},
    {"a person cheers with joy", "then the person walks forward"},
    {"a person flinches and looks scared", "then the person turns right"},
    {"a person walks in a circle", "then the person jumps"},
    {"a person claps and smiles", "then the person bows politely"},
    {"a person makes a fist with the left hand", "then the person points with the right hand"},
    {"a person gives a thumbs up with the right hand", "then the person opens the left hand"},
    {"a person talks and waves the left arm", "then the person looks surprised"},
    {"a person dances", "then the person sits down"},
    {"a person bows", "then the person walks forward and grins"},
};

struct Loaded {
  std::optional<model::Model> file;
  std::unique_ptr<MotionModel> motion;
  motion::Skeleton skeleton{};
};

// The model named by T2MX_SEAM_MODEL (its canonical skeleton, else the stand-in rig's), or null
// with the reason in `why`.
const Loaded* load(const char** why) {
  static Loaded loaded;
  static const char* error = nullptr;
  static bool tried = false;
  if (!tried) {
    tried = true;
    const char* path = std::getenv("T2MX_SEAM_MODEL");
    static char message[512];
    if (path == nullptr) {
      error = "set T2MX_SEAM_MODEL to a converted trained model (random weights say nothing)";
    } else if (auto m = model::Model::load(path); !m.ok()) {
      std::snprintf(message, sizeof message, "%s: %s", path, m.status().message());
      error = message;
    } else {
      loaded.file.emplace(std::move(m).value());
      auto rig = rig::Rig::open(T2MX_STANDIN_RIG);
      if (rig.ok()) loaded.skeleton = rig->rest_skeleton();
      auto prepared = MotionModel::prepare(*loaded.file, rig.ok() ? &loaded.skeleton : nullptr);
      if (!prepared.ok()) {
        std::snprintf(message, sizeof message, "%s: %s", path, prepared.status().message());
        error = message;
      } else {
        loaded.motion = std::move(prepared).value();
        loaded.skeleton = loaded.motion->skeleton();
      }
    }
  }
  *why = error;
  return error == nullptr ? &loaded : nullptr;
}

// Steps until the motion ends (or, when `frames_wanted` > 0, until that many frames are out),
// appending the frames.
bool run(MotionSession* session, std::size_t frames_wanted,
         std::vector<motion::SmplxFrame>* frames) {
  std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
  while (frames_wanted == 0 || frames->size() < frames_wanted) {
    StepResult step;
    if (!session->step(&step).is_ok()) return false;
    const int n = session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
    frames->insert(frames->end(), buffer.begin(), buffer.begin() + n);
    if (step.motion_ended) break;
  }
  return true;
}

// Per frame t (1 .. n-2): the largest joint acceleration |p[t+1] - 2 p[t] + p[t-1]| fps^2.
std::vector<double> peak_accelerations(const motion::Skeleton& skeleton,
                                       const std::vector<motion::SmplxFrame>& frames, int fps) {
  std::vector<motion::PosedJoints> posed(frames.size());
  for (std::size_t t = 0; t < frames.size(); ++t) {
    motion::pose_frame_joints(skeleton, frames[t], &posed[t]);
  }
  std::vector<double> peak(frames.size(), 0.0);
  for (std::size_t t = 1; t + 1 < frames.size(); ++t) {
    for (int j = 0; j < motion::kNumJoints; ++j) {
      double a2 = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double a = double(posed[t + 1].positions[j][i]) - 2.0 * posed[t].positions[j][i] +
                         posed[t - 1].positions[j][i];
        a2 += a * a;
      }
      peak[t] = std::max(peak[t], std::sqrt(a2) * fps * fps);
    }
  }
  return peak;
}

// The peak acceleration of the four second differences touching frames `at` - 1 and `at`,
// over the 95th percentile of every other frame's peak (<= 1: no worse than the clip itself).
double window_ratio(const std::vector<double>& peak, std::size_t at) {
  double in_window = 0.0;
  std::vector<double> own;
  for (std::size_t t = 1; t + 1 < peak.size(); ++t) {
    if (t + 2 >= at && t <= at + 1) {
      in_window = std::max(in_window, peak[t]);
    } else {
      own.push_back(peak[t]);
    }
  }
  std::sort(own.begin(), own.end());
  const double p95 = own[static_cast<std::size_t>(0.95 * static_cast<double>(own.size() - 1))];
  if (std::getenv("T2MX_SEAM_DETAIL") != nullptr) {  // the window and the 6 frames before it
    std::printf("  at %zu of %zu, peak / p95 from frame %zu:", at, peak.size(),
                at >= 8 ? at - 8 : 0);
    for (std::size_t t = at >= 8 ? at - 8 : 0; t <= at + 1 && t < peak.size(); ++t)
      std::printf(" %.2f", peak[t] / std::max(p95, 1e-9));
    std::printf("\n");
  }
  return in_window / std::max(p95, 1e-9);
}

struct PairRatios {
  double seam = NAN;     // at the join
  double control = NAN;  // the same measure half-way into A: what a seamless point scores
};

// One pair: A, then B continued (after A's end, or after A's first second of frames).
PairRatios seam_ratio(const Loaded& m, int pair, bool after_end) {
  PairRatios r;
  auto session = MotionSession::create(*m.motion, nullptr);
  if (!session.ok()) return r;
  SessionOptions options;
  options.seed = static_cast<std::uint64_t>(pair) + 1;
  std::vector<motion::SmplxFrame> frames;
  if (!session->begin(kPairs[pair][0], options).is_ok()) return r;
  // While running: a second of A is out (the frames released so far are final: B's tokens
  // can change only later ones), then B joins.
  if (!run(&*session, after_end ? 0 : static_cast<std::size_t>(m.motion->fps()), &frames)) {
    return r;
  }
  const std::size_t seam = frames.size();
  if (!session->continue_with(kPairs[pair][1], options).is_ok()) return r;
  if (!run(&*session, 0, &frames)) return r;
  if (seam < 8 || frames.size() < seam + 4) return r;
  const std::vector<double> peak = peak_accelerations(m.skeleton, frames, m.motion->fps());
  r.seam = window_ratio(peak, seam);
  r.control = window_ratio(peak, seam / 2);
  return r;
}

void BM_ContinueSeam(benchmark::State& state) {
  const char* why = nullptr;
  const Loaded* m = load(&why);
  if (m == nullptr) {
    state.SkipWithError(why);
    return;
  }
  const bool after_end = state.range(0) == 1;
  std::vector<double> ratios, controls;
  for (auto _ : state) {
    ratios.clear();
    controls.clear();
    for (int pair = 0; pair < 20; ++pair) {
      const PairRatios r = seam_ratio(*m, pair, after_end);
      ratios.push_back(r.seam);
      controls.push_back(r.control);
    }
  }
  int passing = 0, failed = 0, controls_passing = 0;
  for (double r : ratios) {
    if (std::isnan(r))
      ++failed;
    else if (r <= 1.0)
      ++passing;
  }
  for (double c : controls) controls_passing += c <= 1.0;
  std::vector<double> sorted = ratios;
  std::sort(sorted.begin(), sorted.end());
  state.counters["pairs_passing"] = passing;
  // The same test half-way into A: how often a point with no seam passes.
  state.counters["controls_passing"] = controls_passing;
  state.counters["pairs_failed_to_generate"] = failed;
  state.counters["median_seam_over_p95"] = sorted[sorted.size() / 2];
  state.counters["worst_seam_over_p95"] = sorted.back();
  state.SetLabel(after_end ? "continue after the end" : "continue while running");
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    std::printf("%s pair %2zu: seam / own p95 = %.3f (control %.3f)  (%s | %s)\n",
                after_end ? "after-end" : "running  ", i, ratios[i], controls[i], kPairs[i][0],
                kPairs[i][1]);
  }
}

BENCHMARK(BM_ContinueSeam)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace t2mx::session

BENCHMARK_MAIN();
