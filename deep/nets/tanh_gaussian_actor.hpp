#pragma once

// SAC's squashed Gaussian policy (docs/theory.md §5): a = tanh(u), u ~ N(mean(s), exp(log_std(s))²)
// per action dimension, log_std clipped to [-10, 2] as in jaxrl's NormalTanhPolicy.

#include <ATen/core/Generator.h>
#include <c10/util/Optional.h>

#include "maxinfo/deep/nets/mlp.hpp"

namespace maxinfo::deep {

// log π(a) of a = tanh(u), u ~ N(mean, exp(log_std)²), given the pre-squash u; sums the last
// dimension. log(1 - tanh(u)²) is computed as 2 (log 2 - u - softplus(-2u)), which stays finite
// where tanh(u) rounds to ±1.
torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std,
                                     const torch::Tensor& pre_tanh);

// log π(a) for a given squashed action a in (-1, 1) (clamped 1e-6 inside the interval, so a = ±1
// gives a large but finite value); sums the last dimension.
torch::Tensor tanh_gaussian_log_prob_of_action(const torch::Tensor& mean,
                                               const torch::Tensor& log_std,
                                               const torch::Tensor& action);

// One reparameterised draw of the policy.
struct ActorSample {
  torch::Tensor action;    // tanh(u) in (-1, 1), [B, A]; differentiable in the parameters
  torch::Tensor log_prob;  // log π(action | s), [B]
};

// The reparameterised draw behind sample(): tanh(u) and log π for u = mean + exp(ls)·eps,
// ls = raw_log_std clipped to [kLogStdMin, kLogStdMax], all [B, A]. One fused autograd node on
// CPU float32 (values and gradients of tanh_gaussian_log_prob's expression); torch's ops
// elsewhere.
ActorSample tanh_gaussian_draw(const torch::Tensor& mean, const torch::Tensor& raw_log_std,
                               const torch::Tensor& eps);

// Shape of a TanhGaussianActor.
struct ActorOptions {
  std::int64_t obs_dim = 0;                    // observation width
  std::int64_t act_dim = 0;                    // action width
  std::vector<std::int64_t> hidden{256, 256};  // trunk widths (at least one)
  Activation activation = Activation::relu;    // trunk nonlinearity
};

// Trunk MLP (activated output) with a mean head and a log-std head.
class TanhGaussianActorImpl : public torch::nn::Module {
 public:
  static constexpr double kLogStdMin = -10.0;  // lower clip of the log-std head
  static constexpr double kLogStdMax = 2.0;    // upper clip of the log-std head

  // Builds the actor on device; UsageError on bad widths or an empty hidden list.
  explicit TanhGaussianActorImpl(ActorOptions options, c10::Device device = c10::Device(c10::kCPU));
  // Pre-squash mean and clipped log-std, each [B, A], of observations [B, obs_dim].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& obs);
  // a = tanh(mean + std·ε), ε ~ N(0, I) from generator (the global one when absent).
  ActorSample sample(const torch::Tensor& obs,
                     c10::optional<at::Generator> generator = c10::nullopt);
  // The deterministic (evaluation) action tanh(mean), [B, A].
  torch::Tensor deterministic_action(const torch::Tensor& obs);
  // log π(action | obs), [B], for given actions in (-1, 1).
  torch::Tensor log_prob(const torch::Tensor& obs, const torch::Tensor& action);
  // The options it was built with.
  const ActorOptions& options() const { return options_; }

 private:
  ActorOptions options_;
  Mlp trunk_{nullptr};
  torch::nn::Linear mean_head_{nullptr};
  torch::nn::Linear log_std_head_{nullptr};
};
TORCH_MODULE(TanhGaussianActor);

// A frozen copy of actor (same shape and device, equal parameters), e.g. MaxInfoSAC's Polyak
// target actor; update it with polyak_update(*target, *actor, tau).
TanhGaussianActor make_target(const TanhGaussianActor& actor);

}  // namespace maxinfo::deep
