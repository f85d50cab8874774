// Where a data-parallel training process finds its peers (process_group.h joins them), and the
// check of those options: torch-free, so the command line can check them before LibTorch starts.
#pragma once

#include <string>

#include "runtime/core/status.h"

namespace t2mx::train {

struct ProcessGroupOptions {
  int world_size = 1;
  int rank = 0;
  std::string master;         // HOST:PORT of rank 0's TCPStore (rank 0 listens there)
  std::string store_file;     // or: a FileStore path (fresh; on a filesystem every rank sees)
  std::string interface;      // network interface Gloo binds ("" : the address that reaches
                              // --master; loopback for a FileStore)
  int timeout_seconds = 300;  // longest wait for a peer, in rendezvous and in each collective
  int local_rank = -1;        // this rank's index on its machine (--local-rank, $LOCAL_RANK);
                              // -1: not given (the rank stands in for it)
  int cuda_device = -1;       // the GPU this rank trains on (--device cuda; set by the stage);
                              // >= 0: the collectives run there, on NCCL where LibTorch has it,
                              // else on Gloo through CPU copies. -1: CPU tensors, Gloo
};

// Errors (kInvalidArgument, naming the option): world size < 1, rank outside [0, world), a
// world > 1 with neither or both of master / store_file, a master that is not HOST:PORT, a
// timeout < 1.
Status check_process_group_options(const ProcessGroupOptions& options);

struct HostPort {
  std::string host;
  int port = 0;
};
// "HOST:PORT" (the last colon splits; port 1..65535); false otherwise.
bool parse_host_port(const std::string& text, HostPort* out);

}  // namespace t2mx::train
