// Named configurations and the key=value (de)serialiser of ModelConfig. One field table
// (visit_fields) drives both directions, so a field added to a struct is written and read once.
#include "training/models/model_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace t2mx::models {
namespace {

const char* padding_name(ConvPadding padding) {
  return padding == ConvPadding::kCausal ? "causal" : "symmetric";
}
const char* one_hot_name(ConsistencyOneHot one_hot) {
  return one_hot == ConsistencyOneHot::kGroundTruth ? "ground_truth" : "predicted_argmax";
}

// Calls visit(key, field) for every field of `config`, in the order they are written.
template <class Visitor>
void visit_fields(ModelConfig& c, Visitor&& visit) {
  visit("name", c.name);
  visit("fps", c.fps);
  const char* vq_names[3] = {"body", "hand", "face"};
  VqConfig* vqs[3] = {&c.body, &c.hand, &c.face};
  for (int i = 0; i < 3; ++i) {
    const std::string p = std::string(vq_names[i]) + ".";
    VqConfig& v = *vqs[i];
    visit(p + "input_dim", v.input_dim);
    visit(p + "width", v.width);
    visit(p + "code_dim", v.code_dim);
    visit(p + "codebook_size", v.codebook_size);
    visit(p + "down_t", v.down_t);
    visit(p + "depth", v.depth);
    visit(p + "dilation_growth", v.dilation_growth);
    visit(p + "padding", v.padding);
    visit(p + "causal_right_pad", v.causal_right_pad);
    visit(p + "ema_decay", v.ema_decay);
    visit(p + "commit_beta", v.commit_beta);
    visit(p + "velocity_alpha", v.velocity_alpha);
    visit(p + "velocity_begin", v.velocity_begin);
    visit(p + "velocity_end", v.velocity_end);
  }
  visit("text.vocab_size", c.text.vocab_size);
  visit("text.context_length", c.text.context_length);
  visit("text.width", c.text.width);
  visit("text.layers", c.text.layers);
  visit("text.heads", c.text.heads);
  visit("text.output_dim", c.text.output_dim);
  visit("text.trainable", c.text.trainable);
  GptConfig& g = c.gpt;
  visit("gpt.codebook_size", g.codebook_size);
  visit("gpt.code_dim", g.code_dim);
  visit("gpt.condition_dim", g.condition_dim);
  visit("gpt.embed_dim", g.embed_dim);
  visit("gpt.heads", g.heads);
  visit("gpt.base_layers", g.base_layers);
  visit("gpt.branch_layers", g.branch_layers);
  visit("gpt.block_size", g.block_size);
  visit("gpt.ff_multiplier", g.ff_multiplier);
  visit("gpt.dropout", g.dropout);
  visit("gpt.plain_token_embedding", g.plain_token_embedding);
  visit("gpt.hand_branch", g.hand_branch);
  visit("gpt.face_branch", g.face_branch);
  visit("gpt.eta_hand", g.eta_hand);
  visit("gpt.eta_face", g.eta_face);
  visit("gpt.pkeep", g.pkeep);
  ConsistencyConfig& k = c.consistency;
  visit("consistency.enabled", k.enabled);
  visit("consistency.hidden_dim", k.hidden_dim);
  visit("consistency.bidirectional", k.bidirectional);
  visit("consistency.feature_dim", k.feature_dim);
  visit("consistency.temperature", k.temperature);
  visit("consistency.lambda_body_hand", k.lambda_body_hand);
  visit("consistency.lambda_body_face", k.lambda_body_face);
  visit("consistency.lambda_hand_face", k.lambda_hand_face);
  visit("consistency.one_hot", k.one_hot);
  OptimConfig& o = c.optim;
  visit("optim.batch_size", o.batch_size);
  visit("optim.learning_rate", o.learning_rate);
  visit("optim.beta1", o.beta1);
  visit("optim.beta2", o.beta2);
  visit("optim.weight_decay", o.weight_decay);
  visit("optim.warmup_steps", o.warmup_steps);
  visit("optim.lr_step_every", o.lr_step_every);
  visit("optim.lr_step_gamma", o.lr_step_gamma);
  visit("optim.window_frames", o.window_frames);
  visit("optim.vq_steps", o.vq_steps);
  visit("optim.text_steps", o.text_steps);
  visit("optim.gpt_steps", o.gpt_steps);
}

struct FieldWriter {
  std::string* out;
  void line(const std::string& key, const std::string& value) { *out += key + "=" + value + "\n"; }
  void operator()(const std::string& key, std::string& v) { line(key, v); }
  void operator()(const std::string& key, int& v) { line(key, std::to_string(v)); }
  void operator()(const std::string& key, bool& v) { line(key, v ? "true" : "false"); }
  void operator()(const std::string& key, float& v) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.9g", static_cast<double>(v));  // exact round trip
    line(key, buffer);
  }
  void operator()(const std::string& key, ConvPadding& v) { line(key, padding_name(v)); }
  void operator()(const std::string& key, ConsistencyOneHot& v) { line(key, one_hot_name(v)); }
};

