// Fuzz target: the training configuration's key=value parser and its validation, and the
// text form of an accepted configuration read back (it must give the same text).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "training/models/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  t2mx::Result<t2mx::models::ModelConfig> config = t2mx::models::config_from_text(text);
  if (!config.ok()) return 0;
  (void)t2mx::models::validate_config(*config);
  const std::string written = t2mx::models::config_to_text(*config);
  t2mx::Result<t2mx::models::ModelConfig> back = t2mx::models::config_from_text(written);
  if (!back.ok() || t2mx::models::config_to_text(*back) != written) __builtin_trap();
  return 0;
}
