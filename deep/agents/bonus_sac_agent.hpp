#pragma once

// The agents that are one SacLearner plus one InformationBonus (maxinfosac, sac-intrinsic) share
// acting, evaluation and checkpoints here; each agent's own file writes its update and metrics.

#include <optional>

#include "deep/agents/information_bonus.hpp"

namespace maxinfo::deep {

// SAC whose soft value carries an InformationBonus.
class BonusSacAgent : public Agent {
 public:
  // The learner from the agent block; the bonus with its ensemble, β tuning (or none) and weight.
  BonusSacAgent(const YAML::Node& agent, std::int64_t obs_dim, std::int64_t act_dim,
                c10::Device device, std::uint64_t seed,
                std::optional<core::DualTemperatureOptions> tuning, double weight);
  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step, std::int64_t horizon) override;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override;
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;

 protected:
  SacLearner learner_;
  InformationBonus bonus_;
};

}  // namespace maxinfo::deep
