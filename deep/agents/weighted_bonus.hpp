#pragma once

// A bonus in SAC's soft value (docs/theory.md §5): b = β · û, û = (u − μ) / σ the bonus's u
// (deep/agents/bonus.hpp) standardised by running statistics. β is either fixed (the
// sac-intrinsic baseline's λ) or tuned by dual descent on log β · (mean û(s, a~π) − mean
// û(s, a~π̄)) against a Polyak-averaged target actor π̄ (MaxInfoSAC). A state-action bonus enters
// the critic target at (s', a' ~ π) and the actor loss at (s, a ~ π); the π and π̄ values come
// from one value_pair() call, which also updates the running statistics (the official code's
// actor phase). A transition bonus (curiosity) is defined on stored transitions only, so it is
// added to the critic target's reward, updates the statistics there, and cannot be tuned.

#include <ATen/core/Generator.h>

#include <memory>
#include <optional>
#include <string>

#include "maxinfo/core/temperature.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

// β · standardised u, as an ExplorationBonus of a SacLearner.
class WeightedBonus : public ExplorationBonus {
 public:
  // The bonus spec made for the environment (its model seeded with seed). With tuning, β starts
  // at beta.initial and a target actor copied from actor is kept (Polyak rate tau); without, β
  // stays at weight. Error when tuning is asked of a transition bonus (parse refuses it first).
  WeightedBonus(const BonusSpec& bonus, std::int64_t obs_dim, std::int64_t act_dim,
                c10::Device device, std::uint64_t seed,
                std::optional<core::DualTemperatureOptions> tuning, double weight,
                const TanhGaussianActor& actor, double tau, c10::optional<at::Generator> generator);

  torch::Tensor reward_bonus(const TransitionBatch& batch) override;
  torch::Tensor target_bonus(const torch::Tensor& next_obs,
                             const torch::Tensor& next_action) override;
  torch::Tensor actor_bonus(const torch::Tensor& obs, const torch::Tensor& action) override;

  // After the actor step: β's dual step from the last actor_bonus() and the target actor's
  // Polyak update toward actor.
  void after_actor_step(const TanhGaussianActor& actor);
  // The first half of the model's training step on the batch (BonusModel::gradient), which only
  // reads the model, so it may run beside the bonus's passes.
  BonusStep model_gradient(const TransitionBatch& batch) { return model_->gradient(batch); }
  // The second half; returns the model's loss before the step.
  torch::Tensor apply_model_step(const BonusStep& step) { return model_->apply(step); }

  // The current β.
  double beta() const { return tuning_ ? beta_->value() : weight_; }
  // Mean raw u of the last actor_bonus() under π (or of the last reward_bonus()), detached.
  const torch::Tensor& last_value() const { return last_u_; }
  // Mean raw u of the last actor_bonus() under the target actor (tuned β only).
  const torch::Tensor& last_target_value() const { return last_target_u_; }
  // What the bonus is.
  const BonusInfo& info() const { return info_; }
  // The bonus's model.
  BonusModel& model() { return *model_; }

  // Writes the model, the statistics, β and the target actor under prefix.
  void save(torch::serialize::OutputArchive& archive, const std::string& prefix) const;
  // Restores what save() wrote.
  void load(torch::serialize::InputArchive& archive, const std::string& prefix);

 private:
  BonusInfo info_;
  std::unique_ptr<BonusModel> model_;
  RunningNormalizer u_stats_{nullptr};
  bool tuning_;
  std::optional<core::DualTemperature> beta_;
  double weight_;
  double tau_;
  TanhGaussianActor target_actor_{nullptr};
  c10::optional<at::Generator> generator_;
  torch::Tensor last_u_, last_target_u_;
  torch::Tensor last_std_u_, last_std_target_u_;  // standardised means, for β's step
};

}  // namespace maxinfo::deep
