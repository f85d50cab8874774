// Atomic LibTorch checkpoints (see checkpoint.h).
#include "training/train/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "training/train/torch_errors.h"

namespace t2mx::train {
namespace {

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

// Writes all of `bytes` to `path` and fsyncs it.
Status write_file_synced(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::error(StatusCode::kIoError, "cannot create %s: %s", path.c_str(),
                         std::strerror(errno));
  }
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      ::unlink(path.c_str());
      return Status::error(StatusCode::kIoError, "cannot write %s: %s", path.c_str(),
                           std::strerror(saved));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int saved = errno;
    ::unlink(path.c_str());
    return Status::error(StatusCode::kIoError, "cannot sync %s: %s", path.c_str(),
                         std::strerror(saved));
  }
  return Status::success();
}

// fsync of the folder holding `path`, so the rename itself is durable.
void sync_parent_folder(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // durability of the rename is best effort; the file itself is synced
  ::fsync(fd);
  ::close(fd);
}

at::Tensor torch_cpu_generator_state() {
  at::Generator generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  return generator.get_state();
}

void set_torch_cpu_generator_state(const at::Tensor& state) {
  at::Generator generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  generator.set_state(state);
}

// Every parameter and buffer of `module` by dotted name, with its shape.
std::vector<std::pair<std::string, std::vector<std::int64_t>>> tensor_shapes(
    const torch::nn::Module& module) {
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> shapes;
  for (const auto& item : module.named_parameters()) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  for (const auto& item : module.named_buffers()) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  return shapes;
}

Result<std::string> read_string(torch::serialize::InputArchive& archive, const std::string& key) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString()) {
    return Status::error(StatusCode::kInvalidFile, "checkpoint entry '%s' is missing or not text",
                         key.c_str());
  }
  return value.toStringRef();
}

Result<std::int64_t> read_int(torch::serialize::InputArchive& archive, const std::string& key) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isInt()) {
    return Status::error(StatusCode::kInvalidFile,
                         "checkpoint entry '%s' is missing or not an integer", key.c_str());
  }
  return value.toInt();
}

Result<CheckpointMeta> read_meta(torch::serialize::InputArchive& archive) {
  T2MX_ASSIGN_OR_RETURN(const std::int64_t version, read_int(archive, "t2mx_checkpoint"));
  if (version != kCheckpointFormatVersion) {
    return Status::error(
        StatusCode::kUnsupportedVersion, "checkpoint format version %lld (this build reads %lld)",
        static_cast<long long>(version), static_cast<long long>(kCheckpointFormatVersion));
  }
  CheckpointMeta meta;
  T2MX_ASSIGN_OR_RETURN(meta.stage, read_string(archive, "stage"));
  T2MX_ASSIGN_OR_RETURN(meta.step, read_int(archive, "step"));
  T2MX_ASSIGN_OR_RETURN(const std::int64_t seed, read_int(archive, "seed"));
  meta.seed = static_cast<std::uint64_t>(seed);
  T2MX_ASSIGN_OR_RETURN(meta.config_text, read_string(archive, "config"));
  for (const std::string& key : archive.keys()) {
    if (key.rfind("note_", 0) != 0) continue;
    T2MX_ASSIGN_OR_RETURN(meta.notes[key.substr(5)], read_string(archive, key));
  }
  return meta;
}

Result<torch::serialize::InputArchive> open_archive(const std::string& path) {
  if (::access(path.c_str(), R_OK) != 0) {
    return Status::error(errno == ENOENT ? StatusCode::kNotFound : StatusCode::kIoError,
                         "cannot read checkpoint %s: %s", path.c_str(), std::strerror(errno));
  }
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path, torch::Device(torch::kCPU));
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInvalidFile, "%s is not a LibTorch archive: %.120s",
                         path.c_str(), torch_error_message(e).c_str());
  }
  return archive;
}

