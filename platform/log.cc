// The process-wide log sink and level behind platform/log.h.
#include "platform/log.h"

#include <atomic>
#include <cstdarg>
#include <cstdio>

namespace t2mx::platform {
namespace {

void stderr_sink(LogLevel level, const char* line, void*) {
  static const char* const kNames[] = {"debug", "info", "warning", "error"};
  int index = static_cast<int>(level);
  if (index < 0 || index > 3) index = 3;
  std::fprintf(stderr, "t2mx %s: %s\n", kNames[index], line);
}

// Atomics: log() may run on any thread while an app installs its sink or level.
std::atomic<LogSink> g_sink{stderr_sink};
std::atomic<void*> g_user{nullptr};
std::atomic<LogLevel> g_level{LogLevel::kWarning};

}  // namespace

void set_log_sink(LogSink sink, void* user) {
  g_sink = sink != nullptr ? sink : stderr_sink;
  g_user = sink != nullptr ? user : nullptr;
}

void set_log_level(LogLevel level) {
  g_level = level;
}

void log(LogLevel level, const char* format, ...) {
  if (level < g_level) return;
  char line[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  g_sink.load()(level, line, g_user.load());
}

}  // namespace t2mx::platform
