// The int8 accuracy report (see accuracy_report.h).
#include "converter/accuracy_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "converter/dense_layer_paths.h"
#include "runtime/export/json_text.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/gpt/token_sampler.h"
#include "runtime/kernels/int8_layer_spec.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/motion/motion_assembler.h"
#include "runtime/session/motion_session.h"
#include "runtime/vq/streaming_decoder.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::converter {
namespace {

using session::MotionModel;
using session::Part;

// KL(p || q) of two logit vectors' softmaxes, in nats.
double kl_divergence(const float* p_logits, const float* q_logits, int n) {
  double p_max = -INFINITY, q_max = -INFINITY;
  for (int i = 0; i < n; ++i) {
    p_max = std::max(p_max, double(p_logits[i]));
    q_max = std::max(q_max, double(q_logits[i]));
  }
  double p_sum = 0.0, q_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    p_sum += std::exp(p_logits[i] - p_max);
    q_sum += std::exp(q_logits[i] - q_max);
  }
  const double p_log_z = p_max + std::log(p_sum), q_log_z = q_max + std::log(q_sum);
  double kl = 0.0;
  for (int i = 0; i < n; ++i) {
    const double log_p = p_logits[i] - p_log_z, log_q = q_logits[i] - q_log_z;
    kl += std::exp(log_p) * (log_p - log_q);
  }
  return std::max(kl, 0.0);
}

// Per-layer SQNR: every dense layer the float session runs is run again by its int8 counterpart
// on the same input, and the two outputs compared.
class SqnrObserver : public gpt::LayerObserver {
 public:
  SqnrObserver(const gpt::GptModel& f, const gpt::GptModel& q) {
    const std::vector<NamedDenseLayer> fl = named_dense_layers(f), ql = named_dense_layers(q);
    for (std::size_t i = 0; i < fl.size() && i < ql.size(); ++i) {
      entries_.push_back(Entry{fl[i].layer, ql[i].layer, fl[i].path});
    }
  }

  void on_layer(const gpt::DenseLayer& layer, const float* x, int rows, const float* y) override {
    for (Entry& e : entries_) {
      if (e.float_layer != &layer) continue;
      if (!e.int8_layer->int8()) return;
      const std::size_t n = static_cast<std::size_t>(rows) * layer.out();
      y_.resize(n);
      q8_.resize(gpt::DenseLayer::quantized_bytes(rows, layer.in()));
      scales_.resize(static_cast<std::size_t>(rows));
      e.int8_layer->run(x, rows, {q8_.data(), scales_.data()}, y_.data(), nullptr);
      for (std::size_t i = 0; i < n; ++i) {
        const double d = double(y[i]) - y_[i];
        e.signal += double(y[i]) * y[i];
        e.noise += d * d;
      }
      e.values += static_cast<long long>(n);
      return;
    }
  }

  std::vector<LayerSqnr> results() const {
    std::vector<LayerSqnr> out;
    for (const Entry& e : entries_) {
      LayerSqnr l;
      l.path = e.path;
      l.int8 = e.int8_layer->int8();
      l.values = e.values;
      l.sqnr_db = e.noise > 0.0 ? 10.0 * std::log10(e.signal / e.noise) : INFINITY;
      out.push_back(l);
    }
    return out;
  }

 private:
  struct Entry {
    const gpt::DenseLayer* float_layer;
    const gpt::DenseLayer* int8_layer;
    std::string path;
    double signal = 0.0, noise = 0.0;
    long long values = 0;
  };
  std::vector<Entry> entries_;
  std::vector<float> y_, scales_;
  std::vector<std::int8_t> q8_;
};

// Per-conv SQNR of one modality's decoder: each convolution the float file's reference decode
// runs is run again by the int8 file's counterpart on the same (padded) input.
class ConvSqnrObserver : public vq::ConvObserver {
 public:
  ConvSqnrObserver(const vq::DecoderModel& int8_decoder, const std::string& modality)
      : int8_(int8_decoder), paths_(decoder_conv_paths(int8_decoder, modality)) {
    signal_.assign(paths_.size(), 0.0);
    noise_.assign(paths_.size(), 0.0);
    values_.assign(paths_.size(), 0);
  }

