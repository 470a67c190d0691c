#pragma once

// MaxInfoSAC's dynamics ensemble (docs/theory.md §1 and §5; the official JAX code's
// DeterministicEnsemble): E MLPs on the normalised input [s, a] predicting the normalised
// output [s' - s, r], computed for all members at once — each layer's weights are one
// [E, in, out] tensor and one baddbmm — and its information gain
//   IG(s, a) = agg_d log(1 + Var_e(μ_{e,d}) / σ_n²)   (optionally times ½),
// with the population variance over members, σ_n = 1e-3 in normalised output units and agg =
// mean over the obs_dim + 1 output dimensions by default (the official code's choice).

#include <memory>
#include <utility>
#include <vector>

#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/mlp.hpp"
#include "maxinfo/deep/nets/running_normalizer.hpp"

namespace maxinfo::deep {

// How the per-dimension gains are combined into one number per (s, a).
enum class InfoGainAggregation { mean, sum };

// Shape, training and information-gain settings of an Ensemble.
struct EnsembleOptions {
  std::int64_t obs_dim = 0;                                     // observation width
  std::int64_t act_dim = 0;                                     // action width
  std::int64_t members = 5;                                     // E
  std::vector<std::int64_t> hidden{256, 256};                   // hidden widths of every member
  Activation activation = Activation::silu;                     // hidden nonlinearity
  double learning_rate = 3e-4;                                  // Adam step size of train_step
  double noise_std = 1e-3;                                      // σ_n, in normalised output units
  InfoGainAggregation aggregation = InfoGainAggregation::mean;  // over output dimensions
  bool half = false;  // multiply by ½ (the Gaussian-channel formula; the official code has none)
  double std_floor = 1e-3;  // normalisers' std floor
};

// The batched ensemble, its input/output normalisers and its own Adam optimiser.
class EnsembleImpl : public torch::nn::Module {
 public:
  // Builds E independently initialised members (orthogonal √2 kernels, zero biases, as jaxrl) on
  // device; UsageError on bad sizes or settings.
  explicit EnsembleImpl(EnsembleOptions options, c10::Device device = c10::Device(c10::kCPU));
  // Frees the optimiser with the module.
  ~EnsembleImpl() override;

  // Member predictions in normalised output units, [E, B, obs_dim + 1], from a normalised input
  // [B, in] (shared by all members) or [E, B, in] (one per member).
  torch::Tensor forward_normalized(const torch::Tensor& input);
  // Member predictions in normalised output units, [E, B, obs_dim + 1], of raw obs and actions.
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& action);
  // Member predictions in raw units, [E, B, obs_dim + 1]: (s' - s, r) per member.
  torch::Tensor predict(const torch::Tensor& obs, const torch::Tensor& action);
  // IG(s, a) per row, [B]; differentiable in the action (MaxInfoSAC's actor loss needs that).
  torch::Tensor information_gain(const torch::Tensor& obs, const torch::Tensor& action);
  // IG of (obs, action) and of (obs, other_action), [B] each, from one batched pass over the 2B
  // rows per layer. Only the first IG is differentiable, in its action alone: the backward runs
  // over B rows and computes no weight gradients (for the actor loss, which trains neither the
  // ensemble nor the second policy). Hidden activations must be ReLU or SiLU.
  std::pair<torch::Tensor, torch::Tensor> information_gain_pair(const torch::Tensor& obs,
                                                                const torch::Tensor& action,
                                                                const torch::Tensor& other_action);
  // IG from normalised member predictions [E, B, D] (the formula alone), [B].
  torch::Tensor information_gain_from_predictions(const torch::Tensor& predictions) const;

  // One Adam step on the MSE over (members, batch, outputs) in normalised units, after merging
  // this batch into the input and output normalisers (the official JAX order); returns the
  // loss before the step as a detached scalar tensor (no host synchronisation).
  torch::Tensor train_step(const torch::Tensor& obs, const torch::Tensor& action,
                           const torch::Tensor& next_obs, const torch::Tensor& reward);

  // train_step's first half, which only reads the ensemble (so others may use it meanwhile):
  // the batch merged into copies of the normalisers, the loss at those and its gradients in the
  // parameters' grad fields.
  struct PendingStep {
    // The input and output normalisers' statistics with the batch merged in.
    NormalizerStats input, output;
    // The MSE before the step, a detached scalar tensor.
    torch::Tensor loss;
  };
  // train_step's first half on the batch, as described above PendingStep.
  PendingStep train_gradient(const torch::Tensor& obs, const torch::Tensor& action,
                             const torch::Tensor& next_obs, const torch::Tensor& reward);
  // train_step's second half: adopts the merged normalisers and takes the Adam step; returns the
  // loss before the step. train_step(…) = apply_train_step(train_gradient(…)), bit for bit.
  torch::Tensor apply_train_step(const PendingStep& pending);

  // Layer l's weights, [E, in_l, out_l].
  const std::vector<torch::Tensor>& weights() const { return weights_; }
  // Layer l's biases, [E, 1, out_l].
  const std::vector<torch::Tensor>& biases() const { return biases_; }
  // Normaliser of [s, a].
  RunningNormalizer& input_normalizer() { return input_norm_; }
  // Normaliser of [s' - s, r].
  RunningNormalizer& output_normalizer() { return output_norm_; }
  // The ensemble's optimiser (its state belongs in checkpoints).
  FusedAdam& optimizer() { return *optimizer_; }
  // The ensemble's optimiser, read-only.
  const FusedAdam& optimizer() const { return *optimizer_; }
  // The options it was built with.
  const EnsembleOptions& options() const { return options_; }

 private:
  EnsembleOptions options_;
  std::vector<torch::Tensor> weights_, biases_;
  RunningNormalizer input_norm_{nullptr}, output_norm_{nullptr};
  std::unique_ptr<FusedAdam> optimizer_;
};
TORCH_MODULE(Ensemble);

}  // namespace maxinfo::deep
