// The one training loop of t2mx-train, parameterised by a TrainingStage: per step, set the
// learning rate (linear warm-up, then a step schedule), draw a batch and its loss dict from the
// stage, backward, optional gradient-norm clipping, AdamW step; log every step to a CSV; every
// `validate_every` steps run the stage's validation; every `checkpoint_every` steps (and at the
// end, and on SIGINT/SIGTERM) write the checkpoint atomically and redraw the loss-curve PNG.
//
// Files in `out_dir` for stage S: S.ckpt (checkpoint.h), S_log.csv
// ("step,phase,<loss names>,lr,seconds"; phase "train" or "val"), S_loss.png (loss_curve_plot.h:
// one panel per loss unit, the train terms and the validation total, named in a legend),
// S_config.txt (the config).
//
// Resuming (`resume`): when S.ckpt exists the loop restores modules, optimizer, the torch CPU
// generator, the stage's generators and notes, and the step, drops CSV rows after that step
// (they were logged after the last checkpoint and will be recomputed identically) and goes on
// to `steps`. Same seed, machine and thread count give the same losses as an uninterrupted run.
// Without `resume` an existing S.ckpt is an error (no run is overwritten by accident).
//
// Data-parallel (`group` with more than one rank, process_group.h): the stage computes the
// losses of its rank's slice of the global batch; after backward the gradients are averaged over
// the ranks, so every rank takes the same optimizer step as one process with the whole batch.
// The logged losses are the ranks' mean and a stop request on any rank stops all at the same
// step. Rank 0 alone writes the files; every rank reads the checkpoint to resume (RUN_DIR on a
// filesystem they share, or copied), and all must resume from the same step with the world size
// the checkpoint was written with (note "world_size").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/train/optimizer_kind.h"
#include "training/train/training_progress.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

class ProcessGroup;

struct TrainerOptions {
  std::string out_dir;      // created if missing
  std::int64_t steps = 0;   // the step count to reach (total, across resumes)
  std::uint64_t seed = 1;   // saved in the checkpoint
  std::string config_text;  // models::config_to_text of the run's config
  float learning_rate = 2e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.99f;
  float weight_decay = 0.0f;
  std::int64_t warmup_steps = 0;   // lr ramps linearly over the first warmup_steps steps
  std::int64_t lr_step_every = 0;  // 0: no decay; else lr *= lr_step_gamma every this many
  float lr_step_gamma = 0.1f;
  double grad_clip_norm = 0.0;        // 0: off; else clip the global L2 norm to this
  std::int64_t validate_every = 0;    // 0: only at the end
  std::int64_t checkpoint_every = 0;  // 0: only at the end
  bool resume = false;
  TrainingProgress::Mode progress = TrainingProgress::Mode::kAuto;
  OptimizerKind optimizer = OptimizerKind::kAdamW;  // saved as the note "optimizer"
  ProcessGroup* group = nullptr;  // borrowed; nullptr: one process (as a world of one)
};

// One CSV row.
struct LogRow {
  std::int64_t step = 0;
  std::string phase;           // "train" or "val"
  std::vector<double> values;  // one per loss name
  double lr = 0.0;
  double seconds = 0.0;  // wall time since the run began (summed over resumes)
};

struct TrainingOutcome {
  std::int64_t first_step = 0;  // step the run started from (0, or the checkpoint's)
  std::int64_t final_step = 0;
  bool interrupted = false;  // stopped by SIGINT/SIGTERM (checkpoint written)
  int world_size = 1;
  double communication_seconds = 0.0;  // this run's time in collectives (world size > 1)
  std::vector<LogRow> rows;            // every row of the CSV after the run
};

// lr at 0-based step `step` under `options`' warm-up and step schedule.
double learning_rate_at(const TrainerOptions& options, std::int64_t step);

// Paths of the run's files.
std::string checkpoint_path(const std::string& out_dir, const std::string& stage);
std::string log_path(const std::string& out_dir, const std::string& stage);
std::string loss_curve_path(const std::string& out_dir, const std::string& stage);

// Runs the loop. Errors: kInvalidArgument (steps <= 0, existing checkpoint without resume,
// another seed, config, optimizer or world size than the checkpoint's), checkpoint and I/O errors
// naming the file, kIoError naming the collective a lost rank broke, kFailedPrecondition when
// another rank failed to start or would resume from another step, kInternal for a LibTorch
// exception (its message).
Result<TrainingOutcome> run_training(TrainingStage& stage, const TrainerOptions& options);

}  // namespace t2mx::train
