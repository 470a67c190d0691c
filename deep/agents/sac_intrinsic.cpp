// SAC with a fixed intrinsic weight (the "λ constant" baseline of algorithms.md §5): MaxInfoSAC's
// bonus λ · IĜ(s, a) in the critic target and the actor loss, but λ is never tuned, so the
// comparison with maxinfosac isolates what the automatic β schedule buys.

#include <torch/torch.h>

#include "deep/agents/information_bonus.hpp"
#include "deep/agents/registry.hpp"
#include "deep/agents/settings.hpp"

namespace maxinfo::deep {
namespace {

class SacIntrinsic : public Agent {
 public:
  SacIntrinsic(const YAML::Node& agent, std::int64_t obs_dim, std::int64_t act_dim,
               c10::Device device, std::uint64_t seed, int threads)
      : learner_(obs_dim, act_dim, parse_sac_settings(agent), device, seed, threads),
        bonus_(
            parse_ensemble_options(agent, obs_dim, act_dim), device, core::splitmix64(seed + 1),
            std::nullopt,
            read_number(
                agent, "lambda", "agent.lambda", [](double x) { return x >= 0; }, "a number >= 0"),
            learner_.actor(), learner_.settings().tau, learner_.generator()) {}

  std::string name() const override { return "sac-intrinsic"; }

  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t, std::int64_t) override {
    return to_vector(learner_.sample_action(to_batch_tensor(obs, learner_.device())));
  }

  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override {
    return to_vector(learner_.deterministic_action(to_batch_tensor(obs, learner_.device())));
  }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    const SacStepStats s = learner_.update(batch, &bonus_);
    const torch::Tensor ensemble_loss = bonus_.train_ensemble(batch);
    if (!want_metrics) return {};
    return {scalar(s.critic_loss),
            scalar(s.actor_loss),
            s.alpha,
            bonus_.beta(),
            scalar(s.entropy),
            scalar(s.q_mean),
            scalar(bonus_.last_info_gain()),
            scalar(ensemble_loss)};
  }

  std::vector<std::string> metric_names() const override {
    return {"critic_loss", "actor_loss", "alpha",     "lambda",
            "entropy",     "q_mean",     "info_gain", "ensemble_mse"};
  }

  void save(torch::serialize::OutputArchive& archive) const override {
    learner_.save(archive, "sac");
    bonus_.save(archive, "bonus");
  }

  void load(torch::serialize::InputArchive& archive) override {
    learner_.load(archive, "sac");
    bonus_.load(archive, "bonus");
  }

 private:
  SacLearner learner_;
  InformationBonus bonus_;
};

}  // namespace

std::unique_ptr<Agent> make_sac_intrinsic(const YAML::Node& agent, std::int64_t obs_dim,
                                          std::int64_t act_dim, c10::Device device,
                                          std::uint64_t seed, int threads) {
  return std::make_unique<SacIntrinsic>(agent, obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
