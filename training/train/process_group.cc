// Data-parallel processes on c10d's Gloo or NCCL group (see process_group.h).
#include "training/train/process_group.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#ifdef USE_C10D_NCCL  // defined by LibTorch's targets when it is built with NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "platform/clock.h"
#include "training/train/torch_errors.h"

namespace t2mx::train {
namespace {

bool is_loopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

// c10d's message without its "[./gloo/transport/tcp/pair.cc:589] " source prefix (the part
// that fits in a Status is the part a user can act on).
std::string c10d_message(const std::exception& error) {
  std::string text = torch_error_message(error);
  const std::size_t end = text.find("] ");
  if (!text.empty() && text[0] == '[' && end != std::string::npos) text.erase(0, end + 2);
  return text;
}

}  // namespace

// The store and one c10d group: NCCL for a rank on a GPU where LibTorch has NCCL, else Gloo.
// The calls wait for the collective (the two groups' Work types differ between LibTorch
// versions, so they do not leave here).
struct ProcessGroup::Connection {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;
#ifdef USE_C10D_NCCL
  c10::intrusive_ptr<c10d::ProcessGroupNCCL> nccl;
#endif
  torch::Device device = torch::kCPU;  // where the collectives' tensors must be

  // Calls `collective(group)` on this connection's group and waits for what it returns.
  template <typename Collective>
  void run(Collective collective) {
#ifdef USE_C10D_NCCL
    if (nccl) {
      collective(*nccl)->wait();
      return;
    }
#endif
    collective(*gloo)->wait();
  }

  void make_gloo(const ProcessGroupOptions& options, const HostPort& address,
                 std::chrono::milliseconds timeout) {
    auto gloo_options = c10d::ProcessGroupGloo::Options::create(timeout);
    auto& devices = gloo_options->devices;
    if (!options.interface.empty()) {
      devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(options.interface));
    } else if (!options.store_file.empty() || is_loopback(address.host)) {
      devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    } else {
      devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    }
    gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(store, options.rank, options.world_size,
                                                       gloo_options);
  }

#ifdef USE_C10D_NCCL
  void make_nccl(const ProcessGroupOptions& options, std::chrono::milliseconds timeout) {
    // A collective that outlives the timeout throws from wait() (a Status here) instead of
    // blocking: NCCL_BLOCKING_WAIT before LibTorch 2.2, TORCH_NCCL_BLOCKING_WAIT after; a value
    // the user set wins.
    setenv("NCCL_BLOCKING_WAIT", "1", /*overwrite=*/0);
    setenv("TORCH_NCCL_BLOCKING_WAIT", "1", /*overwrite=*/0);
    auto nccl_options = c10d::ProcessGroupNCCL::Options::create();
    nccl_options->timeout = timeout;
    nccl = c10::make_intrusive<c10d::ProcessGroupNCCL>(store, options.rank, options.world_size,
                                                       nccl_options);
    device = torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(options.cuda_device));
  }
#endif
};

Result<std::unique_ptr<ProcessGroup>> ProcessGroup::connect(const ProcessGroupOptions& options) {
  T2MX_RETURN_IF_ERROR(check_process_group_options(options));
  if (options.world_size == 1) {
    return std::unique_ptr<ProcessGroup>(new ProcessGroup(options, nullptr));
  }
  const std::chrono::milliseconds timeout(std::int64_t{options.timeout_seconds} * 1000);
  auto connection = std::make_unique<Connection>();
  const std::string where = options.store_file.empty() ? "--master " + options.master
                                                       : "--store-file " + options.store_file;
  try {
    HostPort address;
    if (options.store_file.empty()) {
      parse_host_port(options.master, &address);
      c10d::TCPStoreOptions store;
      store.port = static_cast<std::uint16_t>(address.port);
      store.isServer = options.rank == 0;
      store.numWorkers = static_cast<std::size_t>(options.world_size);
      store.waitWorkers = true;
      store.timeout = timeout;
      connection->store = c10::make_intrusive<c10d::TCPStore>(address.host, store);
    } else {
      connection->store =
          c10::make_intrusive<c10d::FileStore>(options.store_file, options.world_size);
      connection->store->setTimeout(timeout);
    }
#ifdef USE_C10D_NCCL
    if (options.cuda_device >= 0) {
      connection->make_nccl(options, timeout);
    } else {
      connection->make_gloo(options, address, timeout);
    }
#else
    connection->make_gloo(options, address, timeout);
#endif
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kIoError,
                         "rank %d of %d: joining the group through %s failed (every rank must "
                         "start within --peer-timeout %d s): %.100s",
                         options.rank, options.world_size, where.c_str(), options.timeout_seconds,
                         c10d_message(e).c_str());
  }
  return std::unique_ptr<ProcessGroup>(new ProcessGroup(options, std::move(connection)));
}

ProcessGroup::ProcessGroup(const ProcessGroupOptions& options,
                           std::unique_ptr<Connection> connection)
    : rank_(options.rank),
      world_size_(options.world_size),
      timeout_seconds_(options.timeout_seconds),
      connection_(std::move(connection)) {}

