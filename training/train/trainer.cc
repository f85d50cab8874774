// The parameterised training loop (see trainer.h).
#include "training/train/trainer.h"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "platform/clock.h"
#include "training/models/model_config.h"
#include "training/train/loss_curve_plot.h"
#include "training/train/process_group.h"
#include "training/train/torch_errors.h"

namespace t2mx::train {
namespace {

volatile std::sig_atomic_t g_stop_requested = 0;

void request_stop(int) {
  g_stop_requested = 1;
}

// Installs SIGINT/SIGTERM handlers for the loop's lifetime and puts the old ones back.
class StopSignals {
 public:
  StopSignals() {
    g_stop_requested = 0;
    previous_int_ = std::signal(SIGINT, request_stop);
    previous_term_ = std::signal(SIGTERM, request_stop);
  }
  ~StopSignals() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

std::string csv_header(const std::vector<std::string>& names) {
  std::string header = "step,phase";
  for (const std::string& name : names) header += "," + name;
  return header + ",lr,seconds";
}

std::string csv_line(const LogRow& row) {
  std::string line = std::to_string(row.step) + "," + row.phase;
  char number[48];
  for (double value : row.values) {
    std::snprintf(number, sizeof(number), ",%.9g", value);
    line += number;
  }
  std::snprintf(number, sizeof(number), ",%.9g,%.3f", row.lr, row.seconds);
  return line + number;
}

// Rows of an existing log up to `last_step`; the header must be `header`.
Result<std::vector<LogRow>> read_log(const std::string& path, const std::string& header,
                                     std::size_t num_values, std::int64_t last_step) {
  std::vector<LogRow> rows;
  std::ifstream in(path);
  if (!in) return rows;  // no log yet (e.g. it was deleted): start a new one
  std::string line;
  if (!std::getline(in, line) || line != header) {
    return Status::error(StatusCode::kInvalidFile, "%s: header is not '%s'", path.c_str(),
                         header.c_str());
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::string field;
    LogRow row;
    std::vector<std::string> parts;
    while (std::getline(fields, field, ',')) parts.push_back(field);
    if (parts.size() != num_values + 4) {
      return Status::error(StatusCode::kInvalidFile, "%s line %d: %zu fields, expected %zu",
                           path.c_str(), line_number, parts.size(), num_values + 4);
    }
    row.step = std::strtoll(parts[0].c_str(), nullptr, 10);
    row.phase = parts[1];
    for (std::size_t i = 0; i < num_values; ++i)
      row.values.push_back(std::strtod(parts[2 + i].c_str(), nullptr));
    row.lr = std::strtod(parts[2 + num_values].c_str(), nullptr);
    row.seconds = std::strtod(parts[3 + num_values].c_str(), nullptr);
    if (row.step <= last_step) rows.push_back(std::move(row));
  }
  return rows;
}

Status write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return Status::error(StatusCode::kIoError, "cannot write %s", path.c_str());
  return Status::success();
}

std::vector<LossSeries> curves(const std::vector<std::string>& names,
                               const std::vector<std::string>& units,
                               const std::vector<LogRow>& rows) {
  std::vector<LossSeries> series(names.size() + 1);
  for (std::size_t i = 0; i < names.size(); ++i) {
    series[i].name = "train " + names[i];
    series[i].unit = units[i];
  }
  series.back().name = "val " + names.front();
  series.back().unit = units.front();
  series.back().validation = true;
  for (const LogRow& row : rows) {
    if (row.phase == "train") {
      for (std::size_t i = 0; i < names.size(); ++i) {
        series[i].steps.push_back(static_cast<double>(row.step));
        series[i].values.push_back(row.values[i]);
      }
    } else {
      series.back().steps.push_back(static_cast<double>(row.step));
      series.back().values.push_back(row.values.front());
    }
  }
  return series;
}

// Same-named bookkeeping (loss_names() / loss_units()) would otherwise fail deep in drawing.
Status check_units(const std::string& stage, const std::vector<std::string>& names,
                   const std::vector<std::string>& units) {
  if (units.size() == names.size()) return Status::success();
  return Status::error(StatusCode::kInternal, "stage %s has %zu loss names but %zu units",
                       stage.c_str(), names.size(), units.size());
}

// Whether two config texts mean the same config: a checkpoint written before the config's keys
// changed (models::config_from_text still reads them) resumes with the config it trained with.
bool same_config(const std::string& saved, const std::string& wanted) {
  if (saved == wanted) return true;
  const Result<models::ModelConfig> parsed = models::config_from_text(saved);
  return parsed.ok() && models::config_to_text(parsed.value()) == wanted;
}

}  // namespace

double learning_rate_at(const TrainerOptions& options, std::int64_t step) {
  double lr = options.learning_rate;
  if (options.warmup_steps > 0 && step < options.warmup_steps) {
    lr *= static_cast<double>(step + 1) / static_cast<double>(options.warmup_steps);
  }
  if (options.lr_step_every > 0) {
    lr *= std::pow(static_cast<double>(options.lr_step_gamma),
                   static_cast<double>(step / options.lr_step_every));
  }
  return lr;
}

std::string checkpoint_path(const std::string& out_dir, const std::string& stage) {
  return out_dir + "/" + stage + ".ckpt";
}
std::string log_path(const std::string& out_dir, const std::string& stage) {
  return out_dir + "/" + stage + "_log.csv";
}
std::string loss_curve_path(const std::string& out_dir, const std::string& stage) {
  return out_dir + "/" + stage + "_loss.png";
}

namespace {

std::unique_ptr<torch::optim::Optimizer> make_optimizer(std::vector<torch::Tensor> parameters,
                                                        const TrainerOptions& options) {
  if (options.optimizer == OptimizerKind::kSgd) {
    return std::make_unique<torch::optim::SGD>(std::move(parameters),
                                               torch::optim::SGDOptions(options.learning_rate));
  }
  return std::make_unique<torch::optim::AdamW>(std::move(parameters),
                                               torch::optim::AdamWOptions(options.learning_rate)
                                                   .betas({options.beta1, options.beta2})
                                                   .weight_decay(options.weight_decay));
}

std::string note_or(const std::map<std::string, std::string>& notes, const char* key,
                    const char* fallback) {
  const auto found = notes.find(key);
  return found == notes.end() ? fallback : found->second;
}

// Every rank reports whether its setup worked and the step it starts from; a rank that failed,
// or ranks that would start from different steps, stop all of them before the first collective
// of a step could wait for a rank that is not coming.
Status agree_on_start(ProcessGroup& group, const Status& own, std::int64_t first_step) {
  if (group.world_size() == 1) return own;
  torch::Tensor report =
      torch::tensor({own.is_ok() ? std::int64_t{0} : std::int64_t{1}, first_step, -first_step});
  T2MX_RETURN_IF_ERROR(group.all_reduce_max(report, "the start agreement"));
  if (!own.is_ok()) return own;
  if (report[0].item<std::int64_t>() != 0) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "%s: another rank failed to start (its output says why)",
                         group.describe().c_str());
  }
  const std::int64_t latest = report[1].item<std::int64_t>();
  const std::int64_t earliest = -report[2].item<std::int64_t>();
  if (latest != earliest) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "%s: the ranks would resume from steps %lld to %lld: every rank must "
                         "read the same checkpoint (RUN_DIR on a shared filesystem, or copied)",
                         group.describe().c_str(), static_cast<long long>(earliest),
                         static_cast<long long>(latest));
  }
  return Status::success();
}

}  // namespace

