// The log sink: where the runtime's few diagnostic lines go. The default writes to stderr;
// an app installs its own (e.g. Android's logcat) with set_log_sink. No heap: a line is
// formatted into a stack buffer.
#pragma once

namespace t2mx::platform {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

using LogSink = void (*)(LogLevel level, const char* line, void* user);

// Replaces the sink (null restores stderr). Safe to call while other threads log; a line
// logged during the switch goes to the old or the new sink.
void set_log_sink(LogSink sink, void* user);
// Lines below this level are dropped (default kWarning).
void set_log_level(LogLevel level);
void log(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

}  // namespace t2mx::platform