ProcessGroup::~ProcessGroup() = default;

std::string ProcessGroup::describe() const {
  return "rank " + std::to_string(rank_) + " of " + std::to_string(world_size_);
}

namespace {

// Adds the time from construction to destruction to `seconds`, however the scope is left.
class CommunicationTimer {
 public:
  explicit CommunicationTimer(double* seconds)
      : seconds_(seconds), start_(platform::monotonic_ns()) {}
  ~CommunicationTimer() { *seconds_ += (platform::monotonic_ns() - start_) * 1e-9; }
  CommunicationTimer(const CommunicationTimer&) = delete;
  CommunicationTimer& operator=(const CommunicationTimer&) = delete;

 private:
  double* seconds_;
  std::int64_t start_;
};

}  // namespace

Status ProcessGroup::reduce(torch::Tensor& tensor, bool max, const char* what) const {
  if (connection_ == nullptr) return Status::success();
  const CommunicationTimer timer(&communication_seconds_);
  try {
    // The group's device: Gloo reduces CPU tensors (a GPU tensor goes through a CPU copy), NCCL
    // the rank's GPU (a CPU tensor, such as the stop flag, goes through a copy there).
    const torch::Device device = connection_->device;
    std::vector<torch::Tensor> buffer = {tensor.device() == device ? tensor.contiguous()
                                                                   : tensor.to(device)};
    c10d::AllreduceOptions options;
    options.reduceOp = max ? c10d::ReduceOp::MAX : c10d::ReduceOp::SUM;
    connection_->run([&](auto& group) { return group.allreduce(buffer, options); });
    if (!buffer[0].is_same(tensor)) tensor.copy_(buffer[0]);
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kIoError,
                         "%s: %s failed, another rank died or stopped answering "
                         "(--peer-timeout %d s): %.90s",
                         describe().c_str(), what, timeout_seconds_, c10d_message(e).c_str());
  }
  return Status::success();
}

Status ProcessGroup::all_reduce_sum(torch::Tensor& tensor, const char* what) {
  return reduce(tensor, /*max=*/false, what);
}

Status ProcessGroup::all_reduce_max(torch::Tensor& tensor, const char* what) {
  return reduce(tensor, /*max=*/true, what);
}

Status ProcessGroup::average_gradients(const std::vector<torch::Tensor>& parameters) {
  if (connection_ == nullptr) return Status::success();
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> gradients;
  gradients.reserve(parameters.size());
  for (const torch::Tensor& parameter : parameters) {
    torch::Tensor& gradient = const_cast<torch::Tensor&>(parameter).mutable_grad();
    // A part this rank's rows did not reach still takes the others' gradient.
    if (!gradient.defined()) gradient = torch::zeros_like(parameter);
    gradients.push_back(gradient);
  }
  std::size_t first = 0;
  while (first < gradients.size()) {
    // A bucket: consecutive gradients of one dtype and device, up to the byte limit.
    std::size_t end = first;
    std::size_t bytes = 0;
    while (end < gradients.size() &&
           gradients[end].scalar_type() == gradients[first].scalar_type() &&
           gradients[end].device() == gradients[first].device() &&
           (end == first || bytes + gradients[end].nbytes() <= kGradientBucketBytes)) {
      bytes += gradients[end].nbytes();
      ++end;
    }
    std::vector<torch::Tensor> flat;
    for (std::size_t i = first; i < end; ++i) flat.push_back(gradients[i].reshape({-1}));
    torch::Tensor bucket = torch::cat(flat);
    T2MX_RETURN_IF_ERROR(reduce(bucket, /*max=*/false, "the gradient all-reduce"));
    bucket.div_(world_size_);
    std::int64_t offset = 0;
    for (std::size_t i = first; i < end; ++i) {
      const std::int64_t count = gradients[i].numel();
      gradients[i].copy_(bucket.slice(0, offset, offset + count).view_as(gradients[i]));
      offset += count;
    }
    first = end;
  }
  return Status::success();
}

Status ProcessGroup::barrier(const char* what) {
  torch::Tensor token = torch::zeros({1});
  return reduce(token, /*max=*/false, what);
}

torch::Tensor ProcessGroup::gather_rows(const torch::Tensor& rows) const {
  if (connection_ == nullptr) return rows;
  const CommunicationTimer timer(&communication_seconds_);
  try {
    std::vector<torch::Tensor> input = {rows.detach().to(connection_->device).contiguous()};
    std::vector<std::vector<torch::Tensor>> output(1);
    for (int r = 0; r < world_size_; ++r) output[0].push_back(torch::empty_like(input[0]));
    connection_->run([&](auto& group) { return group.allgather(output, input); });
    return torch::cat(output[0]).to(rows.device());
  } catch (const std::exception& e) {
    char message[Status::kMessageCapacity];
    std::snprintf(message, sizeof(message),
                  "%s: the all-gather of the batch's rows failed, another rank died or stopped "
                  "answering (--peer-timeout %d s): %.90s",
                  describe().c_str(), timeout_seconds_, c10d_message(e).c_str());
    throw std::runtime_error(message);
  }
}

}  // namespace t2mx::train