  void on_conv(int conv, const float* x, int frames, const float* y) override {
    const vq::DecoderConv& c = int8_.convs()[static_cast<std::size_t>(conv)];
    if (!c.int8()) return;
    const int padded = frames + c.span() - 1;
    q_.resize(static_cast<std::size_t>(padded) * c.in() + kernels::kInt8InputPaddingBytes);
    scales_.resize(static_cast<std::size_t>(padded));
    y_.resize(static_cast<std::size_t>(frames) * c.out());
    scratch_.resize(y_.size());
    c.quantize(x, padded, q_.data(), scales_.data(), /*reference=*/true);
    c.run(q_.data(), scales_.data(), x, frames, y_.data(), scratch_.data(), /*reference=*/true);
    const auto i = static_cast<std::size_t>(conv);
    for (std::size_t k = 0; k < y_.size(); ++k) {
      const double d = double(y[k]) - y_[k];
      signal_[i] += double(y[k]) * y[k];
      noise_[i] += d * d;
    }
    values_[i] += static_cast<long long>(y_.size());
  }

  void append_results(std::vector<LayerSqnr>* out) const {
    for (std::size_t i = 0; i < paths_.size(); ++i) {
      LayerSqnr l;
      l.path = paths_[i];
      l.int8 = int8_.convs()[i].int8();
      l.values = values_[i];
      l.sqnr_db = noise_[i] > 0.0 ? 10.0 * std::log10(signal_[i] / noise_[i]) : INFINITY;
      out->push_back(l);
    }
  }

 private:
  const vq::DecoderModel& int8_;
  std::vector<std::string> paths_;
  std::vector<double> signal_, noise_;
  std::vector<long long> values_;
  std::vector<std::int8_t> q_;
  std::vector<float> scales_, y_, scratch_;
};

// The float model's greedy motion for one prompt: body tokens (END excluded) and, per branch,
// the code each position picks.
struct Greedy {
  std::vector<int> tokens[session::kParts];
};

Status compare_prompt(const gpt::GptModel& float_gpt, const gpt::GptModel& int8_gpt,
                      const std::string& prompt, int first_steps, SqnrObserver* sqnr,
                      AccuracyReport* report, Greedy* greedy) {
  auto f = gpt::GptSession::create(float_gpt, nullptr);
  auto q = gpt::GptSession::create(int8_gpt, nullptr);
  if (!f.ok()) return f.status();
  if (!q.ok()) return q.status();
  f->set_layer_observer(sqnr);
  T2MX_RETURN_IF_ERROR(f->begin(prompt, nullptr));
  T2MX_RETURN_IF_ERROR(q->begin(prompt, nullptr));
  const int end = float_gpt.end_token();
  const int count = float_gpt.logits_count();
  const int branches = static_cast<int>(float_gpt.branches().size());
  int input = -1;
  for (int t = 0; t < float_gpt.max_tokens(); ++t) {
    gpt::StepLogits fl, ql;
    T2MX_RETURN_IF_ERROR(f->step(input, &fl));
    T2MX_RETURN_IF_ERROR(q->step(input, &ql));
    for (int b = 0; b < branches; ++b) {
      BranchAccuracy& r = report->branches[static_cast<std::size_t>(b)];
      const bool same =
          gpt::argmax_token(fl.branch[b], count) == gpt::argmax_token(ql.branch[b], count);
      const double kl = kl_divergence(fl.branch[b], ql.branch[b], count);
      ++r.positions_all;
      r.agree_all += same;
      r.kl_all += kl;
      if (t < first_steps) {
        ++r.positions_first;
        r.agree_first += same;
        r.kl_first += kl;
      }
    }
    const int body = gpt::argmax_token(fl.branch[0], count);
    if (body == end) break;
    greedy->tokens[0].push_back(body);
    for (int b = 1; b < branches; ++b) {
      const auto kind = float_gpt.branches()[static_cast<std::size_t>(b)].modality;
      const int part = kind == fb::ModalityKind::HAND ? 1 : kind == fb::ModalityKind::FACE ? 2 : -1;
      if (part > 0)
        greedy->tokens[part].push_back(gpt::argmax_token(fl.branch[b], end));  // codes only
    }
    input = body;
  }
  // Free-running: does int8 alone make the float model's motion?
  T2MX_RETURN_IF_ERROR(q->begin(prompt, nullptr));
  std::vector<int> own;
  input = -1;
  for (int t = 0; t < int8_gpt.max_tokens(); ++t) {
    gpt::StepLogits ql;
    T2MX_RETURN_IF_ERROR(q->step(input, &ql));
    const int body = gpt::argmax_token(ql.branch[0], count);
    if (body == end) break;
    own.push_back(body);
    input = body;
  }
  BranchAccuracy& body = report->branches[0];
  ++body.sequences;
  body.sequences_equal += own == greedy->tokens[0];
  return Status::success();
}

