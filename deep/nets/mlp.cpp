#include "maxinfo/deep/nets/mlp.hpp"

#include <torch/nn/init.h>

#include <cmath>
#include <string>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {

Nonlinearity nonlinearity(Activation activation) {
  return activation == Activation::relu ? Nonlinearity::relu : Nonlinearity::silu;
}

MlpImpl::MlpImpl(MlpOptions options, c10::Device device) : options_(std::move(options)) {
  std::vector<std::int64_t> widths{options_.in};
  widths.insert(widths.end(), options_.hidden.begin(), options_.hidden.end());
  widths.push_back(options_.out);
  for (std::int64_t w : widths) {
    if (w <= 0) usage_fail("Mlp: every layer width must be positive, got " + std::to_string(w));
  }
  const double hidden_gain = std::sqrt(2.0);
  for (std::size_t i = 0; i + 1 < widths.size(); ++i) {
    auto layer =
        register_module("fc" + std::to_string(i),
                        torch::nn::Linear(torch::nn::LinearOptions(widths[i], widths[i + 1])));
    torch::NoGradGuard no_grad;
    const bool last = i + 2 == widths.size();
    torch::nn::init::orthogonal_(layer->weight, last ? options_.output_gain : hidden_gain);
    torch::nn::init::zeros_(layer->bias);
    layers_.push_back(layer);
  }
  to(device);
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = x;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const bool act = i + 1 < layers_.size() || options_.activate_output;
    // the activation is fused into the layer: one pass over its output, one autograd node
    h = linear(h, layers_[i]->weight, layers_[i]->bias,
               act ? nonlinearity(options_.activation) : Nonlinearity::none);
  }
  return h;
}

void polyak_update(torch::nn::Module& target, const torch::nn::Module& source, double tau) {
  if (!(tau >= 0.0 && tau <= 1.0))
    fail("polyak_update: tau must lie in [0, 1], got " + std::to_string(tau));
  const auto tp = target.parameters();
  const auto sp = source.parameters();
  if (tp.size() != sp.size()) {
    fail("polyak_update: target has " + std::to_string(tp.size()) + " parameters, source " +
         std::to_string(sp.size()));
  }
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < tp.size(); ++i) {
    if (!tp[i].sizes().equals(sp[i].sizes())) {
      fail("polyak_update: parameter " + std::to_string(i) + " differs in shape");
    }
    // lerp_ is the single fused (1 - tau) t + tau s; tau = 1 copies exactly.
    if (tau == 1.0) {
      tp[i].copy_(sp[i]);
    } else {
      tp[i].lerp_(sp[i], tau);
    }
  }
}

void hard_update(torch::nn::Module& target, const torch::nn::Module& source) {
  polyak_update(target, source, 1.0);
}

c10::Device device_of(const torch::nn::Module& module) {
  const auto params = module.parameters();
  return params.empty() ? c10::Device(c10::kCPU) : params.front().device();
}

void freeze_parameters(torch::nn::Module& module) {
  for (auto& p : module.parameters()) p.requires_grad_(false);
}

}  // namespace maxinfo::deep
