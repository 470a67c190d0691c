#pragma once

// The agents that are one SacLearner plus one InformationBonus (maxinfosac, sac-intrinsic) share
// acting, evaluation and checkpoints here; each agent's own file writes its update and metrics.

#include <optional>

#include "maxinfo/deep/agents/information_bonus.hpp"

namespace maxinfo::deep {

// SAC whose soft value carries an InformationBonus.
class BonusSacAgent : public Agent {
 public:
  // The learner with its settings; the bonus with its ensemble, β tuning (or none) and weight;
  // threads >= 2 on the CPU computes the ensemble's gradient beside the SAC step.
  BonusSacAgent(const SacSettings& sac, const EnsembleOptions& ensemble, std::int64_t obs_dim,
                std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                std::optional<core::DualTemperatureOptions> tuning, double weight, int threads);
  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step, std::int64_t horizon) override;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override;
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;

 protected:
  // One update in the official order: the SAC step with the bonus, β and the target actor, then
  // the ensemble step on the same batch. The ensemble's gradient only reads what the bonus reads,
  // so with two threads it runs beside the SAC step; the results are the same either way.
  // Stores the ensemble's MSE in ensemble_loss.
  SacStepStats update_learner_and_ensemble(const TransitionBatch& batch,
                                           torch::Tensor& ensemble_loss);

  SacLearner learner_;
  InformationBonus bonus_;
  bool parallel_;
};

}  // namespace maxinfo::deep
