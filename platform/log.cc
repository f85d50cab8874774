#include "platform/log.h"

#include <cstdarg>
#include <cstdio>

namespace t2mx::platform {
namespace {

void stderr_sink(LogLevel level, const char* line, void*) {
  static const char* const kNames[] = {"debug", "info", "warning", "error"};
  std::fprintf(stderr, "t2mx %s: %s\n", kNames[static_cast<int>(level)], line);
}

LogSink g_sink = stderr_sink;
void* g_user = nullptr;
LogLevel g_level = LogLevel::kWarning;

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
  g_sink(level, line, g_user);
}

}  // namespace t2mx::platform
