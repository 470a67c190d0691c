#pragma once

// The agents that are one SacLearner plus one WeightedBonus (maxinfosac, sac-intrinsic) share
// acting, evaluation, the update and checkpoints here; each agent's own file writes its metrics.

#include <optional>

#include "maxinfo/deep/agents/weighted_bonus.hpp"

namespace maxinfo::deep {

// SAC whose soft value carries a WeightedBonus.
class BonusSacAgent : public Agent {
 public:
  // The learner with its settings; the bonus, its β tuning (or none) and weight; threads >= 2 on
  // the CPU computes the bonus model's gradient beside the SAC step.
  BonusSacAgent(const SacSettings& sac, const BonusSpec& bonus, std::int64_t obs_dim,
                std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                std::optional<core::DualTemperatureOptions> tuning, double weight, int threads);
  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step, std::int64_t horizon) override;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override;
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;

 protected:
  // One update in the official order: the SAC step with the bonus, β and the target actor, then
  // the bonus model's step on the same batch. The model's gradient only reads what the bonus
  // reads, so with two threads it runs beside the SAC step; the results are the same either way.
  // Stores the model's loss in model_loss.
  SacStepStats update_learner_and_bonus(const TransitionBatch& batch, torch::Tensor& model_loss);

  SacLearner learner_;
  WeightedBonus bonus_;
  bool parallel_;
};

}  // namespace maxinfo::deep
