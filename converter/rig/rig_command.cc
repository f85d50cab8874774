// `t2mx-convert rig MODEL.npz -o FILE.t2mxrig`: converts the licensed SMPL-X model file into
// a rig file the runtime drives. The written file is loaded back through the runtime's verifier
// before success is reported (write_rig_file does that).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "converter/rig/smplx_npz_import.h"
#include "runtime/export/json_text.h"
#include "runtime/export/npz.h"
#include "runtime/rig/rig.h"

namespace t2mx::converter {
namespace {

void print_rig_help() {
  std::printf(
      "usage: t2mx-convert rig MODEL.npz -o FILE.t2mxrig [--betas N] [--expression N]\n"
      "                        [--posedirs fp16|fp32] [--posedirs-drop T] [--json]\n"
      "Converts an SMPL-X model file (SMPLX_NEUTRAL.npz, _MALE or _FEMALE from\n"
      "https://smpl-x.is.tue.mpg.de; you need its licence, and the output falls under it too)\n"
      "into a .t2mxrig. Reads v_template, shapedirs, posedirs, J_regressor, weights,\n"
      "kintree_table and f; skips the other keys with a note on stderr.\n"
      "  --betas N        keep the first N shape components (default: all, 300)\n"
      "  --expression N   keep the first N expression components (default: all, 100)\n"
      "  --posedirs fp16  store pose correctives as binary16 (default; fp32 doubles the size)\n"
      "  --posedirs-drop T  drop corrective blocks with no value above T metres (default 0:\n"
      "                   keep every non-zero block); a dropped block moves its vertex by at\n"
      "                   most 18*T metres per joint (9 entries, each |R - I| <= 2)\n"
      "  --json           print the summary as JSON\n");
}

bool parse_count(const char* text, std::uint32_t* out) {
  char* end = nullptr;
  errno = 0;
  const unsigned long value = std::strtoul(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || text[0] == '-' || value > 100000) return false;
  *out = static_cast<std::uint32_t>(value);
  return true;
}

}  // namespace

int run_rig(int argc, char** argv) {
  std::string input, output;
  SmplxImportOptions options;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "t2mx-convert rig: %s needs a value\n", arg.c_str());
        return nullptr;
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      print_rig_help();
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      const char* v = value();
      if (v == nullptr) return 2;
      output = v;
    } else if (arg == "--betas" || arg == "--expression") {
      const char* v = value();
      if (v == nullptr) return 2;
      if (!parse_count(v, arg == "--betas" ? &options.max_betas : &options.max_expression)) {
        std::fprintf(stderr, "t2mx-convert rig: %s '%s' is not a count\n", arg.c_str(), v);
        return 2;
      }
    } else if (arg == "--posedirs") {
      const char* v = value();
      if (v == nullptr) return 2;
      const std::string type = v;
      if (type != "fp16" && type != "fp32") {
        std::fprintf(stderr, "t2mx-convert rig: --posedirs must be fp16 or fp32, not '%s'\n", v);
        return 2;
      }
      options.posedirs_fp16 = type == "fp16";
    } else if (arg == "--posedirs-drop") {
      const char* v = value();
      if (v == nullptr) return 2;
      char* end = nullptr;
      options.posedirs_drop_threshold = std::strtof(v, &end);
      if (end == v || *end != '\0' || !(options.posedirs_drop_threshold >= 0.0f)) {
        std::fprintf(stderr, "t2mx-convert rig: --posedirs-drop '%s' is not a number >= 0\n", v);
        return 2;
      }
    } else if (arg == "--json") {
      json = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "t2mx-convert rig: unexpected option '%s' (see --help)\n", arg.c_str());
      return 2;
    } else if (input.empty()) {
      input = arg;
    } else {
      std::fprintf(stderr, "t2mx-convert rig: unexpected argument '%s' (see --help)\n",
                   arg.c_str());
      return 2;
    }
  }
  if (input.empty() || output.empty()) {
    std::fprintf(stderr, "t2mx-convert rig: MODEL.npz and -o FILE are required (see --help)\n");
    return 2;
  }
  exporter::NpzReadOptions read_options;
  read_options.keys = smplx_model_keys();
  Result<exporter::NpzArchive> archive = exporter::read_npz_file(input.c_str(), read_options);
  if (!archive.ok()) {
    std::fprintf(stderr, "t2mx-convert rig: %s\n", archive.status().message());
    return 1;
  }
  const std::size_t slash = input.find_last_of('/');
  options.source_name = slash == std::string::npos ? input : input.substr(slash + 1);
  std::vector<std::string> notes;
  Result<rig::RigSource> source = import_smplx_npz(*archive, options, &notes);
  if (!source.ok()) {
    std::fprintf(stderr, "t2mx-convert rig: %s: %s\n", input.c_str(), source.status().message());
    return 1;
  }
  for (const std::string& note : notes)
    std::fprintf(stderr, "t2mx-convert rig: note: %s\n", note.c_str());
  const Status written = rig::write_rig_file(*source, output.c_str());
  if (!written.is_ok()) {
    std::fprintf(stderr, "t2mx-convert rig: %s\n", written.message());
    return 1;
  }
  std::size_t corrective_vertices = 0;
  for (const rig::JointCorrectiveSource& joint : source->correctives) {
    corrective_vertices += joint.vertices.size();
  }
  if (json) {
    // The path through json_string: quotes, control bytes and invalid UTF-8 in a file name
    // stay valid JSON.
    std::printf(
        "{\"output\": %s, \"vertices\": %u, \"faces\": %zu, \"betas\": %u, "
        "\"expression\": %u, \"corrective_joints\": %zu, \"corrective_vertex_blocks\": %zu, "
        "\"posedirs\": \"%s\"}\n",
        exporter::json_string(output).c_str(), source->num_vertices, source->faces.size() / 3,
        source->shape.num_components, source->expression.num_components, source->correctives.size(),
        corrective_vertices, options.posedirs_fp16 ? "fp16" : "fp32");
  } else {
    std::printf(
        "wrote %s: %u vertices, %zu faces, %u betas, %u expression, pose correctives for %zu "
        "joints (%zu joint-vertex blocks, %s)\n",
        output.c_str(), source->num_vertices, source->faces.size() / 3,
        source->shape.num_components, source->expression.num_components, source->correctives.size(),
        corrective_vertices, options.posedirs_fp16 ? "fp16" : "fp32");
  }
  return 0;
}

}  // namespace t2mx::converter
