#include "maxinfo/deep/agents/bonus_sac_agent.hpp"

#include "maxinfo/deep/agents/side_by_side.hpp"

namespace maxinfo::deep {

BonusSacAgent::BonusSacAgent(const SacSettings& sac, const BonusSpec& bonus, std::int64_t obs_dim,
                             std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                             std::optional<core::DualTemperatureOptions> tuning, double weight,
                             int threads)
    : learner_(obs_dim, act_dim, sac, device, seed),
      bonus_(bonus, obs_dim, act_dim, device, core::splitmix64(seed + 1), tuning, weight,
             learner_.actor(), learner_.settings().tau, learner_.generator()),
      parallel_(threads >= 2 && device.is_cpu()) {}

SacStepStats BonusSacAgent::update_learner_and_bonus(const TransitionBatch& batch,
                                                     torch::Tensor& model_loss) {
  SacStepStats stats;
  BonusStep pending;
  side_by_side(
      parallel_,
      [&] {
        stats = learner_.update(batch, &bonus_);
        if (stats.actor_updated) bonus_.after_actor_step(learner_.actor());
      },
      [&] { pending = bonus_.model_gradient(batch); });
  model_loss = bonus_.apply_model_step(pending);
  return stats;
}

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
