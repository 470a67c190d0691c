#include "deep/nets/ensemble.hpp"

#include <torch/nn/init.h>
#include <torch/optim/adam.h>

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace maxinfo::deep {

EnsembleImpl::EnsembleImpl(EnsembleOptions options, c10::Device device)
    : options_(std::move(options)) {
  const auto& o = options_;
  if (o.obs_dim <= 0 || o.act_dim <= 0 || o.members <= 0) {
    usage_fail("Ensemble: obs_dim, act_dim and members must be positive");
  }
  // One member has no variance to measure: the information gain would be identically zero.
  if (o.members < 2) usage_fail("Ensemble: needs at least 2 members to estimate disagreement");
  if (!(o.noise_std > 0.0) || !(o.learning_rate > 0.0)) {
    usage_fail("Ensemble: noise_std and learning_rate must be positive");
  }
  std::vector<std::int64_t> widths{o.obs_dim + o.act_dim};
  widths.insert(widths.end(), o.hidden.begin(), o.hidden.end());
  widths.push_back(o.obs_dim + 1);
  for (std::int64_t w : widths) {
    if (w <= 0) usage_fail("Ensemble: every layer width must be positive");
  }
  const double gain = std::sqrt(2.0);
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    torch::Tensor w = torch::empty({o.members, widths[l], widths[l + 1]});
    {
      torch::NoGradGuard no_grad;
      // Each member gets its own orthogonal draw; the slice w[e] is a contiguous [in, out] view.
      for (std::int64_t e = 0; e < o.members; ++e) torch::nn::init::orthogonal_(w[e], gain);
    }
    weights_.push_back(register_parameter("w" + std::to_string(l), w));
    biases_.push_back(
        register_parameter("b" + std::to_string(l), torch::zeros({o.members, 1, widths[l + 1]})));
  }
  input_norm_ = register_module("input_normalizer", RunningNormalizer(widths.front(), o.std_floor));
  output_norm_ =
      register_module("output_normalizer", RunningNormalizer(widths.back(), o.std_floor));
  to(device);
  // After to(): register_parameter's tensors are moved in place, so the optimiser's references
  // stay valid either way, but building it last keeps that reasoning unnecessary.
  optimizer_ = std::make_unique<torch::optim::Adam>(parameters(),
                                                    torch::optim::AdamOptions(o.learning_rate));
}

EnsembleImpl::~EnsembleImpl() = default;

torch::Tensor EnsembleImpl::forward_normalized(const torch::Tensor& input) {
  const std::int64_t e = options_.members;
  torch::Tensor h;
  if (input.dim() == 2) {
    h = input.unsqueeze(0).expand({e, input.size(0), input.size(1)});
  } else if (input.dim() == 3 && input.size(0) == e) {
    h = input;
  } else {
    fail("Ensemble: input must be [B, in] or [E, B, in]");
  }
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    // biases_ [E, 1, out] broadcast over the batch inside baddbmm: one kernel per layer.
    h = torch::baddbmm(biases_[l], h, weights_[l]);
    if (l + 1 < weights_.size()) h = activate(h, options_.activation);
  }
  return h;
}

torch::Tensor EnsembleImpl::forward(const torch::Tensor& obs, const torch::Tensor& action) {
  return forward_normalized(input_norm_->normalize(torch::cat({obs, action}, -1)));
}

torch::Tensor EnsembleImpl::predict(const torch::Tensor& obs, const torch::Tensor& action) {
  return output_norm_->denormalize(forward(obs, action));
}

torch::Tensor EnsembleImpl::information_gain_from_predictions(
    const torch::Tensor& predictions) const {
  const torch::Tensor epistemic_var = predictions.var(0, /*unbiased=*/false);
  const double noise_var = options_.noise_std * options_.noise_std;
  torch::Tensor per_dim = torch::log1p(epistemic_var / noise_var);
  torch::Tensor ig =
      options_.aggregation == InfoGainAggregation::mean ? per_dim.mean(-1) : per_dim.sum(-1);
  return options_.half ? 0.5 * ig : ig;
}

torch::Tensor EnsembleImpl::information_gain(const torch::Tensor& obs,
                                             const torch::Tensor& action) {
  return information_gain_from_predictions(forward(obs, action));
}

torch::Tensor EnsembleImpl::train_step(const torch::Tensor& obs, const torch::Tensor& action,
                                       const torch::Tensor& next_obs, const torch::Tensor& reward) {
  const torch::Tensor input = torch::cat({obs, action}, -1).detach();
  const torch::Tensor reward_col = reward.dim() == 1 ? reward.unsqueeze(-1) : reward;
  const torch::Tensor target = torch::cat({next_obs - obs, reward_col}, -1).detach();
  input_norm_->update(input);
  output_norm_->update(target);
  const torch::Tensor pred = forward_normalized(input_norm_->normalize(input));
  const torch::Tensor loss = (pred - output_norm_->normalize(target).unsqueeze(0)).square().mean();
  optimizer_->zero_grad();
  loss.backward();
  optimizer_->step();
  return loss.detach();
}

}  // namespace maxinfo::deep