Result<TrainingOutcome> run_training(TrainingStage& stage, const TrainerOptions& options) {
  if (options.steps <= 0) {
    return Status::error(StatusCode::kInvalidArgument, "--steps %lld must be positive",
                         static_cast<long long>(options.steps));
  }
  std::unique_ptr<ProcessGroup> single;
  if (options.group == nullptr) {
    T2MX_ASSIGN_OR_RETURN(single, ProcessGroup::connect(ProcessGroupOptions{}));
  }
  ProcessGroup& group = options.group != nullptr ? *options.group : *single;
  const bool leader = group.leader();
  const std::string name = stage.name();
  const std::string checkpoint = checkpoint_path(options.out_dir, name);
  const std::string log = log_path(options.out_dir, name);
  const std::string curve = loss_curve_path(options.out_dir, name);
  const std::vector<std::string> names = stage.loss_names();
  const std::vector<std::string> units = stage.loss_units();
  T2MX_RETURN_IF_ERROR(check_units(name, names, units));
  const std::string header = csv_header(names);
  const std::string curve_title = name + " losses (" + options.out_dir + ")";
  const std::string world_size = std::to_string(group.world_size());

  try {
    std::unique_ptr<torch::optim::Optimizer> optimizer =
        make_optimizer(stage.parameters(), options);
    CheckpointParts parts;
    stage.add_checkpoint_parts(&parts);
    parts.optimizers.emplace_back("main", optimizer.get());

    TrainingOutcome outcome;
    outcome.world_size = group.world_size();
    double elapsed_before = 0.0;
    std::FILE* log_file = nullptr;
    struct FileCloser {
      std::FILE** file;
      ~FileCloser() {
        if (*file != nullptr) std::fclose(*file);
      }
    } closer{&log_file};
    // Reads the checkpoint (every rank) and prepares the files (rank 0).
    const auto set_up = [&]() -> Status {
      if (leader) {
        std::error_code error;
        std::filesystem::create_directories(options.out_dir, error);
        if (error) {
          return Status::error(StatusCode::kIoError, "cannot create --out %s: %s",
                               options.out_dir.c_str(), error.message().c_str());
        }
      }
      const bool have_checkpoint = std::filesystem::exists(checkpoint);
      if (have_checkpoint && !options.resume) {
        return Status::error(StatusCode::kInvalidArgument,
                             "%s exists: pass --resume to continue it or choose another --out",
                             checkpoint.c_str());
      }
      if (have_checkpoint) {
        T2MX_ASSIGN_OR_RETURN(const CheckpointMeta meta, load_checkpoint(checkpoint, parts, name));
        T2MX_RETURN_IF_ERROR(stage.restore_notes(meta.notes));
        if (meta.seed != options.seed || !same_config(meta.config_text, options.config_text)) {
          return Status::error(StatusCode::kInvalidArgument,
                               "%s was trained with another seed or config; resume with the same "
                               "--seed and --config",
                               checkpoint.c_str());
        }
        const std::string saved_optimizer = note_or(meta.notes, "optimizer", "adamw");
        const std::string saved_world = note_or(meta.notes, "world_size", "1");
        if (saved_optimizer != optimizer_name(options.optimizer) || saved_world != world_size) {
          return Status::error(StatusCode::kInvalidArgument,
                               "%s was trained with --optimizer %s on --world-size %s; resume "
                               "with the same",
                               checkpoint.c_str(), saved_optimizer.c_str(), saved_world.c_str());
        }
        outcome.first_step = meta.step;
        elapsed_before = std::strtod(note_or(meta.notes, "elapsed_seconds", "0").c_str(), nullptr);
        if (leader) {
          T2MX_ASSIGN_OR_RETURN(outcome.rows, read_log(log, header, names.size(), meta.step));
        }
      }
      if (!leader) return Status::success();
      T2MX_RETURN_IF_ERROR(
          write_text_file(options.out_dir + "/" + name + "_config.txt", options.config_text));
      std::string text = header + "\n";
      for (const LogRow& row : outcome.rows) text += csv_line(row) + "\n";
      T2MX_RETURN_IF_ERROR(write_text_file(log, text));
      log_file = std::fopen(log.c_str(), "a");
      if (log_file == nullptr) {
        return Status::error(StatusCode::kIoError, "cannot append to %s", log.c_str());
      }
      return Status::success();
    };
    const auto set_up_status = [&]() -> Status {
      try {
        return set_up();
      } catch (const std::exception& e) {  // the other ranks must hear of it too
        return Status::error(StatusCode::kInternal, "reading %s: %.160s", checkpoint.c_str(),
                             torch_error_message(e).c_str());
      }
    };
    T2MX_RETURN_IF_ERROR(agree_on_start(group, set_up_status(), outcome.first_step));

    const std::int64_t start_ns = platform::monotonic_ns();
    const double communication_before = group.communication_seconds();
    const auto seconds_now = [&] {
      return elapsed_before + (platform::monotonic_ns() - start_ns) * 1e-9;
    };
    const auto append_row = [&](LogRow row) {
      if (log_file != nullptr) {
        std::fprintf(log_file, "%s\n", csv_line(row).c_str());
        std::fflush(log_file);
      }
      outcome.rows.push_back(std::move(row));
    };
    const auto save = [&](std::int64_t step) -> Status {
      if (!leader) return Status::success();
      CheckpointMeta meta;
      meta.stage = name;
      meta.step = step;
      meta.seed = options.seed;
      meta.config_text = options.config_text;
      stage.save_notes(&meta.notes);
      char number[32];
      std::snprintf(number, sizeof(number), "%.3f", seconds_now());
      meta.notes["elapsed_seconds"] = number;
      meta.notes["threads"] = std::to_string(torch::get_num_threads());
      meta.notes["optimizer"] = optimizer_name(options.optimizer);
      meta.notes["world_size"] = world_size;
      T2MX_RETURN_IF_ERROR(save_checkpoint(checkpoint, meta, parts));
      return write_loss_curve_png(curve, curve_title, curves(names, units, outcome.rows));
    };

    StopSignals signals;
    TrainingProgress progress(outcome.first_step, options.steps,
                              leader ? options.progress : TrainingProgress::Mode::kQuiet);
    if (outcome.first_step > 0) {
      progress.message("resumed " + name + " at step " + std::to_string(outcome.first_step));
    }
    // Every rank validates on the whole validation set (the same batches, so the same values).
    const auto validate = [&](std::int64_t at_step, double lr) {
      stage.set_training(false);
      LossTerms validation;
      {
        torch::NoGradGuard no_grad;
        validation = stage.validation_losses();
      }
      if (validation.empty()) return;
      LogRow val;
      val.step = at_step;
      val.phase = "val";
      for (const auto& term : validation) val.values.push_back(term.second.item<double>());
      val.lr = lr;
      val.seconds = seconds_now();
      char text[96];
      std::snprintf(text, sizeof(text), "step %lld: val %s %.6g", static_cast<long long>(at_step),
                    names.front().c_str(), val.values.front());
      progress.message(text);
      append_row(std::move(val));
    };
    // A fresh run first measures the untrained model, the baseline of the validation curve.
    if (outcome.first_step == 0) validate(0, learning_rate_at(options, 0));
    std::vector<torch::Tensor> parameters = stage.parameters();
    std::int64_t step = outcome.first_step;
    while (step < options.steps) {
      const double lr = learning_rate_at(options, step);
      for (auto& group_options : optimizer->param_groups()) group_options.options().set_lr(lr);
      stage.set_training(true);
      const LossTerms terms = stage.train_losses();
      if (terms.size() != names.size()) {
        return Status::error(StatusCode::kInternal, "stage %s returned %zu loss terms, not %zu",
                             name.c_str(), terms.size(), names.size());
      }
      optimizer->zero_grad();
      terms.front().second.backward();
      T2MX_RETURN_IF_ERROR(group.average_gradients(parameters));
      if (options.grad_clip_norm > 0) {
        torch::nn::utils::clip_grad_norm_(parameters, options.grad_clip_norm);
      }
      optimizer->step();
      ++step;

      // The ranks' mean losses, and whether any rank was asked to stop, in one all-reduce.
      std::vector<double> reported;
      for (const auto& term : terms) reported.push_back(term.second.item<double>());
      reported.push_back(g_stop_requested != 0 ? 1.0 : 0.0);
      torch::Tensor reduced = torch::tensor(reported, torch::kFloat64);
      T2MX_RETURN_IF_ERROR(group.all_reduce_sum(reduced, "the loss all-reduce"));
      LogRow row;
      row.step = step;
      row.phase = "train";
      for (std::size_t i = 0; i < terms.size(); ++i) {
        const double value = reduced[static_cast<std::int64_t>(i)].item<double>() /
                             static_cast<double>(group.world_size());
        if (!std::isfinite(value)) {
          return Status::error(StatusCode::kInternal, "loss '%s' is not finite at step %lld",
                               terms[i].first.c_str(), static_cast<long long>(step));
        }
        row.values.push_back(value);
      }
      row.lr = lr;
      row.seconds = seconds_now();
      char summary[64];
      std::snprintf(summary, sizeof(summary), "%s %.4g", names.front().c_str(), row.values.front());
      append_row(std::move(row));
      progress.update(step, summary);

      const bool last = step == options.steps;
      const bool stop = reduced[static_cast<std::int64_t>(terms.size())].item<double>() > 0.0;
      if (last || (options.validate_every > 0 && step % options.validate_every == 0)) {
        validate(step, lr);
      }
      if (last || stop || (options.checkpoint_every > 0 && step % options.checkpoint_every == 0)) {
        T2MX_RETURN_IF_ERROR(save(step));
      }
      if (stop) {
        progress.message("interrupted: checkpoint " + checkpoint + " at step " +
                         std::to_string(step));
        outcome.interrupted = true;
        break;
      }
    }
    progress.finish();
    if (leader && outcome.first_step >= options.steps) {
      // Nothing to do (already trained that far); keep the image in step with the log.
      T2MX_RETURN_IF_ERROR(
          write_loss_curve_png(curve, curve_title, curves(names, units, outcome.rows)));
    }
    outcome.final_step = step;
    outcome.communication_seconds = group.communication_seconds() - communication_before;
    return outcome;
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "training %s: %.200s", name.c_str(),
                         torch_error_message(e).c_str());
  }
}

}  // namespace t2mx::train
