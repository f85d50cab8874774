// Fixtures for the GPT suites: example models made in memory by the project's own writer and
// loaded through the runtime's loader, as a device would load them from a mapped file.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_serializer.h"
#include "runtime/gpt/gpt_model.h"
#include "runtime/model/model.h"

namespace t2mx::gpt::testing {

// A loaded model and its prepared GPT, owning the (64-byte aligned) bytes they use.
class LoadedModel {
 public:
  explicit LoadedModel(const std::vector<std::uint8_t>& bytes)
      : storage_(
            static_cast<std::uint8_t*>(std::aligned_alloc(64, (bytes.size() + 63) / 64 * 64))) {
    std::memcpy(storage_.get(), bytes.data(), bytes.size());
    auto model = model::Model::load_from_bytes(storage_.get(), bytes.size());
    if (!model.ok()) {
      error_ = model.status().message();
      return;
    }
    model_.emplace(std::move(model).value());
    auto gpt = GptModel::prepare(*model_);
    if (!gpt.ok()) {
      error_ = gpt.status().message();
      return;
    }
    gpt_ = std::move(gpt).value();
  }
  bool ok() const { return gpt_ != nullptr; }
  const std::string& error() const { return error_; }
  const GptModel& gpt() const { return *gpt_; }
  const model::Model& model() const { return *model_; }

 private:
  struct Free {
    void operator()(std::uint8_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint8_t, Free> storage_;
  std::optional<model::Model> model_;
  std::unique_ptr<GptModel> gpt_;
  std::string error_;
};

inline std::vector<std::uint8_t> example_bytes(const char* config, std::uint64_t seed) {
  return converter::serialize_model(
      *converter::make_example_model(converter::example_config(config), seed));
}

}  // namespace t2mx::gpt::testing
