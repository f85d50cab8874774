// Training progress line on stderr (see training_progress.h).
#include "training/train/training_progress.h"

#include <unistd.h>

#include <algorithm>

#include "platform/clock.h"

namespace t2mx::train {

TrainingProgress::TrainingProgress(std::int64_t first_step, std::int64_t last_step, Mode mode,
                                   double plain_every_seconds, std::FILE* stream)
    : first_step_(first_step),
      last_step_(last_step),
      mode_(mode),
      plain_every_seconds_(plain_every_seconds),
      stream_(stream),
      start_ns_(platform::monotonic_ns()),
      last_plain_ns_(start_ns_),
      last_step_seen_(first_step) {
  if (mode_ == Mode::kAuto) mode_ = isatty(fileno(stream_)) ? Mode::kTerminal : Mode::kPlain;
}

TrainingProgress::~TrainingProgress() {
  finish();
}

std::string TrainingProgress::format_duration(double seconds) {
  const long long total = static_cast<long long>(std::max(0.0, seconds) + 0.5);
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(text, sizeof(text), "%lld:%02lld", total / 60, total % 60);
  }
  return text;
}

std::string TrainingProgress::line(std::int64_t step, const std::string& summary) const {
  const double elapsed = (platform::monotonic_ns() - start_ns_) * 1e-9;
  const double rate = elapsed > 0 ? (step - first_step_) / elapsed : 0.0;
  const double remaining = rate > 0 ? (last_step_ - step) / rate : 0.0;
  const std::int64_t span = std::max<std::int64_t>(1, last_step_);
  const int width = 20;
  const int filled = static_cast<int>(std::min<std::int64_t>(width, step * width / span));
  std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
  char text[256];
  std::snprintf(text, sizeof(text), "%s %lld/%lld  %.2f step/s  ETA %s  %s", bar.c_str(),
                static_cast<long long>(step), static_cast<long long>(last_step_), rate,
                rate > 0 ? format_duration(remaining).c_str() : "?", summary.c_str());
  return text;
}

void TrainingProgress::update(std::int64_t step, const std::string& summary) {
  last_step_seen_ = step;
  last_summary_ = summary;
  if (mode_ == Mode::kQuiet || finished_) return;
  if (mode_ == Mode::kTerminal) {
    std::fprintf(stream_, "\r\033[K%s", line(step, summary).c_str());
    std::fflush(stream_);
    drawn_ = true;
    return;
  }
  const std::int64_t now = platform::monotonic_ns();
  if ((now - last_plain_ns_) * 1e-9 >= plain_every_seconds_) {
    std::fprintf(stream_, "%s\n", line(step, summary).c_str());
    last_plain_ns_ = now;
  }
}

void TrainingProgress::message(const std::string& text) {
  if (mode_ == Mode::kQuiet) return;
  if (drawn_) {
    std::fprintf(stream_, "\r\033[K");
    drawn_ = false;
  }
  std::fprintf(stream_, "%s\n", text.c_str());
}

void TrainingProgress::finish() {
  if (finished_) return;
  finished_ = true;
  if (mode_ == Mode::kQuiet) return;
  if (mode_ == Mode::kTerminal) {
    if (drawn_) std::fprintf(stream_, "\n");
  } else {
    std::fprintf(stream_, "%s\n", line(last_step_seen_, last_summary_).c_str());
  }
  std::fflush(stream_);
}

}  // namespace t2mx::train
