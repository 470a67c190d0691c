#include "deep/nets/tanh_gaussian_actor.hpp"

#include <torch/nn/init.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "deep/nets/gemm.hpp"

namespace maxinfo::deep {

torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std,
                                     const torch::Tensor& pre_tanh) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * std::numbers::pi);
  const torch::Tensor z = (pre_tanh - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = -0.5 * z * z - log_std - half_log_two_pi;
  const torch::Tensor log_det =
      2.0 * (std::numbers::ln2 - pre_tanh - torch::softplus(-2.0 * pre_tanh));
  return (gaussian - log_det).sum(-1);
}

torch::Tensor tanh_gaussian_log_prob_of_action(const torch::Tensor& mean,
                                               const torch::Tensor& log_std,
                                               const torch::Tensor& action) {
  // atanh(±1) is infinite; clamping keeps stored replay actions (clipped to [-1, 1]) usable.
  const torch::Tensor a = torch::clamp(action, -1.0 + 1e-6, 1.0 - 1e-6);
  return tanh_gaussian_log_prob(mean, log_std, torch::atanh(a));
}

TanhGaussianActorImpl::TanhGaussianActorImpl(ActorOptions options, c10::Device device)
    : options_(std::move(options)) {
  if (options_.hidden.empty()) usage_fail("TanhGaussianActor: needs at least one hidden layer");
  if (options_.obs_dim <= 0 || options_.act_dim <= 0) {
    usage_fail("TanhGaussianActor: obs_dim and act_dim must be positive");
  }
  MlpOptions trunk;
  trunk.in = options_.obs_dim;
  trunk.hidden.assign(options_.hidden.begin(), options_.hidden.end() - 1);
  trunk.out = options_.hidden.back();
  trunk.activation = options_.activation;
  trunk.activate_output = true;
  trunk.output_gain = std::sqrt(2.0);
  trunk_ = register_module("trunk", Mlp(trunk));
  const auto head = torch::nn::LinearOptions(options_.hidden.back(), options_.act_dim);
  mean_head_ = register_module("mean", torch::nn::Linear(head));
  log_std_head_ = register_module("log_std", torch::nn::Linear(head));
  {
    // jaxrl initialises both heads orthogonally with gain 1 (final_fc_init_scale).
    torch::NoGradGuard no_grad;
    for (auto* h : {&mean_head_, &log_std_head_}) {
      torch::nn::init::orthogonal_((*h)->weight, 1.0);
      torch::nn::init::zeros_((*h)->bias);
    }
  }
  to(device);
}

std::pair<torch::Tensor, torch::Tensor> TanhGaussianActorImpl::forward(const torch::Tensor& obs) {
  const torch::Tensor h = trunk_->forward(obs);
  return {
      linear(h, mean_head_->weight, mean_head_->bias),
      torch::clamp(linear(h, log_std_head_->weight, log_std_head_->bias), kLogStdMin, kLogStdMax)};
}

ActorSample TanhGaussianActorImpl::sample(const torch::Tensor& obs,
                                          c10::optional<at::Generator> generator) {
  auto [mean, log_std] = forward(obs);
  const torch::Tensor eps = at::randn(mean.sizes(), std::move(generator), mean.options());
  const torch::Tensor u = mean + torch::exp(log_std) * eps;
  return {torch::tanh(u), tanh_gaussian_log_prob(mean, log_std, u)};
}

torch::Tensor TanhGaussianActorImpl::deterministic_action(const torch::Tensor& obs) {
  return torch::tanh(forward(obs).first);
}

torch::Tensor TanhGaussianActorImpl::log_prob(const torch::Tensor& obs,
                                              const torch::Tensor& action) {
  auto [mean, log_std] = forward(obs);
  return tanh_gaussian_log_prob_of_action(mean, log_std, action);
}

TanhGaussianActor make_target(const TanhGaussianActor& actor) {
  TanhGaussianActor target(actor->options(), device_of(*actor));
  hard_update(*target, *actor);
  freeze_parameters(*target);
  return target;
}

}  // namespace maxinfo::deep
