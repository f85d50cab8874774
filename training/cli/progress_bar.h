// A progress bar on stderr for long imports: "[#####.....] 120/400 files  35.2/s  ETA 0:08",
// redrawn in place, shown only when stderr is a terminal (Unix habit: pipes and logs get no
// control characters). Lines printed between updates (skipped files) clear the bar first.
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx::train_cli {

class ProgressBar {
 public:
  // `enabled` false makes every call a no-op (e.g. stderr is not a terminal).
  ProgressBar(const char* unit, bool enabled);
  ~ProgressBar();
  void update(std::size_t done, std::size_t total);
  // Erases the bar so a message can be printed on a clean line; the next update redraws it.
  void clear();
  void finish();

  // True when stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  const char* unit_;
  bool enabled_;
  bool drawn_ = false;
  std::int64_t start_ns_;
};

}  // namespace t2mx::train_cli
