// Progress of a training run on stderr. When stderr is a terminal, one line redrawn in place:
// "[#######.......] 1200/4000  18.3 step/s  ETA 2:33  loss 0.0312"; otherwise (logs, pipes) a
// plain line every `plain_every_seconds`, and one at the end, with no control characters (Unix
// habit). Rate and ETA count only steps taken by this process (a resumed run starts its clock
// at the resumed step). Torch-free.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace t2mx::train {

class TrainingProgress {
 public:
  enum class Mode { kAuto, kTerminal, kPlain, kQuiet };
  // `stream` is borrowed (stderr by default); kAuto picks kTerminal when it is a tty.
  TrainingProgress(std::int64_t first_step, std::int64_t last_step, Mode mode = Mode::kAuto,
                   double plain_every_seconds = 10.0, std::FILE* stream = stderr);
  ~TrainingProgress();
  // Reports that `step` is done; `summary` is shown after the ETA (e.g. "loss 0.031").
  void update(std::int64_t step, const std::string& summary);
  // Prints a message on its own line (the bar is cleared first and redrawn on the next update).
  void message(const std::string& text);
  // Final line (newline after the bar).
  void finish();

  // "1:02:03" / "2:33" for a number of seconds.
  static std::string format_duration(double seconds);

 private:
  std::string line(std::int64_t step, const std::string& summary) const;

  std::int64_t first_step_;
  std::int64_t last_step_;
  Mode mode_;
  double plain_every_seconds_;
  std::FILE* stream_;
  std::int64_t start_ns_;
  std::int64_t last_plain_ns_;
  std::int64_t last_step_seen_;
  std::string last_summary_;
  bool drawn_ = false;
  bool finished_ = false;
};

}  // namespace t2mx::train
