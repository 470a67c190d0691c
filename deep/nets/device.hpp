#pragma once

// The compute device of the deep module (--device): cpu by default, cuda only when the linked
// libtorch was built with it and a GPU is visible.

#include <c10/core/Device.h>

#include <string>

namespace maxinfo::deep {

// The device named by name ("cpu", "cuda" or "cuda:N"); UsageError when cuda is asked for but
// torch::cuda::is_available() is false, or the name is unknown.
c10::Device choose_device(const std::string& name);

// Prepares the process for CPU training with `threads` compute threads (>= 1): libtorch's
// intra-op pool, OpenBLAS's own pool (which torch::set_num_threads does not reach; two pools on two
// cores oversubscribe them) and glibc's allocator, told to keep freed blocks of up to 32 MB
// instead of returning them to the kernel (the ensemble's multi-megabyte temporaries otherwise
// page-fault on every reuse: 2.5x slower maxinfosac updates measured). Returns the OpenBLAS
// thread count it set, or 0 when the BLAS in use is not OpenBLAS.
int configure_cpu_runtime(int threads);

// True when the linked libtorch can run on a CUDA GPU here.
bool cuda_available();

}  // namespace maxinfo::deep
