// SAC with a fixed intrinsic weight (the "λ constant" baseline of docs/theory.md §5): MaxInfoSAC's
// bonus λ · IĜ(s, a) in the critic target and the actor loss, but λ is never tuned, so the
// comparison with maxinfosac isolates what the automatic β schedule buys.

#include <torch/torch.h>

#include "maxinfo/deep/agents/bonus_sac_agent.hpp"
#include "maxinfo/deep/agents/registry.hpp"

namespace maxinfo::deep {
namespace {

class SacIntrinsic : public BonusSacAgent {
 public:
  SacIntrinsic(const AgentOptions& o, std::int64_t obs_dim, std::int64_t act_dim,
               c10::Device device, std::uint64_t seed, int threads)
      : BonusSacAgent(o.sac, o.ensemble, obs_dim, act_dim, device, seed, std::nullopt, o.lambda,
                      threads) {}

  std::string name() const override { return "sac-intrinsic"; }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    torch::Tensor ensemble_loss;
    const SacStepStats s = update_learner_and_ensemble(batch, ensemble_loss);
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

 private:
};

}  // namespace

std::unique_ptr<Agent> make_sac_intrinsic(const AgentOptions& options, std::int64_t obs_dim,
                                          std::int64_t act_dim, c10::Device device,
                                          std::uint64_t seed, int threads) {
  return std::make_unique<SacIntrinsic>(options, obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
