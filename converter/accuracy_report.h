// What int8 costs, measured (issue "int8 accuracy"): the converted file against the float
// model, both run by the runtime's own kernels. The float side is the same run converted
// --fp32, which computes LibTorch's values within 1e-4 per logit and decoded feature
// (tests/gpt/gpt_equivalence_test), so any file the converter makes (T2M-X runs, T2M-GPT
// imports) is measured without a second, LibTorch forward pass to keep in step.
//
// GPT, per branch, over the prompts: teacher-forced on the float model's greedy body tokens,
// the share of positions where int8 and float pick the same token (the first 16 steps, and the
// whole sequences) and the mean KL(float || int8) of their softmaxes; free-running, the share of
// prompts whose int8 greedy motion is the float one token for token.
// Per layer (the text encoder's and the GPT's dense layers): the SQNR of the int8 layer's
// output against the float layer's, both fed the float model's own activations on the prompts
// (each layer alone, so one layer's figure does not depend on the others').
// Decoders, per modality: the float model's greedy tokens of every prompt, or real validation
// motions as the run's experts tokenise them (AccuracyOptions::validation_motions), decoded by
// both files, assembled and posed on the model's canonical skeleton: MPJPE (body: joints 1..21
// relative to the pelvis, and the pelvis's own world error apart, since the root integrates
// per-frame velocities; hands: finger joints relative to their wrist) and the mean geodesic error
// of the local joint rotations; for the face the jaw's rotation error and the expression RMS.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/model/model.h"

namespace t2mx::converter {

struct AccuracyOptions {
  std::vector<std::string> prompts;
  int first_steps = 16;  // "the first 16 steps"
  bool decoders = true;  // false: the GPT's figures only (the calibration's candidates)
  // Real motions to measure the decoders on, as the run's experts tokenise them (per motion:
  // body, hand, face codes; a part absent from a motion is empty, and motions without a body are
  // skipped). Empty: the decoders run on the float model's greedy tokens of the prompts.
  std::vector<std::array<std::vector<int>, 3>> validation_motions;
  std::string validation_source;  // what they are, for the report
};

struct BranchAccuracy {
  std::string name;
  int positions_first = 0, agree_first = 0;  // teacher-forced, positions < first_steps
  int positions_all = 0, agree_all = 0;      // teacher-forced, every position
  double kl_first = 0.0, kl_all = 0.0;       // mean KL(float || int8), nats per position
  int sequences = 0, sequences_equal = 0;    // free-running greedy motions (body branch only)
};

struct LayerSqnr {
  std::string path;      // the converter's layer path, e.g. "gpt.base_blocks.0.attn.query"
  bool int8 = false;     // false: the layer is float in the int8 file (nothing to measure)
  double sqnr_db = 0;    // 10 log10(signal / noise); +inf when the outputs are equal
  long long values = 0;  // output values compared
  // --sensitivity: greedy agreement over the first 16 steps (mean of the branches) of a file
  // with only this layer int8 and everything else float; -1 when not measured.
  double alone_agreement_first = -1.0;
};

struct DecoderAccuracy {
  std::string modality;
  int frames = 0;
  double mpjpe_mm = -1.0;        // -1: not applicable (face); the body's is pelvis-relative
  double root_error_mm = -1.0;   // body only: the pelvis's world position error
  double rotation_deg = 0.0;     // mean geodesic error of the modality's local rotations
  double expression_rms = -1.0;  // face only
};

// One way of quantizing the GPT's activations, tried on the same prompts (--activations).
struct CalibrationCandidate {
  std::string scope = "gpt";  // "gpt" (text encoder and GPT layers) or "decoders"
  std::string method;         // "dynamic", or the static range rule: "minmax", "percentile", "mse"
  int static_layers = 0;      // int8 layers of the scope with a static input scale
  double agreement_first = 0.0;  // greedy agreement over the first 16 steps, mean of branches
  double agreement_whole = 0.0;
  double min_sqnr_db = 0.0;        // the lowest int8 layer's SQNR
  double decoder_error_mm = -1.0;  // decoders: body + hand MPJPE on the validation motions
  bool chosen = false;
};

struct AccuracyReport {
  int prompts = 0;
  std::vector<BranchAccuracy> branches;
  std::vector<LayerSqnr> layers;        // in the model's order
  std::vector<std::string> kept_float;  // layers the converter kept float for --min-sqnr
  double min_sqnr_db = 0.0;
  std::vector<DecoderAccuracy> decoders;
  std::string decoder_note;    // why decoders were not measured, when they were not
  std::string decoder_source;  // the tokens the decoders were measured on
  int decoder_motions = 0;     // validation motions decoded (0 on the prompts' tokens)
  double seconds = 0.0;
  // --activations static|auto: what calibrated the scales and the candidates compared.
  std::string activations = "dynamic";
  std::string calibration_source;
  std::vector<CalibrationCandidate> calibration;
};

// Mean over branches of the greedy agreement over the first steps, and over whole sequences.
double mean_agreement_first(const AccuracyReport& report);
double mean_agreement_whole(const AccuracyReport& report);
// The lowest SQNR of an int8 layer (+inf when none was measured).
double min_layer_sqnr(const AccuracyReport& report);

// `prompts` built from the synthetic benchmark's phrasing (body action, hand gesture and facial
// expression phrases, every label and side in turn): deterministic, `count` of them.
std::vector<std::string> benchmark_prompts(int count);

// Both models verified, converted from the same run (float: --fp32). Errors: a model the
// runtime cannot run, no prompts.
Result<AccuracyReport> measure_accuracy(const model::Model& float_model,
                                        const model::Model& int8_model,
                                        const AccuracyOptions& options);

// The report as JSON (with the file's size and the conversion time), and as a table.
std::string accuracy_json(const AccuracyReport& report, std::size_t file_bytes,
                          double conversion_seconds);
std::string accuracy_table(const AccuracyReport& report, std::size_t file_bytes,
                           double conversion_seconds);

}  // namespace t2mx::converter
