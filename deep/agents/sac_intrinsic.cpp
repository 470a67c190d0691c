// SAC with a fixed intrinsic weight (the "λ constant" baseline of docs/theory.md §5): MaxInfoSAC's
// bonus λ · IĜ(s, a) in the critic target and the actor loss, but λ is never tuned, so the
// comparison with maxinfosac isolates what the automatic β schedule buys.

#include <torch/torch.h>

#include "maxinfo/deep/agents/sac_intrinsic.hpp"

#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/bonus_sac_agent.hpp"

namespace maxinfo::deep {
namespace {

constexpr char kName[] = "sac-intrinsic";

class SacIntrinsic : public BonusSacAgent {
 public:
  SacIntrinsic(const SacIntrinsicOptions& o, std::int64_t obs_dim, std::int64_t act_dim,
               c10::Device device, std::uint64_t seed, int threads)
      : BonusSacAgent(o.sac, o.ensemble, obs_dim, act_dim, device, seed, std::nullopt, o.lambda,
                      threads) {}

  std::string name() const override { return kName; }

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
};

}  // namespace

const core::OptionSchema<SacIntrinsicOptions>& sac_intrinsic_options() {
  static const core::OptionSchema<SacIntrinsicOptions> schema = [] {
    core::OptionSchema<SacIntrinsicOptions> s;
    s.include(sac_options(), &SacIntrinsicOptions::sac)
        .include(ensemble_options(), &SacIntrinsicOptions::ensemble)
        .number("lambda", &SacIntrinsicOptions::lambda, "1.0",
                "sac-intrinsic's fixed information weight", "a number >= 0",
                [](double x) { return x >= 0; });
    return s;
  }();
  return schema;
}

SacIntrinsicOptions parse_sac_intrinsic_options(const YAML::Node& agent) {
  return sac_intrinsic_options().parse(agent, "agent");
}

AgentSpec agent_spec(SacIntrinsicOptions options) {
  return {kName, [o = std::move(options)](std::int64_t obs_dim, std::int64_t act_dim,
                                          c10::Device device, std::uint64_t seed, int threads) {
            SacIntrinsicOptions sized = o;
            sized.ensemble.obs_dim = obs_dim;
            sized.ensemble.act_dim = act_dim;
            return std::make_unique<SacIntrinsic>(sized, obs_dim, act_dim, device, seed, threads);
          }};
}

AgentEntry sac_intrinsic_entry() {
  return {.info = {.name = kName,
                   .description = "SAC + a fixed lambda * ensemble information gain (no tuning)"},
          .options = sac_intrinsic_options().docs(),
          .parse = [](const YAML::Node& agent) {
            return agent_spec(parse_sac_intrinsic_options(agent)).make;
          }};
}

}  // namespace maxinfo::deep
