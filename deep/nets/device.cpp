#include "deep/nets/device.hpp"

#include <torch/cuda.h>

#include "core/error.hpp"

namespace maxinfo::deep {

bool cuda_available() {
  return torch::cuda::is_available();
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
