// `t2mx inspect FILE [--json]`: shows a model file, or says clearly why it is not one (exit 1).
#include <cstdio>
#include <cstring>

#include "tools/t2mx/model_report.h"

namespace t2mx::tools {

int run_inspect(int argc, char** argv) {
  const char* path = nullptr;
  ReportFormat format = ReportFormat::kText;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      format = ReportFormat::kJson;
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: t2mx inspect FILE [--json]\n"
          "Verifies a .t2mx model and shows its header, version, provenance, every module with\n"
          "its configuration, each tensor (name, dtype, shape, bytes) and totals per module and\n"
          "per dtype. Exit 0 for a valid model, 1 for a bad or missing file, 2 for bad usage.\n");
      return 0;
    } else if (argv[i][0] == '-' || path != nullptr) {
      std::fprintf(stderr, "t2mx inspect: unexpected argument '%s' (see --help)\n", argv[i]);
      return 2;
    } else {
      path = argv[i];
    }
  }
  if (path == nullptr) {
    std::fprintf(stderr, "usage: t2mx inspect FILE [--json]\n");
    return 2;
  }
  return inspect_model_file(path, format, stdout, stderr);
}

}  // namespace t2mx::tools