// Parses one value into the field whose key matches; records whether it matched and any error.
struct FieldReader {
  std::string_view key;
  std::string value;
  bool matched = false;
  Status status;

  void fail(const char* what) {
    status = Status::error(StatusCode::kInvalidArgument, "config key '%.*s': %s '%s'",
                           static_cast<int>(key.size()), key.data(), what, value.c_str());
  }
  bool take(const std::string& k) {
    if (matched || k != key) return false;
    matched = true;
    return true;
  }
  void operator()(const std::string& k, std::string& v) {
    if (take(k)) v = value;
  }
  void operator()(const std::string& k, int& v) {
    if (!take(k)) return;
    char* end = nullptr;
    errno = 0;
    const long parsed = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno != 0 || parsed < -2147483647L ||
        parsed > 2147483647L) {
      return fail("not an integer:");
    }
    v = static_cast<int>(parsed);
  }
  void operator()(const std::string& k, float& v) {
    if (!take(k)) return;
    char* end = nullptr;
    const float parsed = std::strtof(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(parsed)) return fail("not a number:");
    v = parsed;
  }
  void operator()(const std::string& k, bool& v) {
    if (!take(k)) return;
    if (value == "true" || value == "1") {
      v = true;
    } else if (value == "false" || value == "0") {
      v = false;
    } else {
      fail("not a boolean:");
    }
  }
  void operator()(const std::string& k, ConvPadding& v) {
    if (!take(k)) return;
    if (value == "symmetric") {
      v = ConvPadding::kSymmetric;
    } else if (value == "causal") {
      v = ConvPadding::kCausal;
    } else {
      fail("expected symmetric or causal, got");
    }
  }
  void operator()(const std::string& k, ConsistencyOneHot& v) {
    if (!take(k)) return;
    if (value == "predicted_argmax") {
      v = ConsistencyOneHot::kPredictedArgmax;
    } else if (value == "ground_truth") {
      v = ConsistencyOneHot::kGroundTruth;
    } else {
      fail("expected predicted_argmax or ground_truth, got");
    }
  }
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

VqConfig expert(int input_dim, float velocity_alpha) {
  VqConfig v;
  v.input_dim = input_dim;
  v.velocity_alpha = velocity_alpha;
  if (velocity_alpha == 0.0f) v.velocity_begin = v.velocity_end = 0;
  return v;
}

Status check_positive(const char* key, int value) {
  if (value > 0) return Status::success();
  return Status::error(StatusCode::kInvalidArgument, "config key '%s' must be > 0, is %d", key,
                       value);
}

}  // namespace

const char* modality_name(Modality modality) {
  switch (modality) {
    case Modality::kBody:
      return "body";
    case Modality::kHand:
      return "hand";
    case Modality::kFace:
      return "face";
  }
  return "unknown";
}

const VqConfig& ModelConfig::vq(Modality modality) const {
  return modality == Modality::kBody ? body : modality == Modality::kHand ? hand : face;
}
VqConfig& ModelConfig::vq(Modality modality) {
  return modality == Modality::kBody ? body : modality == Modality::kHand ? hand : face;
}

