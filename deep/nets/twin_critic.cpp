#include "maxinfo/deep/nets/twin_critic.hpp"

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

TwinCriticImpl::TwinCriticImpl(CriticOptions options, c10::Device device)
    : options_(std::move(options)) {
  if (options_.obs_dim <= 0 || options_.act_dim <= 0) {
    usage_fail("TwinCritic: obs_dim and act_dim must be positive");
  }
  MlpOptions q;
  q.in = options_.obs_dim + options_.act_dim;
  q.hidden = options_.hidden;
  q.out = 1;
  q.activation = options_.activation;
  q1_ = register_module("q1", Mlp(q));
  q2_ = register_module("q2", Mlp(q));
  to(device);
}

std::pair<torch::Tensor, torch::Tensor> TwinCriticImpl::forward(const torch::Tensor& obs,
                                                                const torch::Tensor& action) {
  const torch::Tensor x = torch::cat({obs, action}, -1);
  return {q1_->forward(x).squeeze(-1), q2_->forward(x).squeeze(-1)};
}

torch::Tensor TwinCriticImpl::head(int i, const torch::Tensor& obs, const torch::Tensor& action) {
  if (i != 0 && i != 1) fail("TwinCritic::head: i must be 0 or 1");
  return (i == 0 ? q1_ : q2_)->forward(torch::cat({obs, action}, -1)).squeeze(-1);
}

torch::Tensor TwinCriticImpl::min_q(const torch::Tensor& obs, const torch::Tensor& action) {
  auto [q1, q2] = forward(obs, action);
  return torch::min(q1, q2);
}

TwinCritic make_target(const TwinCritic& critic) {
  TwinCritic target(critic->options(), device_of(*critic));
  hard_update(*target, *critic);
  freeze_parameters(*target);
  return target;
}

}  // namespace maxinfo::deep
