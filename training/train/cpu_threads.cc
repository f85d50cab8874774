// LibTorch + OpenBLAS thread set-up (cpu_threads.h).
#include "training/train/cpu_threads.h"

#include <dlfcn.h>

#include <torch/torch.h>

namespace t2mx::train {

int configure_cpu_threads(int threads) {
  if (threads > 0) torch::set_num_threads(threads);
  if (torch::get_num_threads() <= 1) return 0;
  // Looked up at run time: the BLAS behind libblas.so.3 is the machine's choice, and only
  // OpenBLAS has this entry point.
  using SetThreads = void (*)(int);
  auto set_blas_threads =
      reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set_blas_threads == nullptr) return 0;
  set_blas_threads(1);
  return 1;
}

}  // namespace t2mx::train
