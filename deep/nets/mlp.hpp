#pragma once

// A plain multilayer perceptron and the target-network helpers (Polyak averaging) shared by the
// SAC-style networks. Initialisation follows jaxrl (the official MaxInfoRL code's base): every
// kernel orthogonal with gain sqrt(2) unless told otherwise, biases zero.

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>

#include <cstdint>
#include <vector>

#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {

// Hidden-layer nonlinearity: ReLU for SAC's actor and critic, SiLU for the dynamics ensemble.
enum class Activation { relu, silu };

// The fused-layer form of activation (deep/nets/gemm.hpp).
Nonlinearity nonlinearity(Activation activation);

// Shape and style of an Mlp.
struct MlpOptions {
  std::int64_t in = 0;               // input width (> 0)
  std::vector<std::int64_t> hidden;  // hidden widths, each > 0 (may be empty: one linear map)
  std::int64_t out = 0;              // output width (> 0)
  // The nonlinearity between layers.
  Activation activation = Activation::relu;
  bool activate_output = false;             // also apply the activation after the last layer
  double output_gain = 1.4142135623730951;  // orthogonal gain of the last layer (sqrt 2 = jaxrl's)
};

// in -> hidden... -> out, the activation between layers (and after the last if asked).
class MlpImpl : public torch::nn::Module {
 public:
  // Builds and initialises the layers on device; UsageError on a non-positive width.
  explicit MlpImpl(MlpOptions options, c10::Device device = c10::Device(c10::kCPU));
  // Maps [..., in] to [..., out].
  torch::Tensor forward(const torch::Tensor& x);
  // The options it was built with.
  const MlpOptions& options() const { return options_; }

 private:
  MlpOptions options_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

// target <- (1 - tau) target + tau source over all parameters (same order and shapes, else
// Error); tau in [0, 1]. No gradient is recorded.
void polyak_update(torch::nn::Module& target, const torch::nn::Module& source, double tau);

// target <- source over all parameters (polyak_update with tau = 1).
void hard_update(torch::nn::Module& target, const torch::nn::Module& source);

// The device of module's first parameter (cpu when it has none); our modules keep all on one.
c10::Device device_of(const torch::nn::Module& module);

// Marks every parameter of module as not requiring gradients (target networks are never trained
// by backpropagation, so their gradients would be wasted work).
void freeze_parameters(torch::nn::Module& module);

}  // namespace maxinfo::deep
