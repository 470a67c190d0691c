#pragma once

// N soft Q-functions held as one batched computation (REDQ's ensemble of critics, Chen et al.
// 2021; DroQ's dropout critics, Hiraoka et al. 2022; docs/theory.md §5.10): layer l of all N
// critics is one [N, in, out] weight tensor and forward one batched product, not N networks. The
// critic step without dropout (backward_squared_error) runs the same products critic by critic
// over that tensor, so that each one's activations stay in cache (measured: docs/performance.md).
// Each hidden layer is Linear → Dropout(p) → LayerNorm → ReLU (DroQ's order; p = 0 and no
// LayerNorm for REDQ). Dropout masks are drawn from the caller's generator, so results depend on
// the run's seed only; it is active wherever the critics are evaluated, targets included.

#include <ATen/core/Generator.h>
#include <torch/nn/module.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "maxinfo/deep/nets/mlp.hpp"

namespace maxinfo::deep {

// Shape and regularisation of a CriticEnsemble.
struct CriticEnsembleOptions {
  std::int64_t obs_dim = 0;                    // observation width
  std::int64_t act_dim = 0;                    // action width
  std::int64_t critics = 10;                   // N, >= 1
  std::vector<std::int64_t> hidden{256, 256};  // hidden widths of each critic (ReLU)
  double dropout = 0.0;     // drop probability p in [0, 1) after each hidden Linear
  bool layer_norm = false;  // LayerNorm (with gain and bias) after the dropout
};

// The N critics on concat(s, a); orthogonal √2 kernels and zero biases (as TwinCritic's).
class CriticEnsembleImpl : public torch::nn::Module {
 public:
  // Builds the critics on device; UsageError on bad sizes or a dropout outside [0, 1).
  explicit CriticEnsembleImpl(CriticEnsembleOptions options,
                              c10::Device device = c10::Device(c10::kCPU));
  // Q_i(s, a) of every critic, [N, B]; dropout masks (when p > 0) come from generator.
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& action,
                        c10::optional<at::Generator> generator = c10::nullopt);
  // Q_i(s, a) of the critics listed in members (a 1-d long tensor of indices), [len(members), B]:
  // each row equals forward's row of that critic, computed without the others (REDQ's target
  // reads M of N). No dropout: UsageError when p > 0, whose masks would depend on N.
  torch::Tensor forward_members(const torch::Tensor& obs, const torch::Tensor& action,
                                const torch::Tensor& members);
  // Adds the gradient of Σ_i mean_b (Q_i(s, a) − y_b)² to the parameters' .grad (allocated when
  // undefined) and returns the N terms, [N]; target y is [B] and carries no gradient. Critic by
  // critic, each forward then backward while its activations are in cache: the same values as
  // forward's graph (equal bit for bit), without N critics' activations in memory at once. *first_q
  // receives Q_0(s, a) detached. No dropout: UsageError when p > 0 (its masks span all N).
  torch::Tensor backward_squared_error(const torch::Tensor& obs, const torch::Tensor& action,
                                       const torch::Tensor& target, torch::Tensor* first_q);
  // The options it was built with.
  const CriticEnsembleOptions& options() const { return options_; }

 private:
  // The layers on [N', B, in] from concat(s, a), with layer l's parameters from take(l, tensor).
  torch::Tensor run(const torch::Tensor& obs, const torch::Tensor& action,
                    c10::optional<at::Generator> generator,
                    const std::function<torch::Tensor(const torch::Tensor&)>& take);

  CriticEnsembleOptions options_;
  std::vector<torch::Tensor> weights_, biases_, gains_, shifts_;  // gains, shifts: LayerNorm's
};
TORCH_MODULE(CriticEnsemble);

// A frozen copy of critics (same shape and device, equal parameters): the target critics.
CriticEnsemble make_target(const CriticEnsemble& critics);

}  // namespace maxinfo::deep
