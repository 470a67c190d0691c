#include "deep/agents/bonus_sac_agent.hpp"

namespace maxinfo::deep {

BonusSacAgent::BonusSacAgent(const YAML::Node& agent, std::int64_t obs_dim, std::int64_t act_dim,
                             c10::Device device, std::uint64_t seed,
                             std::optional<core::DualTemperatureOptions> tuning, double weight)
    : learner_(obs_dim, act_dim, parse_sac_settings(agent), device, seed),
      bonus_(parse_ensemble_options(agent, obs_dim, act_dim), device, core::splitmix64(seed + 1),
             tuning, weight, learner_.actor(), learner_.settings().tau, learner_.generator()) {}

Eigen::VectorXd BonusSacAgent::act(const Eigen::VectorXd& obs, std::int64_t, std::int64_t) {
  return to_vector(learner_.sample_action(to_batch_tensor(obs, learner_.device())));
}

Eigen::VectorXd BonusSacAgent::evaluate(const Eigen::VectorXd& obs) {
  return to_vector(learner_.deterministic_action(to_batch_tensor(obs, learner_.device())));
}

void BonusSacAgent::save(torch::serialize::OutputArchive& archive) const {
  learner_.save(archive, "sac");
  bonus_.save(archive, "bonus");
}

void BonusSacAgent::load(torch::serialize::InputArchive& archive) {
  learner_.load(archive, "sac");
  bonus_.load(archive, "bonus");
}

}  // namespace maxinfo::deep