// Raw (denormalised) features of `tokens` through `decoder`, the reference decode.
Result<std::vector<float>> decode_raw(const vq::DecoderModel& decoder,
                                      const std::vector<int>& tokens, vq::ConvObserver* observer) {
  T2MX_ASSIGN_OR_RETURN(
      std::vector<float> out,
      vq::reference_decode(decoder, tokens.data(), static_cast<int>(tokens.size()), observer));
  const int dim = decoder.feature_dim();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int c = static_cast<int>(i % static_cast<std::size_t>(dim));
    out[i] = out[i] * decoder.stddev()[c] + decoder.mean()[c];
  }
  return out;
}

// The motion of `greedy` through one file's decoders, assembled on its skeleton; `observers`
// (null, or one per part, each may be null) watch the decoders' convolutions.
Result<std::vector<motion::SmplxFrame>> motion_of(const MotionModel& m, const Greedy& greedy,
                                                  ConvSqnrObserver* const* observers) {
  std::vector<float> raw[session::kParts];
  int frames = 0;
  for (int p = 0; p < session::kParts; ++p) {
    const vq::DecoderModel* decoder = m.decoder(static_cast<Part>(p));
    if (decoder == nullptr || greedy.tokens[p].empty()) continue;
    T2MX_ASSIGN_OR_RETURN(raw[p], decode_raw(*decoder, greedy.tokens[p],
                                             observers != nullptr ? observers[p] : nullptr));
    frames = static_cast<int>(raw[p].size()) / decoder->feature_dim();
  }
  if (m.humanml3d_body()) {
    const int n = frames;
    frames = motion::humanml3d_body_frames_at_30fps(n);
    std::vector<float> body(static_cast<std::size_t>(frames) * motion::kBodyFeatureDim);
    if (frames > 0)
      T2MX_RETURN_IF_ERROR(motion::humanml3d_to_body_features(raw[0].data(), n, body.data()));
    raw[0] = std::move(body);
  }
  std::vector<motion::SmplxFrame> out(static_cast<std::size_t>(frames));
  const auto data = [&](int p) { return raw[p].empty() ? nullptr : raw[p].data(); };
  if (frames > 0) {
    T2MX_RETURN_IF_ERROR(
        motion::assemble_sequence(m.skeleton(), {}, data(0), data(1), data(2), frames, out.data()));
  }
  return out;
}

// The angle of a^T b: atan2 of its skew part's norm and its cosine (exact 0 for a == b, and
// accurate for small angles, where acos of the trace is not).
double geodesic_deg(const float a[9], const float b[9]) {
  double r[9];  // a^T b, row-major
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += double(a[k * 3 + i]) * b[k * 3 + j];
      r[i * 3 + j] = sum;
    }
  }
  const double sx = r[7] - r[5], sy = r[2] - r[6], sz = r[3] - r[1];
  const double sine = 0.5 * std::sqrt(sx * sx + sy * sy + sz * sz);
  const double cosine = 0.5 * (r[0] + r[4] + r[8] - 1.0);
  return std::atan2(sine, cosine) * 180.0 / M_PI;
}