ModelConfig paper_config() {
  ModelConfig c;
  c.name = "paper";
  c.body = expert(260, 0.5f);
  c.hand = expert(180, 0.0f);
  c.face = expert(56, 0.0f);
  // Defaults of GptConfig, TextEncoderConfig, ConsistencyConfig and OptimConfig are the paper's:
  // 128 tokens + END as targets, so condition + 128 inputs = 129 positions.
  return c;
}

ModelConfig small_config() {
  ModelConfig c = paper_config();
  c.name = "small";
  for (VqConfig* v : {&c.body, &c.hand, &c.face}) {
    v->width = 64;
    v->code_dim = 64;
    v->codebook_size = 256;
    v->depth = 2;
  }
  c.text.width = 128;
  c.text.layers = 3;
  c.text.heads = 4;
  c.text.output_dim = 128;
  c.text.trainable = true;  // trained jointly with the GPT (no CLIP weights are bundled)
  c.gpt.codebook_size = 256;
  c.gpt.code_dim = 64;
  c.gpt.condition_dim = 128;
  c.gpt.embed_dim = 128;
  c.gpt.heads = 4;
  c.gpt.base_layers = 2;
  c.gpt.branch_layers = 1;
  c.gpt.block_size = 65;  // 64 tokens = 256 frames = 8.5 s at 30 fps
  c.consistency.hidden_dim = 64;
  c.consistency.feature_dim = 64;
  // One direction: the GRUs are most of the step time on a CPU (models_step_benchmark:
  // small/text_gpt_consistency against small_one_direction), and e_t then compares what each
  // branch has produced up to t, which is what streaming can check.
  c.consistency.bidirectional = false;
  c.optim.batch_size = 32;
  c.optim.learning_rate = 5e-4f;
  c.optim.warmup_steps = 200;
  c.optim.lr_step_every = 3000;
  c.optim.lr_step_gamma = 0.1f;
  // The ~30-minute budget on 2 cores (see training/train/README.md for the measured run).
  c.optim.vq_steps = 2000;
  c.optim.text_steps = 600;
  c.optim.gpt_steps = 3500;
  return c;
}

ModelConfig humanml3d_config() {
  ModelConfig c = paper_config();
  c.name = "humanml3d";
  c.fps = 20.0f;
  c.body = expert(263, 0.5f);
  c.body.velocity_begin = 4;  // T2M-GPT's "velocity" loss: the local position block of 21 joints
  c.body.velocity_end = 4 + 21 * 3;
  c.gpt.embed_dim = 1024;
  c.gpt.heads = 16;
  c.gpt.base_layers = 9;
  c.gpt.branch_layers = 9;
  c.gpt.block_size = 51;
  c.gpt.plain_token_embedding = true;
  c.gpt.hand_branch = false;
  c.gpt.face_branch = false;
  c.consistency.enabled = false;  // one modality: no pair to be consistent with
  c.optim.batch_size = 128;
  c.optim.beta1 = 0.5f;
  c.optim.beta2 = 0.9f;  // T2M-GPT's GPT optimiser
  return c;
}

Result<ModelConfig> named_config(std::string_view name) {
  if (name == "paper") return paper_config();
  if (name == "small") return small_config();
  if (name == "humanml3d") return humanml3d_config();
  return Status::error(StatusCode::kInvalidArgument,
                       "config name '%.*s' unknown (paper, small, humanml3d)",
                       static_cast<int>(name.size()), name.data());
}

std::string config_to_text(const ModelConfig& config) {
  ModelConfig copy = config;
  std::string out = "# t2mx model config\n";
  visit_fields(copy, FieldWriter{&out});
  return out;
}

Result<ModelConfig> config_from_text(std::string_view text) {
  ModelConfig config = paper_config();
  int line_number = 0;
  while (!text.empty()) {
    const size_t newline = text.find('\n');
    std::string_view line = trim(text.substr(0, newline));
    text = newline == std::string_view::npos ? std::string_view() : text.substr(newline + 1);
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      return Status::error(StatusCode::kInvalidArgument, "config line %d: no '=' in '%.*s'",
                           line_number, static_cast<int>(line.size()), line.data());
    }
    FieldReader reader;
    reader.key = trim(line.substr(0, equals));
    reader.value = std::string(trim(line.substr(equals + 1)));
    visit_fields(config, reader);
    if (!reader.matched) {
      return Status::error(StatusCode::kInvalidArgument, "config line %d: unknown key '%.*s'",
                           line_number, static_cast<int>(reader.key.size()), reader.key.data());
    }
    T2MX_RETURN_IF_ERROR(reader.status);
  }
  return config;
}

