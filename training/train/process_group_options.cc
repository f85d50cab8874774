// Data-parallel options and their check (see process_group_options.h).
#include "training/train/process_group_options.h"

#include <cstdlib>

namespace t2mx::train {

bool parse_host_port(const std::string& text, HostPort* out) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) return false;
  char* end = nullptr;
  const long port = std::strtol(text.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || port < 1 || port > 65535) return false;
  out->host = text.substr(0, colon);
  out->port = static_cast<int>(port);
  return true;
}

Status check_process_group_options(const ProcessGroupOptions& options) {
  if (options.world_size < 1) {
    return Status::error(StatusCode::kInvalidArgument, "--world-size %d must be at least 1",
                         options.world_size);
  }
  if (options.rank < 0 || options.rank >= options.world_size) {
    return Status::error(StatusCode::kInvalidArgument, "--rank %d is not in [0, %d)", options.rank,
                         options.world_size);
  }
  if (options.timeout_seconds < 1) {
    return Status::error(StatusCode::kInvalidArgument, "--peer-timeout %d must be at least 1",
                         options.timeout_seconds);
  }
  if (options.world_size == 1) return Status::success();
  if (options.master.empty() == options.store_file.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--world-size %d needs one of --master HOST:PORT (rank 0's address) "
                         "or --store-file PATH",
                         options.world_size);
  }
  HostPort address;
  if (!options.master.empty() && !parse_host_port(options.master, &address)) {
    return Status::error(StatusCode::kInvalidArgument, "--master '%s' is not HOST:PORT",
                         options.master.c_str());
  }
  return Status::success();
}

}  // namespace t2mx::train