double distance_mm(const float a[3], const float b[3]) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) * 1000.0;
}

struct Sums {
  double position = 0.0, rotation = 0.0, expression = 0.0, root = 0.0;
  long long positions = 0, rotations = 0, expressions = 0;
  int frames = 0;
};

void add(const Sums& from, Sums* to) {
  to->position += from.position;
  to->rotation += from.rotation;
  to->expression += from.expression;
  to->root += from.root;
  to->positions += from.positions;
  to->rotations += from.rotations;
  to->expressions += from.expressions;
  to->frames += from.frames;
}

constexpr int kLeftWrist = 20, kRightWrist = 21, kJaw = 22, kFirstHandJoint = 25;

void accumulate(const motion::PosedJoints& f, const motion::PosedJoints& q,
                const motion::SmplxFrame& ff, const motion::SmplxFrame& qf,
                Sums (&sums)[session::kParts]) {
  // The body: joints 1..21 relative to the pelvis (the pose), and the pelvis itself apart (the
  // root's path integrates per-frame velocities, so its error grows along the motion).
  for (int j = 0; j < 22; ++j) {
    sums[0].rotation += geodesic_deg(f.local[j], q.local[j]);
    if (j == 0) continue;
    float fr[3], qr[3];
    for (int i = 0; i < 3; ++i) {
      fr[i] = f.positions[j][i] - f.positions[0][i];
      qr[i] = q.positions[j][i] - q.positions[0][i];
    }
    sums[0].position += distance_mm(fr, qr);
  }
  sums[0].root += distance_mm(f.positions[0], q.positions[0]);
  sums[0].positions += 21;
  sums[0].rotations += 22;
  for (int j = kFirstHandJoint; j < motion::kNumJoints; ++j) {
    const int wrist = j < kFirstHandJoint + 15 ? kLeftWrist : kRightWrist;
    float fr[3], qr[3];
    for (int i = 0; i < 3; ++i) {
      fr[i] = f.positions[j][i] - f.positions[wrist][i];
      qr[i] = q.positions[j][i] - q.positions[wrist][i];
    }
    sums[1].position += distance_mm(fr, qr);
    sums[1].rotation += geodesic_deg(f.local[j], q.local[j]);
  }
  sums[1].positions += 30;
  sums[1].rotations += 30;
  sums[2].rotation += geodesic_deg(f.local[kJaw], q.local[kJaw]);
  ++sums[2].rotations;
  for (int e = 0; e < motion::kDefaultExpression; ++e) {
    const double d = double(ff.expression[e]) - qf.expression[e];
    sums[2].expression += d * d;
  }
  sums[2].expressions += motion::kDefaultExpression;
  for (Sums& s : sums) ++s.frames;
}

}  // namespace

std::vector<std::string> benchmark_prompts(int count) {
  using namespace synth;
  const char* subjects[] = {"a person", "someone", "the person"};
  const Side sides[] = {Side::kLeft, Side::kRight};
  std::vector<std::string> prompts;
  for (int i = 0; i < count; ++i) {
    const auto action = static_cast<BodyAction>(i % kNumBodyActions);
    const auto gesture = static_cast<HandGesture>((i * 5 + 1) % kNumHandGestures);
    const auto expression = static_cast<FaceExpression>((i * 3 + 2) % kNumFaceExpressions);
    const Side side = sides[(i / kNumBodyActions) % 2];
    const int phrase = i % kPhrasesPerLabel;
    const std::string body = expand_phrase(body_action_phrase(action, phrase),
                                           body_action_has_side(action) ? side : Side::kNone);
    const std::string hand = expand_phrase(hand_gesture_phrase(gesture, phrase), sides[i % 2]);
    const std::string face = expand_phrase(face_expression_phrase(expression, phrase), Side::kNone);
    prompts.push_back(std::string(subjects[i % 3]) + " " + body + ", " + hand + " and " + face);
  }
  return prompts;
}