Status validate_config(const ModelConfig& c) {
  const char* names[3] = {"body", "hand", "face"};
  const VqConfig* vqs[3] = {&c.body, &c.hand, &c.face};
  for (int i = 0; i < 3; ++i) {
    const VqConfig& v = *vqs[i];
    const std::string p = names[i];
    T2MX_RETURN_IF_ERROR(check_positive((p + ".input_dim").c_str(), v.input_dim));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".width").c_str(), v.width));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".code_dim").c_str(), v.code_dim));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".codebook_size").c_str(), v.codebook_size));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".depth").c_str(), v.depth));
    T2MX_RETURN_IF_ERROR(check_positive((p + ".dilation_growth").c_str(), v.dilation_growth));
    if (v.down_t < 0 || v.causal_right_pad < 0) {
      return Status::error(StatusCode::kInvalidArgument, "config key '%s.%s' must be >= 0",
                           names[i], v.down_t < 0 ? "down_t" : "causal_right_pad");
    }
    if (v.velocity_begin < 0 || v.velocity_end < v.velocity_begin || v.velocity_end > v.input_dim) {
      return Status::error(StatusCode::kInvalidArgument,
                           "config key '%s.velocity_begin/end' [%d, %d) outside [0, %d)", names[i],
                           v.velocity_begin, v.velocity_end, v.input_dim);
    }
  }
  T2MX_RETURN_IF_ERROR(check_positive("text.width", c.text.width));
  T2MX_RETURN_IF_ERROR(check_positive("text.heads", c.text.heads));
  T2MX_RETURN_IF_ERROR(check_positive("text.layers", c.text.layers));
  if (c.text.width % c.text.heads != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'text.heads' (%d) must divide text.width (%d)", c.text.heads,
                         c.text.width);
  }
  T2MX_RETURN_IF_ERROR(check_positive("gpt.embed_dim", c.gpt.embed_dim));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.heads", c.gpt.heads));
  T2MX_RETURN_IF_ERROR(check_positive("gpt.block_size", c.gpt.block_size));
  T2MX_RETURN_IF_ERROR(check_positive("optim.vq_steps", c.optim.vq_steps));
  T2MX_RETURN_IF_ERROR(check_positive("optim.text_steps", c.optim.text_steps));
  T2MX_RETURN_IF_ERROR(check_positive("optim.gpt_steps", c.optim.gpt_steps));
  if (c.gpt.embed_dim % c.gpt.heads != 0 || c.gpt.embed_dim % 2 != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.heads' (%d) must divide gpt.embed_dim (%d, even)",
                         c.gpt.heads, c.gpt.embed_dim);
  }
  if (c.gpt.codebook_size != c.body.codebook_size || c.gpt.code_dim != c.body.code_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.codebook_size/code_dim' (%d x %d) must equal the body "
                         "codebook (%d x %d)",
                         c.gpt.codebook_size, c.gpt.code_dim, c.body.codebook_size,
                         c.body.code_dim);
  }
  if (c.hand.codebook_size != c.gpt.codebook_size || c.face.codebook_size != c.gpt.codebook_size) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'hand/face.codebook_size' must equal gpt.codebook_size (%d): "
                         "every branch predicts K + 1 classes",
                         c.gpt.codebook_size);
  }
  if (c.gpt.condition_dim != c.text.output_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'gpt.condition_dim' (%d) must equal text.output_dim (%d)",
                         c.gpt.condition_dim, c.text.output_dim);
  }
  if (c.gpt.pkeep < 0.0f || c.gpt.pkeep > 1.0f) {
    return Status::error(StatusCode::kInvalidArgument, "config key 'gpt.pkeep' outside [0, 1]");
  }
  if (c.consistency.temperature <= 0.0f) {
    return Status::error(StatusCode::kInvalidArgument,
                         "config key 'consistency.temperature' must be > 0");
  }
  return Status::success();
}

}  // namespace t2mx::models
