// MaxInfoSAC (Sukhija et al. 2025, docs/theory.md §5): SAC whose soft value carries β times the
// dynamics ensemble's standardised information gain, in the critic target at (s', a' ~ π) and in
// the actor loss at (s, a ~ π) with the gradient flowing through the ensemble into a. β is tuned
// against a Polyak target actor; α exactly as in SAC. Per update, in the official JAX order:
// critic, target critic, actor (with the 2B information-gain pass), α, β and the target actor,
// then one ensemble step on the same batch.

#include <torch/torch.h>

#include "maxinfo/deep/agents/bonus_sac_agent.hpp"
#include "maxinfo/deep/agents/registry.hpp"

namespace maxinfo::deep {
namespace {

class MaxInfoSac : public BonusSacAgent {
 public:
  MaxInfoSac(const AgentOptions& o, std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
             std::uint64_t seed, int threads)
      : BonusSacAgent(o.sac, o.ensemble, obs_dim, act_dim, device, seed, o.beta_tuning,
                      o.beta_initial, threads) {}

  std::string name() const override { return "maxinfosac"; }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    const double beta = bonus_.beta();
    torch::Tensor ensemble_loss;
    const SacStepStats s = update_learner_and_ensemble(batch, ensemble_loss);
    if (!want_metrics) return {};
    return {scalar(s.critic_loss),
            scalar(s.actor_loss),
            s.alpha,
            beta,
            scalar(s.entropy),
            scalar(s.q_mean),
            scalar(bonus_.last_info_gain()),
            scalar(bonus_.last_target_info_gain()),
            scalar(ensemble_loss)};
  }

  std::vector<std::string> metric_names() const override {
    return {"critic_loss", "actor_loss",       "alpha",       "beta", "entropy", "q_mean",
            "info_gain",   "target_info_gain", "ensemble_mse"};
  }
};

}  // namespace

std::unique_ptr<Agent> make_maxinfosac(const AgentOptions& options, std::int64_t obs_dim,
                                       std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                       int threads) {
  return std::make_unique<MaxInfoSac>(options, obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
