#include "maxinfo/deep/nets/device.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <torch/cuda.h>
#include <torch/torch.h>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

bool cuda_available() {
  return torch::cuda::is_available();
}

int configure_cpu_runtime(int threads) {
  if (threads < 1) usage_fail("threads = " + std::to_string(threads) + ": expected >= 1");
  torch::set_num_threads(threads);
  // Found at run time so the build does not depend on which BLAS Debian's alternatives select.
  using SetThreads = void (*)(int);
  auto* set_blas = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set_blas != nullptr) set_blas(threads);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  return set_blas != nullptr ? threads : 0;
}

c10::Device choose_device(const std::string& name) {
  if (name == "cpu") return c10::Device(c10::kCPU);
  if (name == "cuda" || name.rfind("cuda:", 0) == 0) {
    if (!cuda_available()) {
      usage_fail(
          "--device " + name +
          ": the linked libtorch has no CUDA support or no GPU is visible; use --device cpu");
    }
    try {
      return c10::Device(name);
    } catch (const std::exception& e) {
      usage_fail("--device " + name + ": " + e.what());
    }
  }
  usage_fail("--device " + name + ": unknown device; allowed: cpu, cuda, cuda:N");
}

}  // namespace maxinfo::deep
