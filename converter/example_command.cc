// `t2mx-convert example -o FILE [--seed N] [--config tiny|small]`: writes a complete, valid
// model of every module with seeded random weights; its provenance says exactly that. The
// written file is loaded back through the runtime's verifier before success is reported.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_serializer.h"
#include "runtime/model/model.h"

namespace t2mx::converter {
namespace {

void print_help() {
  std::printf(
      "usage: t2mx-convert example -o FILE [--seed N] [--config tiny|small|paper]\n"
      "Writes a complete .t2mx model (text encoder + tokenizer, GPT base and body/hand/face\n"
      "branches, VQ decoders and codebooks, feature layouts and statistics) with seeded random\n"
      "weights, int8 and packed exactly as `t2mx-convert model` writes trained ones. Not a\n"
      "trained model: its provenance says so.\n"
      "  tiny   a few hundred KB (tests, QEMU)\n"
      "  small  a few MB\n"
      "  paper  the paper's sizes (GPT 9 + 3x9 blocks, width 512, ~114.5 M weights; CLIP\n"
      "         ViT-B/32-size text tower with CLIP's BPE), for performance work\n"
      "Defaults: --seed 1 --config tiny.\n");
}

}  // namespace

int run_example(int argc, char** argv) {
  std::string output, config_name = "tiny";
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "t2mx-convert example: %s needs a value\n", flag);
        return nullptr;
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      print_help();
      return 0;
    } else if (arg == "-o" || arg == "--output") {
      const char* v = value("-o");
      if (v == nullptr) return 2;
      output = v;
    } else if (arg == "--seed") {
      const char* v = value("--seed");
      if (v == nullptr) return 2;
      char* end = nullptr;
      errno = 0;
      seed = std::strtoull(v, &end, 10);
      if (errno != 0 || end == v || *end != '\0' || v[0] == '-') {
        std::fprintf(stderr, "t2mx-convert example: --seed '%s' is not a non-negative integer\n",
                     v);
        return 2;
      }
    } else if (arg == "--config") {
      const char* v = value("--config");
      if (v == nullptr) return 2;
      config_name = v;
    } else {
      std::fprintf(stderr, "t2mx-convert example: unexpected argument '%s' (see --help)\n",
                   arg.c_str());
      return 2;
    }
  }
  if (output.empty()) {
    std::fprintf(stderr, "t2mx-convert example: -o FILE is required (see --help)\n");
    return 2;
  }
  ExampleConfig config;
  try {
    config = example_config(config_name);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "t2mx-convert example: %s\n", e.what());
    return 2;
  }
  std::unique_ptr<fb::ModelT> model;
  try {
    model = make_example_model(config, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "t2mx-convert example: %s\n", e.what());
    return 1;
  }
  const Status written = write_model_file(output, *model);
  if (!written.is_ok()) {
    std::fprintf(stderr, "t2mx-convert example: %s\n", written.message());
    return 1;
  }
  // The writer does not validate; the runtime's loader is the judge of what was written.
  auto loaded = model::Model::load(output.c_str());
  if (!loaded.ok()) {
    std::fprintf(stderr, "t2mx-convert example: wrote an invalid model: %s\n",
                 loaded.status().message());
    return 1;
  }
  std::fprintf(stderr, "t2mx-convert example: wrote %s (%zu bytes, config %s, seed %llu)\n",
               output.c_str(), loaded->size(), config_name.c_str(),
               static_cast<unsigned long long>(seed));
  return 0;
}

}  // namespace t2mx::converter
