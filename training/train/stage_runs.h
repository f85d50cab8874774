// What each `t2mx-train` training subcommand does, callable in-process (the CLI files in
// training/cli only parse arguments): open the packed dataset, resolve the config (a name, or a
// key=value file as written by models::config_to_text), check the device, seed torch, build the
// stage and run the one training loop (trainer.h) into RUN_DIR.
//
// Before a stage builds anything, its batch is checked against the machine's available memory
// (models::check_step_fits_memory; `all` checks every stage first). Each stage trains with its
// own optimiser settings (config optim.vq / optim.text / optim.gpt).
//
// `all` runs vq body, vq hand, vq face, text, gpt in order; a stage whose checkpoint already
// reached --steps is skipped when resuming, and a modality the dataset lacks is skipped with a
// message (the GPT then trains without that branch's data).
#pragma once

#include <cstdint>
#include <string>

#include "runtime/core/result.h"
#include "training/models/model_config.h"
#include "training/train/optimizer_kind.h"
#include "training/train/process_group_options.h"
#include "training/train/training_progress.h"

namespace t2mx::train {

struct StageRunOptions {
  std::string data;              // --data: packed dataset file
  std::string config = "small";  // --config: paper | small | humanml3d | path to a key=value file
  std::string out;               // --out: RUN_DIR
  std::uint64_t seed = 1;        // --seed
  std::int64_t steps = 0;        // --steps (0: the config's optim.<stage>.steps)
  std::string device = "cpu";    // --device cpu | cuda
  bool resume = false;           // --resume
  int threads = 0;               // --threads (0: LibTorch's default)
  std::int64_t validate_every = 0;    // 0: steps / 10
  std::int64_t checkpoint_every = 0;  // 0: steps / 10
  std::string clip;  // --clip: TorchScript CLIP text weights (frozen text encoders)
  // --experts-from RUN_DIR (gpt only): copy that run's vq_<part>.ckpt and text.ckpt into `out`
  // and keep the text encoder frozen, so GPT runs of an ablation share experts and encoder.
  std::string experts_from;
  TrainingProgress::Mode progress = TrainingProgress::Mode::kAuto;
  OptimizerKind optimizer = OptimizerKind::kAdamW;  // --optimizer adamw | sgd
  // --world-size / --rank / --master / --store-file / --peer-timeout: data-parallel ranks
  // (process_group.h); every stage trains data-parallel with a world size above 1.
  ProcessGroupOptions parallel;
};

// The config by name or file (a file's name= or base= picks the base its keys override), checked
// by models::validate_config. Errors name --config and the key.
Result<models::ModelConfig> resolve_config(const std::string& name_or_path);

// cpu, or cuda when LibTorch has it; a clear kInvalidArgument otherwise.
Status check_device(const std::string& device);

struct TrainingOutcome;  // trainer.h

// What a stage's run_training outcome means for the command: its error; kFailedPrecondition
// when a signal stopped it (the checkpoint is written; the message says to --resume), so `all`
// and scripts stop there; success otherwise (the final step and loss are printed, and with
// several ranks the time spent in collectives).
Status stage_outcome(const Result<TrainingOutcome>& outcome, const std::string& stage,
                     const StageRunOptions& options);

Status run_vq(const StageRunOptions& options, models::Modality modality);
Status run_text(const StageRunOptions& options);
Status run_gpt(const StageRunOptions& options);
// vq body, hand, face (those the dataset has high-quality samples of), text (when the config's
// encoder trains), gpt; each to --steps (or its default).
Status run_all(const StageRunOptions& options);

}  // namespace t2mx::train
