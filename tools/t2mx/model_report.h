// The report `t2mx inspect` prints for a model: header, version, provenance, each module with
// its configuration, every tensor (name, dtype, shape, bytes) and totals per module and per
// dtype, as text for people or JSON for programs.
#pragma once

#include <cstdio>

#include "runtime/model/model.h"

namespace t2mx::tools {

enum class ReportFormat { kText, kJson };

// Writes the report of a loaded model; `path` is shown as given.
void write_model_report(const model::Model& model, const char* path, ReportFormat format,
                        std::FILE* out);

// Loads `path` and writes its report to `out`; a file that fails to load gets one error line
// on `err` ("<path>: <code>: <message>", or a JSON error object on `out` for kJson).
// Returns the exit status: 0, or 1 for a bad or missing file.
int inspect_model_file(const char* path, ReportFormat format, std::FILE* out, std::FILE* err);

}  // namespace t2mx::tools
