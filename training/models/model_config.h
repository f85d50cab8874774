// The configuration of every T2M-X model (three VQ-VAE experts, the CLIP-style text encoder, the
// multi-indexing GPT, the consistency extractors) and of their optimiser, as plain structs, with
// named constructors for the `paper`, `small` and `humanml3d` configurations and a key=value text
// form so a checkpoint can store the config it was trained with.
//
// Torch-free on purpose: tools that only read or print a config (and the tests of this file) do
// not pay for LibTorch headers. Values are copied freely; nothing here owns external resources.
#pragma once

#include <string>
#include <string_view>

#include "runtime/core/result.h"

namespace t2mx::models {

enum class Modality { kBody = 0, kHand = 1, kFace = 2 };
const char* modality_name(Modality modality);  // "body", "hand", "face"

// How the VQ-VAE convolutions pad time. kSymmetric is T2M-GPT's (padding = (k-1)*d/2 each side,
// so the decoder looks far ahead: vq_lookahead.h). kCausal moves the padding to the left, keeping
// at most `VqConfig::causal_right_pad` frames (at that layer's rate) on the right: 0 = strictly
// causal.
enum class ConvPadding { kSymmetric = 0, kCausal = 1 };

// One VQ-VAE expert (paper §3.1; T2M-GPT's encoder/decoder, REFERENCE.md).
struct VqConfig {
  int input_dim = 260;      // body 260, hand 180, face 56, HumanML3D 263
  int width = 512;          // channels of every hidden convolution
  int code_dim = 512;       // d: codebook vector size (= encoder output channels)
  int codebook_size = 512;  // K
  int down_t = 2;           // number of stride-2 stages: temporal downsampling 2^down_t
  int depth = 3;            // residual blocks per Resnet1D
  int dilation_growth = 3;  // dilations growth^(depth-1) ... growth^0 = 9, 3, 1
  ConvPadding padding = ConvPadding::kSymmetric;
  int causal_right_pad = 0;     // kCausal only: right padding kept per convolution, in frames
  float ema_decay = 0.99f;      // mu of the EMA codebook update
  float commit_beta = 0.02f;    // beta of eq. (2)
  float velocity_alpha = 0.5f;  // alpha of eq. (3): 0.5 body, 0 hand and face
  // The feature block the alpha term compares (eq. 3's V(M)): our body layout's velocity block
  // [67, 130); HumanML3D uses T2M-GPT's choice, the position block [4, 67).
  int velocity_begin = 67;
  int velocity_end = 130;
};

// CLIP's text transformer (ViT-B/32 text tower by default).
struct TextEncoderConfig {
  int vocab_size = 49408;
  int context_length = 77;
  int width = 512;
  int layers = 12;
  int heads = 8;
  int output_dim = 512;    // text_projection columns: the condition feature size
  bool trainable = false;  // false: frozen (real CLIP weights); true: trained jointly with the GPT
  // A trainable encoder's text stage aligns it with every part the GPT generates (body, and the
  // hand and face where their branches are), not the body alone (train/text_stage.h).
  bool align_all_parts = true;
};

// The multi-indexing GPT (paper §3.2) or, with no hand/face branch, T2M-GPT's single-branch model.
struct GptConfig {
  int codebook_size = 512;  // K: token ids 0..K-1 are codes, K = END, K+1 = PAD
  int code_dim = 512;       // body codebook vector size (input of the codebook projection)
  int condition_dim = 512;  // text feature size (TextEncoderConfig::output_dim)
  int embed_dim = 512;
  int heads = 16;
  int base_layers = 9;
  int branch_layers = 9;
  int block_size = 129;  // positions: condition + at most block_size - 1 tokens
  int ff_multiplier = 4;
  float dropout = 0.1f;
  // true: T2M-GPT's `tok_emb` table; false: the paper's frozen-codebook projection.
  bool plain_token_embedding = false;
  bool hand_branch = true;
  bool face_branch = true;
  float eta_hand = 1.0f;  // eta_1 of eq. (4)
  float eta_face = 1.0f;  // eta_2 of eq. (4)
  float pkeep = 0.5f;     // probability an input code is kept (T2M-GPT's corruption)
};

// Which token a consistency extractor one-hot encodes (its other input is the branch softmax).
enum class ConsistencyOneHot { kPredictedArgmax = 0, kGroundTruth = 1 };

// Consistency learning in joint space (paper §3.3, eq. 6-7).
struct ConsistencyConfig {
  bool enabled = true;
  int hidden_dim = 512;  // GRU hidden size (each direction)
  // Both directions: e_t sees the whole sequence. One (forward) direction: e_t sees tokens <= t,
  // half the sequential GRU steps (the GRUs are most of a small config's step time).
  bool bidirectional = true;
  int feature_dim = 512;     // e_t size
  float temperature = 0.1f;  // symmetric InfoNCE over the batch
  float lambda_body_hand = 1.0f;
  float lambda_body_face = 1.0f;
  float lambda_hand_face = 1.0f;
  ConsistencyOneHot one_hot = ConsistencyOneHot::kPredictedArgmax;
  // Steps of pre-training the extractors alone on ground-truth token triples (each branch's
  // probabilities the one-hot of its true tokens) before the GPT trains; 0: none, the
  // extractors start random and learn with the GPT.
  int pretrain_steps = 0;
  // Whether the extractors keep learning with the GPT (with pretrain_steps: "pre-trained then
  // fine-tuned"; false: "pre-trained then frozen", so InfoNCE can only fall by making the
  // branches agree, not by the extractors learning which sample is which).
  bool finetune = true;
};

// The optimiser of one training stage: AdamW, a linear warm-up over `warmup_steps`, then a step
// schedule (lr *= lr_step_gamma every lr_step_every steps; 0 = no decay), for `steps` optimizer
// steps when --steps is not given. Each stage has its own (paper §5.1: the experts use AdamW at
// lr 1e-4; T2M-GPT's VQ-VAE uses betas 0.9/0.99, its GPT its own), so one stage's settings never
// leak into another's.
struct StageOptimConfig {
  float learning_rate = 2e-4f;
  float beta1 = 0.5f;
  float beta2 = 0.99f;
  float weight_decay = 0.0f;
  int warmup_steps = 1000;
  int lr_step_every = 100000;
  float lr_step_gamma = 0.05f;
  int steps = 300000;
};

// The training stages that have an optimiser (and a config section optim.<name>.*).
enum class TrainingStageKind { kVq = 0, kText = 1, kGpt = 2 };
const char* training_stage_kind_name(TrainingStageKind stage);  // "vq", "text", "gpt"

struct OptimConfig {
  int batch_size = 256;    // every stage
  int window_frames = 64;  // VQ and text training crop length (frames)
  StageOptimConfig vq;     // each VQ-VAE expert
  StageOptimConfig text;   // trainable text encoders only
  StageOptimConfig gpt;    // the multi-indexing GPT (+ consistency extractors)

