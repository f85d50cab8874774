// `t2mx-convert standin-rig -o FILE.t2mxrig`: writes the license-free stand-in rig (the one
// shipped as assets/standin.t2mxrig), verified by the runtime loader before success.
#include <cstdio>
#include <string>

#include "converter/rig/standin_rig.h"

namespace t2mx::converter {

int run_standin_rig(int argc, char** argv) {
  std::string output;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf(
          "usage: t2mx-convert standin-rig -o FILE.t2mxrig\n"
          "Writes the license-free stand-in rig: SMPL-X's 55 joints with human proportions, a\n"
          "capsule mesh with hands and a face, shape blend shapes (height, girth,\n"
          "shoulder_width) and expression blend shapes (smile, frown, jaw_open, brows_up,\n"
          "eyes_closed). assets/standin.t2mxrig is this command's output.\n");
      return 0;
    }
    if ((arg == "-o" || arg == "--output") && i + 1 < argc) {
      output = argv[++i];
    } else {
      std::fprintf(stderr, "t2mx-convert standin-rig: unexpected argument '%s' (see --help)\n",
                   arg.c_str());
      return 2;
    }
  }
  if (output.empty()) {
    std::fprintf(stderr, "t2mx-convert standin-rig: -o FILE is required (see --help)\n");
    return 2;
  }
  const rig::RigSource source = make_standin_rig();
  const Status written = rig::write_rig_file(source, output.c_str());
  if (!written.is_ok()) {
    std::fprintf(stderr, "t2mx-convert standin-rig: %s\n", written.message());
    return 1;
  }
  std::printf("wrote %s: %u vertices, %zu faces, %u shape and %u expression blend shapes\n",
              output.c_str(), source.num_vertices, source.faces.size() / 3,
              source.shape.num_components, source.expression.num_components);
  return 0;
}

}  // namespace t2mx::converter
