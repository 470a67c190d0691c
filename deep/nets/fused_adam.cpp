#include "maxinfo/deep/nets/fused_adam.hpp"

#include <torch/torch.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

FusedAdam::FusedAdam(std::vector<torch::Tensor> params, AdamSettings settings)
    : params_(std::move(params)), settings_(settings) {
  const AdamSettings& s = settings_;
  if (!(s.learning_rate > 0.0) || !(s.beta1 >= 0.0 && s.beta1 < 1.0) ||
      !(s.beta2 >= 0.0 && s.beta2 < 1.0) || !(s.eps > 0.0)) {
    fail("FusedAdam: needs learning_rate > 0, betas in [0, 1) and eps > 0");
  }
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const torch::Tensor& p = params_[i];
    if (p.scalar_type() != torch::kFloat32 || !p.requires_grad() || !p.is_contiguous()) {
      fail("FusedAdam: parameter " + std::to_string(i) +
           " must be a contiguous float32 tensor that requires gradients");
    }
    exp_avg_.push_back(torch::zeros_like(p));
    exp_avg_sq_.push_back(torch::zeros_like(p));
  }
  param_steps_.assign(params_.size(), 0);
}

void FusedAdam::zero_grad() {
  for (torch::Tensor& p : params_) p.mutable_grad().reset();
}

void FusedAdam::step() {
  torch::NoGradGuard no_grad;
  ++steps_;
  const AdamSettings& s = settings_;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor& p = params_[i];
    const torch::Tensor& g = p.grad();
    if (!g.defined()) continue;
    const auto t = static_cast<double>(++param_steps_[i]);
    const double step_size = s.learning_rate / (1.0 - std::pow(s.beta1, t));
    const double sqrt_bias2 = std::sqrt(1.0 - std::pow(s.beta2, t));
    if (!p.is_cpu()) {
      // The same rule as torch::optim::Adam, as tensor operations.
      exp_avg_[i].mul_(s.beta1).add_(g, 1.0 - s.beta1);
      exp_avg_sq_[i].mul_(s.beta2).addcmul_(g, g, 1.0 - s.beta2);
      p.addcdiv_(exp_avg_[i], (exp_avg_sq_[i].sqrt() / sqrt_bias2).add_(s.eps), -step_size);
      continue;
    }
    const torch::Tensor gc = g.contiguous();
    const Eigen::Index n = p.numel();
    Eigen::Map<Eigen::ArrayXf> w(p.data_ptr<float>(), n);
    Eigen::Map<const Eigen::ArrayXf> grad(gc.data_ptr<float>(), n);
    Eigen::Map<Eigen::ArrayXf> m(exp_avg_[i].data_ptr<float>(), n);
    Eigen::Map<Eigen::ArrayXf> v(exp_avg_sq_[i].data_ptr<float>(), n);
    const auto b1 = static_cast<float>(s.beta1), c1 = static_cast<float>(1.0 - s.beta1);
    const auto b2 = static_cast<float>(s.beta2), c2 = static_cast<float>(1.0 - s.beta2);
    const auto eps = static_cast<float>(s.eps), lr = static_cast<float>(step_size);
    const auto inv_sqrt_bias2 = static_cast<float>(1.0 / sqrt_bias2);
    // Blocks of 4096 keep the three statements' operands in L1 between passes.
    constexpr Eigen::Index kBlock = 4096;
    for (Eigen::Index o = 0; o < n; o += kBlock) {
      const Eigen::Index len = std::min(kBlock, n - o);
      auto ms = m.segment(o, len);
      auto vs = v.segment(o, len);
      const auto gs = grad.segment(o, len);
      ms = ms * b1 + gs * c1;
      vs = vs * b2 + gs.square() * c2;
      w.segment(o, len) -= lr * ms / (vs.sqrt() * inv_sqrt_bias2 + eps);
    }
  }
}

void FusedAdam::save(torch::serialize::OutputArchive& archive) const {
  archive.write("steps", torch::tensor(steps_, torch::kInt64));
  archive.write("param_steps", torch::tensor(param_steps_, torch::kInt64));
  for (std::size_t i = 0; i < params_.size(); ++i) {
    archive.write("exp_avg/" + std::to_string(i), exp_avg_[i], /*is_buffer=*/true);
    archive.write("exp_avg_sq/" + std::to_string(i), exp_avg_sq_[i], /*is_buffer=*/true);
  }
}

void FusedAdam::load(torch::serialize::InputArchive& archive) {
  torch::Tensor steps, param_steps;
  archive.read("steps", steps);
  archive.read("param_steps", param_steps);
  if (param_steps.numel() != static_cast<std::int64_t>(params_.size()))
    fail("FusedAdam: the saved state is for " + std::to_string(param_steps.numel()) +
         " parameters, this optimiser has " + std::to_string(params_.size()));
  std::vector<torch::Tensor> m(params_.size()), v(params_.size());
  for (std::size_t i = 0; i < params_.size(); ++i) {
    archive.read("exp_avg/" + std::to_string(i), m[i], /*is_buffer=*/true);
    archive.read("exp_avg_sq/" + std::to_string(i), v[i], /*is_buffer=*/true);
    if (!m[i].sizes().equals(params_[i].sizes()) || !v[i].sizes().equals(params_[i].sizes())) {
      fail("FusedAdam: the saved moments of parameter " + std::to_string(i) +
           " do not match its shape");
    }
  }
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    exp_avg_[i].copy_(m[i]);
    exp_avg_sq_[i].copy_(v[i]);
  }
  steps_ = steps.item<std::int64_t>();
  for (std::size_t i = 0; i < params_.size(); ++i)
    param_steps_[i] = param_steps[static_cast<std::int64_t>(i)].item<std::int64_t>();
}

}  // namespace maxinfo::deep
