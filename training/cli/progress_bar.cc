// Terminal progress bar (see progress_bar.h).
#include "training/cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>

#include "platform/clock.h"

namespace t2mx::train_cli {

ProgressBar::ProgressBar(const char* unit, bool enabled)
    : unit_(unit),
      enabled_(enabled),
      start_ns_(static_cast<std::int64_t>(platform::monotonic_ns())) {}

ProgressBar::~ProgressBar() {
  finish();
}

bool ProgressBar::stderr_is_terminal() {
  return isatty(STDERR_FILENO) == 1;
}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  const double seconds = (static_cast<std::int64_t>(platform::monotonic_ns()) - start_ns_) / 1e9;
  const double rate = seconds > 0.0 ? done / seconds : 0.0;
  const double eta = rate > 0.0 ? (total - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / total);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = 0;
  const int eta_s = static_cast<int>(eta + 0.5);
  std::fprintf(stderr, "\r[%s] %zu/%zu %s  %.1f/s  ETA %d:%02d ", bar, done, total, unit_, rate,
               eta_s / 60, eta_s % 60);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::clear() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

void ProgressBar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace t2mx::train_cli