  const StageOptimConfig& stage(TrainingStageKind kind) const;
  StageOptimConfig& stage(TrainingStageKind kind);
};

struct ModelConfig {
  std::string name;  // "paper", "small", "humanml3d" or a user's own
  float fps = 30.0f;
  VqConfig body;
  VqConfig hand;
  VqConfig face;
  TextEncoderConfig text;
  GptConfig gpt;
  ConsistencyConfig consistency;
  OptimConfig optim;

  const VqConfig& vq(Modality modality) const;
  VqConfig& vq(Modality modality);
};

// The paper's configuration (§4, §5.1): codebook 512x512, downsampling 4, GPT 9 + 9 per branch,
// hidden 512, 16 heads, at most 128 tokens, batch 256; experts AdamW lr 1e-4 with T2M-GPT's VQ
// betas (0.9, 0.99) and schedule (x0.05 at 200k of 300k); GPT AdamW (0.5, 0.99), step schedule.
ModelConfig paper_config();
// The bundled demo model: trainable end to end on 2 CPU cores in about 30 minutes on the
// synthetic benchmark (sizes chosen by measuring a step: tests/models/models_step_benchmark.cc).
ModelConfig small_config();
// T2M-GPT's released HumanML3D configuration (263 dims, 20 fps, width 512, 9 + 9 layers,
// embed 1024, 16 heads, block 51, plain token embedding, body only).
ModelConfig humanml3d_config();
// One of the three by name; an unknown name is kInvalidArgument naming it.
Result<ModelConfig> named_config(std::string_view name);

// Key=value text, one "section.field=value" a line (e.g. "gpt.embed_dim=512"), every field
// written. Reading skips blank and '#' lines and starts from a named base configuration: the
// one `base=` names, else the one `name=` names (paper, small or humanml3d), else paper when
// the text names neither; the keys then override it. A text with a name of its own
// ("name=my_run") needs `base=` unless it sets every key (as config_to_text writes it).
// Rejected with a message naming the key (and its line): an unknown key, a key given twice, a
// malformed value, an unknown base. Keys of earlier versions are still read, so the config text
// of an older checkpoint means what it trained with: optim.learning_rate, beta1, beta2,
// weight_decay, warmup_steps, lr_step_every and lr_step_gamma set every stage's value, and
// optim.vq_steps / text_steps / gpt_steps are optim.vq.steps / text.steps / gpt.steps.
std::string config_to_text(const ModelConfig& config);
Result<ModelConfig> config_from_text(std::string_view text);
// Checks every value before anything is built: sizes positive, heads dividing widths, ranges
// inside the input, probabilities and decays in range, optimiser values (learning rates > 0,
// betas in [0, 1), weight decay >= 0, ...). The message names the key.
Status validate_config(const ModelConfig& config);

// Whether the GPT trains with the consistency loss (and its extractors): consistency.enabled and
// a hand or face branch beside the body. A body-only GPT has no pair of parts to be consistent
// about, so there the flag does nothing (and its pre-training, which needs pairs, is skipped).
bool consistency_applies(const ModelConfig& config);

}  // namespace t2mx::models
