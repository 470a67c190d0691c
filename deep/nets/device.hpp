#pragma once

// The compute device of the deep module (--device): cpu by default, cuda only when the linked
// libtorch was built with it and a GPU is visible.

#include <c10/core/Device.h>

#include <string>

namespace maxinfo::deep {

// The device named by name ("cpu", "cuda" or "cuda:N"); UsageError when cuda is asked for but
// torch::cuda::is_available() is false, or the name is unknown.
c10::Device choose_device(const std::string& name);

// True when the linked libtorch can run on a CUDA GPU here.
bool cuda_available();

}  // namespace maxinfo::deep
