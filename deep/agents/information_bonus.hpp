#pragma once

// The ensemble information-gain bonus of MaxInfoSAC (docs/theory.md §5):
//   b(s, a) = β · IĜ(s, a),  IĜ = (IG − μ) / σ  standardised by running statistics,
// IG the batched dynamics ensemble's estimate (deep/nets/ensemble.hpp). β is either fixed (the
// sac-intrinsic baseline's λ) or tuned by dual descent on log β · (mean IĜ(s, a~π) − mean
// IĜ(s, a~π̄)) against a Polyak-averaged target actor π̄ (MaxInfoSAC). The current- and
// target-policy values come from one 2B-row ensemble pass, which also updates the running
// statistics (the official code's actor phase).

#include <ATen/core/Generator.h>

#include <memory>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/temperature.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"

namespace maxinfo::deep {

// The agent block's ensemble.{members, hidden, learning_rate, noise_std}, declared once; every
// agent with a dynamics ensemble includes them (obs_dim, act_dim are left 0: the maker sets them
// from the environment).
const core::OptionSchema<EnsembleOptions>& ensemble_options();

// β · standardised ensemble information gain, as an ExplorationBonus of a SacLearner.
class InformationBonus : public ExplorationBonus {
 public:
  // A bonus on its own ensemble. With tuning, β starts at beta.initial and a target actor copied
  // from actor is kept (Polyak rate tau); without, β stays at weight.
  InformationBonus(EnsembleOptions ensemble, c10::Device device, std::uint64_t seed,
                   std::optional<core::DualTemperatureOptions> tuning, double weight,
                   const TanhGaussianActor& actor, double tau,
                   c10::optional<at::Generator> generator);

  torch::Tensor target_bonus(const torch::Tensor& next_obs,
                             const torch::Tensor& next_action) override;
  torch::Tensor actor_bonus(const torch::Tensor& obs, const torch::Tensor& action) override;

  // After the actor step: β's dual step from the last actor_bonus() and the target actor's
  // Polyak update toward actor.
  void after_actor_step(const TanhGaussianActor& actor);
  // The first half of one ensemble step on the batch's (s, a) -> (s' - s, r): the gradient, which
  // only reads the ensemble (Ensemble::train_gradient), so it may run beside the bonus's passes.
  EnsembleImpl::PendingStep ensemble_gradient(const TransitionBatch& batch);
  // The second half: the normalisers and the Adam step; returns the MSE before the step.
  torch::Tensor apply_ensemble_step(const EnsembleImpl::PendingStep& pending);

  // The current β.
  double beta() const { return tuning_ ? beta_->value() : weight_; }
  // Mean raw IG of the last actor_bonus() under π (detached scalar).
  const torch::Tensor& last_info_gain() const { return last_ig_; }
  // Mean raw IG of the last actor_bonus() under the target actor (tuned β only).
  const torch::Tensor& last_target_info_gain() const { return last_target_ig_; }
  // The ensemble.
  Ensemble& ensemble() { return ensemble_; }

  // Writes the ensemble, its optimiser, the IG statistics, β and the target actor under prefix.
  void save(torch::serialize::OutputArchive& archive, const std::string& prefix) const;
  // Restores what save() wrote.
  void load(torch::serialize::InputArchive& archive, const std::string& prefix);

 private:
  Ensemble ensemble_{nullptr};
  RunningNormalizer ig_stats_{nullptr};
  bool tuning_;
  std::optional<core::DualTemperature> beta_;
  double weight_;
  double tau_;
  TanhGaussianActor target_actor_{nullptr};
  c10::optional<at::Generator> generator_;
  torch::Tensor last_ig_, last_target_ig_;
  torch::Tensor last_std_ig_, last_std_target_ig_;  // standardised means, for β's step
};

}  // namespace maxinfo::deep
