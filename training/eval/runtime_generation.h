// The evaluator's "runtime" row: motions made by the device runtime (runtime/session, the int8
// .t2mx file t2mx-convert wrote from a run) and read back as the dataset's features — the frames
// an avatar plays (assembled SMPL-X, end settle included) encoded by the encoder that made the
// packed data (runtime/motion/feature_encoder.h, on the file's canonical skeleton). So this row
// scores what a headset shows, against the LibTorch "generated" row of the same checkpoints.
//
// Torch-free; one session, reused for every motion (what an app does).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "runtime/core/result.h"
#include "training/eval/generate.h"
#include "training/eval/generation_options.h"

namespace t2mx::eval {

class RuntimeGenerator {
 public:
  // Loads `model_path`. With `run_dir` non-empty, the file must have been converted from that
  // run: its provenance's gpt source hash equals RUN_DIR/gpt.ckpt's (kFailedPrecondition
  // otherwise, naming both). Errors: the loader's (kNotFound, kInvalidFile, ...), a file that
  // records no canonical skeleton (kFailedPrecondition: convert it from a run with data).
  static Result<RuntimeGenerator> open(const std::string& model_path, const std::string& run_dir);

  RuntimeGenerator(RuntimeGenerator&&) noexcept;
  RuntimeGenerator& operator=(RuntimeGenerator&&) noexcept;
  ~RuntimeGenerator();

  // Whether the file has the body / hand / face decoder (a part it lacks is at rest).
  bool makes(int part) const;

  // One motion for `caption`: the session's frames to the end, encoded (frames - 1 feature
  // rows; parts the file does not make are left empty). options.max_tokens > 0 caps the
  // tokens.
  Result<GeneratedMotion> generate(std::string_view caption, const GenerationOptions& options);

 private:
  struct State;
  explicit RuntimeGenerator(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace t2mx::eval
