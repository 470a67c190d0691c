#include "maxinfo/deep/agents/weighted_bonus.hpp"

#include <torch/torch.h>

#include <tuple>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/agents/archive.hpp"

namespace maxinfo::deep {

WeightedBonus::WeightedBonus(const BonusSpec& bonus, std::int64_t obs_dim, std::int64_t act_dim,
                             c10::Device device, std::uint64_t seed,
                             std::optional<core::DualTemperatureOptions> tuning, double weight,
                             const TanhGaussianActor& actor, double tau,
                             c10::optional<at::Generator> generator)
    : info_(bonus.info),
      tuning_(tuning.has_value()),
      weight_(weight),
      tau_(tau),
      generator_(std::move(generator)) {
  if (tuning_ && info_.transition)
    fail("the '" + info_.name +
         "' bonus is defined on stored transitions only: beta cannot be "
         "tuned against a target policy");
  model_ = bonus.make(obs_dim, act_dim, device, seed);
  u_stats_ = RunningNormalizer(1, 1e-3, 1e6, device);
  if (tuning_) {
    beta_.emplace(*tuning);
    target_actor_ = make_target(actor);
  }
}

torch::Tensor WeightedBonus::reward_bonus(const TransitionBatch& batch) {
  if (!info_.transition) return {};
  const torch::Tensor u = model_->transition_value(batch);
  u_stats_->update(u.unsqueeze(-1));
  last_u_ = u.mean();
  return beta() * u_stats_->normalize(u.unsqueeze(-1)).squeeze(-1);
}

torch::Tensor WeightedBonus::target_bonus(const torch::Tensor& next_obs,
                                          const torch::Tensor& next_action) {
  if (info_.transition) return {};
  torch::NoGradGuard no_grad;
  const torch::Tensor u = model_->value(next_obs, next_action);
  return beta() * u_stats_->normalize(u.unsqueeze(-1)).squeeze(-1);
}

torch::Tensor WeightedBonus::actor_bonus(const torch::Tensor& obs, const torch::Tensor& action) {
  if (info_.transition) return {};
  torch::Tensor u;
  if (tuning_) {
    torch::Tensor target_action;
    {
      torch::NoGradGuard no_grad;
      target_action = target_actor_->sample(obs, generator_).action;
    }
    // One call for π and π̄ (the official code's concatenated batch), differentiable in π's
    // actions only.
    torch::Tensor target_u;
    std::tie(u, target_u) = model_->value_pair(obs, action, target_action);
    u_stats_->update(torch::cat({u.detach(), target_u}).unsqueeze(-1));
    last_target_u_ = target_u.mean();
    last_std_target_u_ = u_stats_->normalize(last_target_u_.reshape({1, 1})).reshape({});
  } else {
    u = model_->value(obs, action);
    u_stats_->update(u.detach().unsqueeze(-1));
  }
  last_u_ = u.detach().mean();
  last_std_u_ = u_stats_->normalize(last_u_.reshape({1, 1})).reshape({});
  return beta() * u_stats_->normalize(u.unsqueeze(-1)).squeeze(-1);
}

void WeightedBonus::after_actor_step(const TanhGaussianActor& actor) {
  if (!tuning_) return;
  // log β · (û_π − û_π̄): β grows while the current policy finds less of the bonus than the
  // lagging target policy, i.e. while exploration is being given up too fast.
  beta_->update(last_std_u_.item<double>(), last_std_target_u_.item<double>());
  polyak_update(*target_actor_, *actor, tau_);
}

// The keys keep the information-gain bonus's names, so checkpoints written before other bonuses
// existed still load.
void WeightedBonus::save(torch::serialize::OutputArchive& archive,
                         const std::string& prefix) const {
  model_->save(archive, prefix + "/ensemble");
  torch::serialize::OutputArchive stats;
  u_stats_->save(stats);
  archive.write(prefix + "/ig_stats", stats);
  if (tuning_) {
    write_temperature(archive, prefix + "/beta", *beta_);
    torch::serialize::OutputArchive t;
    target_actor_->save(t);
    archive.write(prefix + "/target_actor", t);
  }
}

void WeightedBonus::load(torch::serialize::InputArchive& archive, const std::string& prefix) {
  model_->load(archive, prefix + "/ensemble");
  torch::serialize::InputArchive stats;
  archive.read(prefix + "/ig_stats", stats);
  u_stats_->load(stats);
  if (tuning_) {
    read_temperature(archive, prefix + "/beta", *beta_);
    torch::serialize::InputArchive t;
    archive.read(prefix + "/target_actor", t);
    target_actor_->load(t);
  }
}

}  // namespace maxinfo::deep