Status restore_parts(torch::serialize::InputArchive& archive, const CheckpointParts& parts) {
  for (const auto& [name, module] : parts.modules) {
    const std::string key = "module_" + name;
    torch::serialize::InputArchive nested;
    if (!archive.try_read(key, nested)) {
      return Status::error(StatusCode::kInvalidFile, "checkpoint has no '%s'", key.c_str());
    }
    const auto expected = tensor_shapes(*module);
    try {
      module->load(nested);
    } catch (const std::exception& e) {
      return Status::error(StatusCode::kInvalidFile, "'%s' does not fit the module: %.120s",
                           key.c_str(), torch_error_message(e).c_str());
    }
    // Module::load replaces each tensor with the stored one whatever its shape: check shapes.
    const auto loaded = tensor_shapes(*module);
    for (std::size_t i = 0; i < expected.size() && i < loaded.size(); ++i) {
      if (expected[i] != loaded[i]) {
        return Status::error(StatusCode::kInvalidFile, "'%s' tensor '%s' has another shape",
                             key.c_str(), expected[i].first.c_str());
      }
    }
  }
  for (const auto& [name, optimizer] : parts.optimizers) {
    const std::string key = "optimizer_" + name;
    torch::serialize::InputArchive nested;
    if (!archive.try_read(key, nested)) {
      return Status::error(StatusCode::kInvalidFile, "checkpoint has no '%s'", key.c_str());
    }
    try {
      optimizer->load(nested);
    } catch (const std::exception& e) {
      return Status::error(StatusCode::kInvalidFile, "'%s' does not fit the optimizer: %.120s",
                           key.c_str(), torch_error_message(e).c_str());
    }
  }
  for (const auto& [name, generator] : parts.generators) {
    const std::string key = "rng_" + name;
    T2MX_ASSIGN_OR_RETURN(const std::string text, read_string(archive, key));
    std::istringstream stream(text);
    std::mt19937_64 restored;
    stream >> restored;
    if (stream.fail()) {
      return Status::error(StatusCode::kInvalidFile, "'%s' is not a mt19937_64 state", key.c_str());
    }
    *generator = restored;
  }
  if (parts.torch_cpu_generator) {
    torch::Tensor state;
    if (!archive.try_read("rng_torch_cpu", state)) {
      return Status::error(StatusCode::kInvalidFile, "checkpoint has no 'rng_torch_cpu'");
    }
    try {
      set_torch_cpu_generator_state(state);
    } catch (const std::exception& e) {
      return Status::error(StatusCode::kInvalidFile,
                           "'rng_torch_cpu' is not a generator "
                           "state: %.120s",
                           torch_error_message(e).c_str());
    }
  }
  return Status::success();
}

}  // namespace

Status save_checkpoint(const std::string& path, const CheckpointMeta& meta,
                       const CheckpointParts& parts) {
  for (const auto& [note, text] : meta.notes) {
    if (!valid_name(note)) {
      return Status::error(StatusCode::kInvalidArgument, "checkpoint note name '%s'", note.c_str());
    }
  }
  for (const auto& item : parts.modules) {
    if (!valid_name(item.first)) {
      return Status::error(StatusCode::kInvalidArgument, "module name '%s'", item.first.c_str());
    }
  }
  for (const auto& item : parts.optimizers) {
    if (!valid_name(item.first)) {
      return Status::error(StatusCode::kInvalidArgument, "optimizer name '%s'", item.first.c_str());
    }
  }
  for (const auto& item : parts.generators) {
    if (!valid_name(item.first) || item.first == "torch_cpu") {
      return Status::error(StatusCode::kInvalidArgument, "generator name '%s'", item.first.c_str());
    }
  }
  std::string bytes;
  try {
    torch::serialize::OutputArchive archive;
    archive.write("t2mx_checkpoint", c10::IValue(kCheckpointFormatVersion));
    archive.write("stage", c10::IValue(meta.stage));
    archive.write("step", c10::IValue(meta.step));
    archive.write("seed", c10::IValue(static_cast<std::int64_t>(meta.seed)));
    archive.write("config", c10::IValue(meta.config_text));
    for (const auto& [note, text] : meta.notes) archive.write("note_" + note, c10::IValue(text));
    for (const auto& [name, module] : parts.modules) {
      torch::serialize::OutputArchive nested;
      module->save(nested);
      archive.write("module_" + name, nested);
    }
    for (const auto& [name, optimizer] : parts.optimizers) {
      torch::serialize::OutputArchive nested;
      optimizer->save(nested);
      archive.write("optimizer_" + name, nested);
    }
    for (const auto& [name, generator] : parts.generators) {
      std::ostringstream stream;
      stream << *generator;
      archive.write("rng_" + name, c10::IValue(stream.str()));
    }
    if (parts.torch_cpu_generator) {
      archive.write("rng_torch_cpu", torch_cpu_generator_state(), /*is_buffer=*/true);
    }
    archive.save_to([&bytes](const void* data, std::size_t size) {
      bytes.append(static_cast<const char*>(data), size);
      return size;
    });
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "serialising checkpoint %s: %.120s", path.c_str(),
                         torch_error_message(e).c_str());
  }
  const std::string temp = path + ".tmp";
  T2MX_RETURN_IF_ERROR(write_file_synced(temp, bytes));
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot rename %s onto %s: %s", temp.c_str(),
                         path.c_str(), std::strerror(saved));
  }
  sync_parent_folder(path);
  return Status::success();
}

Result<CheckpointMeta> load_checkpoint(const std::string& path, const CheckpointParts& parts,
                                       const std::string& expected_stage) {
  T2MX_ASSIGN_OR_RETURN(torch::serialize::InputArchive archive, open_archive(path));
  T2MX_ASSIGN_OR_RETURN(CheckpointMeta meta, read_meta(archive));
  if (!expected_stage.empty() && meta.stage != expected_stage) {
    return Status::error(StatusCode::kInvalidFile, "%s holds stage '%s', not '%s'", path.c_str(),
                         meta.stage.c_str(), expected_stage.c_str());
  }
  const Status restored = restore_parts(archive, parts);
  if (!restored.is_ok()) return restored.with_context("%s", path.c_str());
  return meta;
}

Result<CheckpointMeta> read_checkpoint_meta(const std::string& path) {
  T2MX_ASSIGN_OR_RETURN(torch::serialize::InputArchive archive, open_archive(path));
  return read_meta(archive);
}

}  // namespace t2mx::train
