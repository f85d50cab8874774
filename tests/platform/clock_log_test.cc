#include "platform/clock.h"
#include "platform/log.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace t2mx::platform {
namespace {

TEST(Clock, IsMonotonic) {
  std::int64_t a = monotonic_ns();
  std::int64_t b = monotonic_ns();
  EXPECT_GT(a, 0);
  EXPECT_GE(b, a);
}

struct Captured {
  std::vector<std::string> lines;
};

void capture(LogLevel, const char* line, void* user) {
  static_cast<Captured*>(user)->lines.emplace_back(line);
}

TEST(Log, SinkReceivesLinesAtOrAboveTheLevel) {
  Captured captured;
  set_log_sink(capture, &captured);
  set_log_level(LogLevel::kInfo);
  log(LogLevel::kDebug, "dropped %d", 1);
  log(LogLevel::kWarning, "kept %d", 2);
  set_log_sink(nullptr, nullptr);
  set_log_level(LogLevel::kWarning);
  ASSERT_EQ(captured.lines.size(), 1u);
  EXPECT_EQ(captured.lines[0], "kept 2");
}

}  // namespace
}  // namespace t2mx::platform
