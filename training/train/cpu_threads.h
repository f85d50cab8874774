// CPU thread set-up for every LibTorch command (training stages, evaluation).
//
// LibTorch parallelises its own loops with OpenMP, and Debian's OpenBLAS (the BLAS LibTorch
// calls here, chosen by /etc/alternatives) starts a second pool for every sgemm. With both
// pools as wide as the machine, OpenMP's spinning workers and OpenBLAS's threads fight over the
// cores: on the 2-core machine a `small` GPT step was ~40% slower with 2 + 2 threads than with
// 2 LibTorch threads and a one-thread BLAS (models_step_benchmark with OPENBLAS_NUM_THREADS and
// T2MX_STEP_THREADS; numbers in training/models/README.md).
#pragma once

namespace t2mx::train {

// Sets LibTorch's intra-op threads to `threads` (> 0; otherwise LibTorch's default stays) and,
// when LibTorch then uses more than one thread and OpenBLAS is loaded, gives OpenBLAS one
// thread. Returns the BLAS thread count it set, 0 when it left the BLAS alone.
int configure_cpu_threads(int threads);

}  // namespace t2mx::train
