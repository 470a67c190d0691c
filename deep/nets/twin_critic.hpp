#pragma once

// SAC's twin soft Q-functions Q_1, Q_2(s, a) (clipped double-Q); targets are frozen copies kept
// close by polyak_update with τ = 0.005 after every critic step (docs/theory.md §5).

#include "maxinfo/deep/nets/mlp.hpp"

namespace maxinfo::deep {

// Shape of a TwinCritic.
struct CriticOptions {
  std::int64_t obs_dim = 0;                    // observation width
  std::int64_t act_dim = 0;                    // action width
  std::vector<std::int64_t> hidden{256, 256};  // hidden widths of each Q network
  Activation activation = Activation::relu;    // hidden nonlinearity
};

// Polyak rate of SAC's target networks (the official code's τ).
inline constexpr double kDefaultPolyakTau = 0.005;

// Two independent MLPs on concat(s, a), each giving one Q value.
class TwinCriticImpl : public torch::nn::Module {
 public:
  // Builds both Q networks on device; UsageError on bad widths.
  explicit TwinCriticImpl(CriticOptions options, c10::Device device = c10::Device(c10::kCPU));
  // (Q_1, Q_2) of observations [B, obs_dim] and actions [B, act_dim], each [B].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& obs,
                                                  const torch::Tensor& action);
  // Q_i alone (i = 0 or 1) on concat(s, a), [B]; the two heads are independent networks, so they
  // can be evaluated and differentiated on two threads at once.
  // Any other i throws Error.
  torch::Tensor head(int i, const torch::Tensor& obs, const torch::Tensor& action);
  // min(Q_1, Q_2), [B]: the clipped double-Q value used in targets and the actor loss.
  torch::Tensor min_q(const torch::Tensor& obs, const torch::Tensor& action);
  // The options it was built with.
  const CriticOptions& options() const { return options_; }

 private:
  CriticOptions options_;
  Mlp q1_{nullptr};
  Mlp q2_{nullptr};
};
TORCH_MODULE(TwinCritic);

// A frozen copy of critic (same shape and device, equal parameters): the target critic.
TwinCritic make_target(const TwinCritic& critic);

}  // namespace maxinfo::deep