Result<AccuracyReport> measure_accuracy(const model::Model& float_model,
                                        const model::Model& int8_model,
                                        const AccuracyOptions& options) {
  if (options.prompts.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "accuracy report: no prompts");
  }
  const auto start = std::chrono::steady_clock::now();
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<MotionModel> float_motion,
                        MotionModel::prepare(float_model));
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<MotionModel> int8_motion, MotionModel::prepare(int8_model));
  AccuracyReport report;
  for (const gpt::BranchLayers& b : float_motion->gpt().branches()) {
    report.branches.push_back(BranchAccuracy{b.name});
  }
  SqnrObserver sqnr(float_motion->gpt(), int8_motion->gpt());
  const char* part_names[session::kParts] = {"body", "hand", "face"};
  std::unique_ptr<ConvSqnrObserver> conv_sqnr[session::kParts];
  for (int p = 0; p < session::kParts; ++p) {
    const vq::DecoderModel* d = int8_motion->decoder(static_cast<Part>(p));
    if (d != nullptr && float_motion->decoder(static_cast<Part>(p)) != nullptr)
      conv_sqnr[p] = std::make_unique<ConvSqnrObserver>(*d, part_names[p]);
  }
  Sums sums[session::kParts];
  const bool posable = float_motion->has_skeleton();
  if (!posable) report.decoder_note = "the model records no canonical skeleton";
  // Both files' decoders on the same tokens; only the parts that have tokens are scored.
  const auto compare_decoders = [&](const Greedy& tokens) -> Status {
    ConvSqnrObserver* observers[session::kParts];
    for (int p = 0; p < session::kParts; ++p) observers[p] = conv_sqnr[p].get();
    T2MX_ASSIGN_OR_RETURN(auto f, motion_of(*float_motion, tokens, observers));
    T2MX_ASSIGN_OR_RETURN(auto q, motion_of(*int8_motion, tokens, nullptr));
    for (std::size_t t = 0; t < f.size() && t < q.size(); ++t) {
      motion::PosedJoints pf, pq;
      motion::pose_frame_joints(float_motion->skeleton(), f[t], &pf);
      motion::pose_frame_joints(int8_motion->skeleton(), q[t], &pq);
      Sums frame[session::kParts];
      accumulate(pf, pq, f[t], q[t], frame);
      for (int p = 0; p < session::kParts; ++p) {
        if (!tokens.tokens[p].empty()) add(frame[p], &sums[p]);
      }
    }
    return Status::success();
  };
  const bool on_validation = !options.validation_motions.empty();
  for (const std::string& prompt : options.prompts) {
    Greedy greedy;
    T2MX_RETURN_IF_ERROR(compare_prompt(float_motion->gpt(), int8_motion->gpt(), prompt,
                                        options.first_steps, &sqnr, &report, &greedy)
                             .with_context("prompt '%s'", prompt.c_str()));
    ++report.prompts;
    if (!options.decoders || !posable || on_validation || greedy.tokens[0].empty()) continue;
    T2MX_RETURN_IF_ERROR(compare_decoders(greedy));
  }
  if (options.decoders && posable && on_validation) {
    for (std::size_t i = 0; i < options.validation_motions.size(); ++i) {
      Greedy motion;
      for (int p = 0; p < session::kParts; ++p) {
        motion.tokens[p] = options.validation_motions[i][static_cast<std::size_t>(p)];
      }
      if (motion.tokens[0].empty()) continue;  // assembled on its body
      T2MX_RETURN_IF_ERROR(compare_decoders(motion).with_context("validation motion %zu", i));
      ++report.decoder_motions;
    }
    report.decoder_source = options.validation_source;
  } else if (options.decoders && posable) {
    report.decoder_source = "the float model's greedy tokens of the prompts";
  }
  report.layers = sqnr.results();
  for (const auto& c : conv_sqnr) {
    if (c != nullptr && options.decoders) c->append_results(&report.layers);
  }
  for (BranchAccuracy& b : report.branches) {
    if (b.positions_first > 0) b.kl_first /= b.positions_first;
    if (b.positions_all > 0) b.kl_all /= b.positions_all;
  }
  const char* names[session::kParts] = {"body", "hand", "face"};
  if (!options.decoders) report.decoder_note = "not asked for";
  for (int p = 0; p < session::kParts && posable && options.decoders; ++p) {
    if (float_motion->decoder(static_cast<Part>(p)) == nullptr) continue;
    const Sums& s = sums[p];
    DecoderAccuracy d;
    d.modality = names[p];
    d.frames = s.frames;
    if (p < 2 && s.positions > 0) d.mpjpe_mm = s.position / static_cast<double>(s.positions);
    if (p == 0 && s.frames > 0) d.root_error_mm = s.root / s.frames;
    if (s.rotations > 0) d.rotation_deg = s.rotation / static_cast<double>(s.rotations);
    if (p == 2 && s.expressions > 0) {
      d.expression_rms = std::sqrt(s.expression / static_cast<double>(s.expressions));
    }
    report.decoders.push_back(d);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

namespace {
std::string number(double v, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}
double share(int part, int whole) {
  return whole > 0 ? static_cast<double>(part) / whole : 0.0;
}
}  // namespace

double mean_agreement_first(const AccuracyReport& r) {
  double sum = 0.0;
  for (const BranchAccuracy& b : r.branches) sum += share(b.agree_first, b.positions_first);
  return r.branches.empty() ? 0.0 : sum / r.branches.size();
}

double mean_agreement_whole(const AccuracyReport& r) {
  double sum = 0.0;
  for (const BranchAccuracy& b : r.branches) sum += share(b.agree_all, b.positions_all);
  return r.branches.empty() ? 0.0 : sum / r.branches.size();
}

double min_layer_sqnr(const AccuracyReport& r) {
  double lowest = INFINITY;
  for (const LayerSqnr& l : r.layers) {
    if (l.int8 && l.values > 0) lowest = std::min(lowest, l.sqnr_db);
  }
  return lowest;
}

std::string accuracy_json(const AccuracyReport& r, std::size_t file_bytes,
                          double conversion_seconds) {
  using exporter::json_string;
  std::string candidates = "[";
  for (const CalibrationCandidate& c : r.calibration) {
    if (candidates.size() > 1) candidates += ",";
    candidates += "{\"scope\":" + json_string(c.scope) + ",\"method\":" + json_string(c.method) +
                  ",\"static_layers\":" + std::to_string(c.static_layers) +
                  ",\"greedy_agreement_first_16\":" + number(c.agreement_first) +
                  ",\"greedy_agreement_whole\":" + number(c.agreement_whole) + ",\"min_sqnr_db\":" +
                  (std::isfinite(c.min_sqnr_db) ? number(c.min_sqnr_db) : "null") +
                  ",\"decoder_error_mm\":" +
                  (c.decoder_error_mm < 0 ? std::string("null") : number(c.decoder_error_mm)) +
                  ",\"chosen\":" + (c.chosen ? "true" : "false") + "}";
  }
  candidates += "]";
  std::string branches = "[";
  for (const BranchAccuracy& b : r.branches) {
    if (branches.size() > 1) branches += ",";
    branches += "{\"name\":" + json_string(b.name) + ",\"greedy_agreement_first_16\":" +
                number(share(b.agree_first, b.positions_first)) +
                ",\"greedy_agreement_whole\":" + number(share(b.agree_all, b.positions_all)) +
                ",\"positions_first_16\":" + std::to_string(b.positions_first) +
                ",\"positions_whole\":" + std::to_string(b.positions_all) +
                ",\"kl_first_16\":" + number(b.kl_first) + ",\"kl_whole\":" + number(b.kl_all);
    if (b.sequences > 0) {
      branches +=
          ",\"free_running_sequences_equal\":" + number(share(b.sequences_equal, b.sequences));
    }
    branches += "}";
  }
  branches += "]";
  std::string decoders = "[";
  for (const DecoderAccuracy& d : r.decoders) {
    if (decoders.size() > 1) decoders += ",";
    decoders += "{\"modality\":" + json_string(d.modality) +
                ",\"frames\":" + std::to_string(d.frames) +
                ",\"mpjpe_mm\":" + (d.mpjpe_mm < 0 ? std::string("null") : number(d.mpjpe_mm)) +
                ",\"root_error_mm\":" +
                (d.root_error_mm < 0 ? std::string("null") : number(d.root_error_mm)) +
                ",\"rotation_error_deg\":" + number(d.rotation_deg) + ",\"expression_rms\":" +
                (d.expression_rms < 0 ? std::string("null") : number(d.expression_rms)) + "}";
  }
  decoders += "]";
  std::string layers = "[";
  for (const LayerSqnr& l : r.layers) {
    if (layers.size() > 1) layers += ",";
    const bool kept =
        std::find(r.kept_float.begin(), r.kept_float.end(), l.path) != r.kept_float.end();
    layers +=
        "{\"path\":" + json_string(l.path) + ",\"int8\":" + (l.int8 ? "true" : "false") +
        ",\"sqnr_db\":" + (l.int8 && std::isfinite(l.sqnr_db) ? number(l.sqnr_db) : "null") +
        ",\"values\":" + std::to_string(l.values) + ",\"alone_agreement_first_16\":" +
        (l.alone_agreement_first < 0 ? std::string("null") : number(l.alone_agreement_first)) +
        ",\"kept_float\":" + (kept ? "true" : "false") + "}";
  }
  layers += "]";
  std::string kept = "[";
  for (const std::string& k : r.kept_float) kept += (kept.size() > 1 ? "," : "") + json_string(k);
  kept += "]";
  return "{\"float_side\":\"the same run converted --fp32, run by the runtime\",\"prompts\":" +
         std::to_string(r.prompts) + ",\"branches\":" + branches +
         ",\"min_sqnr_db\":" + number(r.min_sqnr_db) + ",\"kept_float\":" + kept +
         ",\"layers\":" + layers + ",\"decoders\":" + decoders +
         ",\"decoder_note\":" + json_string(r.decoder_note) +
         ",\"decoder_source\":" + json_string(r.decoder_source) +
         ",\"decoder_motions\":" + std::to_string(r.decoder_motions) +
         ",\"activations\":" + json_string(r.activations) +
         ",\"calibration_source\":" + json_string(r.calibration_source) +
         ",\"calibration_candidates\":" + candidates +
         ",\"file_bytes\":" + std::to_string(file_bytes) +
         ",\"conversion_seconds\":" + number(conversion_seconds, "%.3f") +
         ",\"report_seconds\":" + number(r.seconds, "%.3f") + "}\n";
}

std::string accuracy_table(const AccuracyReport& r, std::size_t file_bytes,
                           double conversion_seconds) {
  std::string out =
      "int8 vs float over " + std::to_string(r.prompts) + " prompts (float: --fp32)\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %14s %14s %12s %12s %14s\n", "branch", "agree first16",
                "agree whole", "KL first16", "KL whole", "same motion");
  out += line;
  for (const BranchAccuracy& b : r.branches) {
    const std::string same =
        b.sequences > 0 ? number(100.0 * share(b.sequences_equal, b.sequences), "%.1f %%") : "";
    std::snprintf(line, sizeof line, "%-8s %12.1f %% %12.1f %% %12.4g %12.4g %14s\n",
                  b.name.c_str(), 100.0 * share(b.agree_first, b.positions_first),
                  100.0 * share(b.agree_all, b.positions_all), b.kl_first, b.kl_all, same.c_str());
    out += line;
  }
  if (!r.calibration.empty()) {
    out += "activations: " + r.activations + ", calibrated on " + r.calibration_source + "\n";
    std::snprintf(line, sizeof line, "  %-12s %14s %14s %14s %12s\n", "candidate", "static layers",
                  "agree first16", "agree whole", "min SQNR");
    out += line;
    for (const CalibrationCandidate& c : r.calibration) {
      if (c.scope == "decoders") {
        std::snprintf(line, sizeof line, "  decoders %-8s %6d convs   body+hand MPJPE %8.3f mm%s\n",
                      c.method.c_str(), c.static_layers, c.decoder_error_mm,
                      c.chosen ? "  (chosen)" : "");
        out += line;
        continue;
      }
      std::snprintf(line, sizeof line, "  %-12s %14d %12.2f %% %12.2f %% %9.1f dB%s\n",
                    c.method.c_str(), c.static_layers, 100.0 * c.agreement_first,
                    100.0 * c.agreement_whole, c.min_sqnr_db, c.chosen ? "  (chosen)" : "");
      out += line;
    }
  }
  // The layers int8 costs most: the five lowest SQNRs.
  std::vector<const LayerSqnr*> measured;
  for (const LayerSqnr& l : r.layers) {
    if (l.int8 && l.values > 0) measured.push_back(&l);
  }
  std::sort(measured.begin(), measured.end(),
            [](const LayerSqnr* a, const LayerSqnr* b) { return a->sqnr_db < b->sqnr_db; });
  if (!measured.empty()) {
    std::snprintf(line, sizeof line, "lowest per-layer SQNR (of %zu int8 layers):\n",
                  measured.size());
    out += line;
  }
  for (std::size_t i = 0; i < measured.size() && i < 5; ++i) {
    std::snprintf(line, sizeof line, "  %-44s %8.1f dB\n", measured[i]->path.c_str(),
                  measured[i]->sqnr_db);
    out += line;
  }
  // --sensitivity: the layers whose int8 alone costs the most agreement.
  std::vector<const LayerSqnr*> alone;
  for (const LayerSqnr& l : r.layers) {
    if (l.alone_agreement_first >= 0) alone.push_back(&l);
  }
  std::sort(alone.begin(), alone.end(), [](const LayerSqnr* a, const LayerSqnr* b) {
    return a->alone_agreement_first < b->alone_agreement_first;
  });
  if (!alone.empty()) {
    std::snprintf(line, sizeof line,
                  "end-to-end, one layer int8 alone (agreement first16; of %zu layers):\n",
                  alone.size());
    out += line;
  }
  for (std::size_t i = 0; i < alone.size() && i < 5; ++i) {
    std::snprintf(line, sizeof line, "  %-44s %8.2f %%\n", alone[i]->path.c_str(),
                  100.0 * alone[i]->alone_agreement_first);
    out += line;
  }
  std::snprintf(line, sizeof line, "kept float (SQNR < %.1f dB): %zu layer(s)\n", r.min_sqnr_db,
                r.kept_float.size());
  out += line;
  for (const std::string& k : r.kept_float) out += "  " + k + "\n";
  if (!r.decoders.empty()) out += "decoders on " + r.decoder_source + "\n";
  if (!r.decoders.empty()) {
    std::snprintf(line, sizeof line, "%-8s %8s %12s %14s %14s %14s\n", "decoder", "frames",
                  "MPJPE mm", "root mm", "rotation deg", "expression rms");
    out += line;
  }
  for (const DecoderAccuracy& d : r.decoders) {
    const std::string mpjpe = d.mpjpe_mm < 0 ? "-" : number(d.mpjpe_mm, "%.3f");
    const std::string expression = d.expression_rms < 0 ? "-" : number(d.expression_rms, "%.4f");
    const std::string root = d.root_error_mm < 0 ? "-" : number(d.root_error_mm, "%.3f");
    std::snprintf(line, sizeof line, "%-8s %8d %12s %14s %14.3f %14s\n", d.modality.c_str(),
                  d.frames, mpjpe.c_str(), root.c_str(), d.rotation_deg, expression.c_str());
    out += line;
  }
  if (!r.decoder_note.empty()) out += "decoders not measured: " + r.decoder_note + "\n";
  std::snprintf(line, sizeof line, "file %zu bytes, converted in %.1f s, report %.1f s\n",
                file_bytes, conversion_seconds, r.seconds);
  out += line;
  return out;
}

}  // namespace t2mx::converter
