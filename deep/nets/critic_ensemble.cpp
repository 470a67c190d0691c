#include "maxinfo/deep/nets/critic_ensemble.hpp"

#include <torch/torch.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {

CriticEnsembleImpl::CriticEnsembleImpl(CriticEnsembleOptions options, c10::Device device)
    : options_(std::move(options)) {
  const auto& o = options_;
  if (o.obs_dim <= 0 || o.act_dim <= 0 || o.critics <= 0)
    usage_fail("CriticEnsemble: obs_dim, act_dim and critics must be positive");
  if (!(o.dropout >= 0.0 && o.dropout < 1.0))
    usage_fail("CriticEnsemble: dropout must lie in [0, 1), got " + std::to_string(o.dropout));
  std::vector<std::int64_t> widths{o.obs_dim + o.act_dim};
  for (std::int64_t h : o.hidden) {
    if (h <= 0) usage_fail("CriticEnsemble: hidden widths must be positive");
    widths.push_back(h);
  }
  widths.push_back(1);
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    torch::Tensor w = torch::empty({o.critics, widths[l], widths[l + 1]});
    {
      torch::NoGradGuard no_grad;
      // Each critic's [out, in] kernel as nn::Linear holds it, initialised as TwinCritic's.
      for (std::int64_t n = 0; n < o.critics; ++n) {
        torch::Tensor k = torch::empty({widths[l + 1], widths[l]});
        torch::nn::init::orthogonal_(k, std::sqrt(2.0));
        w[n].copy_(k.t());
      }
    }
    const std::string id = std::to_string(l);
    weights_.push_back(register_parameter("w" + id, w));
    biases_.push_back(register_parameter("b" + id, torch::zeros({o.critics, 1, widths[l + 1]})));
    if (o.layer_norm && l + 2 < widths.size()) {
      gains_.push_back(
          register_parameter("ln_gain" + id, torch::ones({o.critics, 1, widths[l + 1]})));
      shifts_.push_back(
          register_parameter("ln_bias" + id, torch::zeros({o.critics, 1, widths[l + 1]})));
    }
  }
  to(device);
}

torch::Tensor CriticEnsembleImpl::forward(const torch::Tensor& obs, const torch::Tensor& action,
                                          c10::optional<at::Generator> generator) {
  return run(obs, action, generator, [](const torch::Tensor& p) { return p; });
}

torch::Tensor CriticEnsembleImpl::forward_members(const torch::Tensor& obs,
                                                  const torch::Tensor& action,
                                                  const torch::Tensor& members) {
  if (options_.dropout > 0.0)
    usage_fail("CriticEnsemble::forward_members: dropout masks would depend on the members");
  // each critic's products are its own, so the chosen rows equal forward's
  return run(obs, action, c10::nullopt,
             [&](const torch::Tensor& p) { return p.index_select(0, members); });
}

torch::Tensor CriticEnsembleImpl::backward_squared_error(const torch::Tensor& obs,
                                                         const torch::Tensor& action,
                                                         const torch::Tensor& target,
                                                         torch::Tensor* first_q) {
  if (options_.dropout > 0.0)
    usage_fail("CriticEnsemble::backward_squared_error: dropout masks span all critics");
  const torch::Tensor y = target.detach().unsqueeze(0);
  std::vector<torch::Tensor> terms;
  // Gradients undefined on entry are written, as autograd hands over a fresh one; defined ones
  // are added to. In the order run() takes the parameters, recorded at the first critic.
  std::vector<bool> fresh;
  for (std::int64_t n = 0; n < options_.critics; ++n) {
    // Critic n's parameters as leaves sharing their memory, so that its gradient is its own
    // [1, ...] block rather than a full-size one per critic.
    std::vector<torch::Tensor> params, leaves;
    const torch::Tensor q = run(obs, action, c10::nullopt, [&](const torch::Tensor& p) {
      params.push_back(p);
      leaves.push_back(p.narrow(0, n, 1).detach().requires_grad_(true));
      return leaves.back();
    });
    // The same operations as forward's Σ_i mean_b (Q_i − y)², on row n alone.
    const torch::Tensor term = (q - y).square().mean(1);
    const auto grads = torch::autograd::grad({term.sum()}, leaves);
    torch::NoGradGuard no_grad;
    for (std::size_t k = 0; k < params.size(); ++k) {
      if (n == 0) fresh.push_back(!params[k].grad().defined());
      torch::Tensor& g = params[k].mutable_grad();
      if (!g.defined()) g = torch::empty_like(params[k]);
      if (fresh[k]) {
        g.narrow(0, n, 1).copy_(grads[k]);
      } else {
        g.narrow(0, n, 1).add_(grads[k]);
      }
    }
    terms.push_back(term.detach());
    if (n == 0 && first_q != nullptr) *first_q = q[0].detach();
  }
  return torch::cat(terms);
}

torch::Tensor CriticEnsembleImpl::run(
    const torch::Tensor& obs, const torch::Tensor& action, c10::optional<at::Generator> generator,
    const std::function<torch::Tensor(const torch::Tensor&)>& take) {
  const double p = options_.dropout;
  torch::Tensor h = torch::cat({obs, action}, -1);      // [B, in], shared by the critics
  const bool plain = p == 0.0 && !options_.layer_norm;  // ReLU fused into the product
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const bool hidden = l + 1 < weights_.size();
    // One batched product per layer for all N critics (deep/nets/gemm.hpp), [N, B, out].
    h = batched_linear(h, take(weights_[l]), take(biases_[l]),
                       hidden && plain ? Nonlinearity::relu : Nonlinearity::none);
    if (!hidden) break;
    if (plain) continue;
    if (p > 0.0) {
      const torch::Tensor keep = torch::empty_like(h).bernoulli_(1.0 - p, generator);
      h = h * keep / (1.0 - p);
    }
    if (options_.layer_norm)
      h = torch::layer_norm(h, {h.size(-1)}, {}, {}, 1e-5) * take(gains_[l]) + take(shifts_[l]);
    h = torch::relu(h);
  }
  return h.squeeze(-1);
}

CriticEnsemble make_target(const CriticEnsemble& critics) {
  CriticEnsemble target(critics->options(), device_of(*critics));
  hard_update(*target, *critics);
  freeze_parameters(*target);
  return target;
}

}  // namespace maxinfo::deep
