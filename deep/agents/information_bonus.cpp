#include "maxinfo/deep/agents/information_bonus.hpp"

#include <torch/torch.h>

#include <tuple>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/archive.hpp"

namespace maxinfo::deep {

const core::OptionSchema<EnsembleOptions>& ensemble_options() {
  static const core::OptionSchema<EnsembleOptions> schema = [] {
    core::OptionSchema<EnsembleOptions> s;
    s.integer("ensemble.members", &EnsembleOptions::members, "5",
              "dynamics models E; the information gain is their disagreement", 2)
        .positive_integers("ensemble.hidden", &EnsembleOptions::hidden, "[256, 256]",
                           "hidden widths of every member (SiLU)",
                           "a list of positive layer widths, e.g. [256, 256]")
        .positive("ensemble.learning_rate", &EnsembleOptions::learning_rate, "0.0003",
                  "Adam step size of the ensemble")
        .positive("ensemble.noise_std", &EnsembleOptions::noise_std, "0.001",
                  "observation noise sigma_n of the gain, in normalised output units");
    return s;
  }();
  return schema;
}

InformationBonus::InformationBonus(EnsembleOptions ensemble, c10::Device device, std::uint64_t seed,
                                   std::optional<core::DualTemperatureOptions> tuning,
                                   double weight, const TanhGaussianActor& actor, double tau,
                                   c10::optional<at::Generator> generator)
    : tuning_(tuning.has_value()), weight_(weight), tau_(tau), generator_(std::move(generator)) {
  torch::manual_seed(seed);
  ensemble_ = Ensemble(std::move(ensemble), device);
  ig_stats_ = RunningNormalizer(1, 1e-3, 1e6, device);
  if (tuning_) {
    beta_.emplace(*tuning);
    target_actor_ = make_target(actor);
  }
}

torch::Tensor InformationBonus::target_bonus(const torch::Tensor& next_obs,
                                             const torch::Tensor& next_action) {
  torch::NoGradGuard no_grad;
  const torch::Tensor ig = ensemble_->information_gain(next_obs, next_action);
  return beta() * ig_stats_->normalize(ig.unsqueeze(-1)).squeeze(-1);
}

torch::Tensor InformationBonus::actor_bonus(const torch::Tensor& obs, const torch::Tensor& action) {
  torch::Tensor ig;
  if (tuning_) {
    torch::Tensor target_action;
    {
      torch::NoGradGuard no_grad;
      target_action = target_actor_->sample(obs, generator_).action;
    }
    // One 2B pass for π and π̄ (the official code's concatenated batch), back-propagated over
    // π's B rows only.
    torch::Tensor target_ig;
    std::tie(ig, target_ig) = ensemble_->information_gain_pair(obs, action, target_action);
    ig_stats_->update(torch::cat({ig.detach(), target_ig}).unsqueeze(-1));
    last_target_ig_ = target_ig.mean();
    last_std_target_ig_ = ig_stats_->normalize(last_target_ig_.reshape({1, 1})).reshape({});
  } else {
    ig = ensemble_->information_gain(obs, action);
    ig_stats_->update(ig.detach().unsqueeze(-1));
  }
  last_ig_ = ig.detach().mean();
  last_std_ig_ = ig_stats_->normalize(last_ig_.reshape({1, 1})).reshape({});
  return beta() * ig_stats_->normalize(ig.unsqueeze(-1)).squeeze(-1);
}

void InformationBonus::after_actor_step(const TanhGaussianActor& actor) {
  if (!tuning_) return;
  // log β · (IĜ_π − IĜ_π̄): β grows while the current policy finds less information than the
  // lagging target policy, i.e. while exploration is being given up too fast.
  beta_->update(last_std_ig_.item<double>(), last_std_target_ig_.item<double>());
  polyak_update(*target_actor_, *actor, tau_);
}

EnsembleImpl::PendingStep InformationBonus::ensemble_gradient(const TransitionBatch& batch) {
  return ensemble_->train_gradient(batch.obs, batch.action, batch.next_obs, batch.reward);
}

torch::Tensor InformationBonus::apply_ensemble_step(const EnsembleImpl::PendingStep& pending) {
  return ensemble_->apply_train_step(pending);
}

void InformationBonus::save(torch::serialize::OutputArchive& archive,
                            const std::string& prefix) const {
  write_trainable(archive, prefix + "/ensemble", *ensemble_, ensemble_->optimizer());
  torch::serialize::OutputArchive stats;
  ig_stats_->save(stats);
  archive.write(prefix + "/ig_stats", stats);
  if (tuning_) {
    write_temperature(archive, prefix + "/beta", *beta_);
    torch::serialize::OutputArchive t;
    target_actor_->save(t);
    archive.write(prefix + "/target_actor", t);
  }
}

void InformationBonus::load(torch::serialize::InputArchive& archive, const std::string& prefix) {
  read_trainable(archive, prefix + "/ensemble", *ensemble_, ensemble_->optimizer());
  torch::serialize::InputArchive stats;
  archive.read(prefix + "/ig_stats", stats);
  ig_stats_->load(stats);
  if (tuning_) {
    read_temperature(archive, prefix + "/beta", *beta_);
    torch::serialize::InputArchive t;
    archive.read(prefix + "/target_actor", t);
    target_actor_->load(t);
  }
}

}  // namespace maxinfo::deep
