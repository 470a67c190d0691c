// SAC with a fixed intrinsic weight (the "λ constant" baseline of docs/theory.md §5): MaxInfoSAC's
// bonus λ · û(s, a) in the critic target and the actor loss (or, for a transition bonus, λ · û on
// the reward), but λ is never tuned, so the comparison with maxinfosac isolates what the
// automatic β schedule buys.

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
      : BonusSacAgent(o.sac, o.bonus, obs_dim, act_dim, device, seed, std::nullopt, o.lambda,
                      threads) {}

  std::string name() const override { return kName; }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    torch::Tensor model_loss;
    const SacStepStats s = update_learner_and_bonus(batch, model_loss);
    if (!want_metrics) return {};
    return {scalar(s.critic_loss),
            scalar(s.actor_loss),
            s.alpha,
            bonus_.beta(),
            scalar(s.entropy),
            scalar(s.q_mean),
            scalar(bonus_.last_value()),
            scalar(model_loss)};
  }

  // With the information gain: info_gain, ensemble_mse; each bonus names its own.
  std::vector<std::string> metric_names() const override {
    const BonusInfo& b = bonus_.info();
    return {"critic_loss", "actor_loss", "alpha",        "lambda",
            "entropy",     "q_mean",     b.value_column, b.loss_column};
  }
};

}  // namespace

const core::OptionSchema<SacIntrinsicOptions>& sac_intrinsic_options() {
  static const core::OptionSchema<SacIntrinsicOptions> schema = [] {
    core::OptionSchema<SacIntrinsicOptions> s;
    s.include(sac_options(), &SacIntrinsicOptions::sac)
        .number("lambda", &SacIntrinsicOptions::lambda, "1.0", "sac-intrinsic's fixed bonus weight",
                "a number >= 0", [](double x) { return x >= 0; });
    return s;
  }();
  return schema;
}

SacIntrinsicOptions parse_sac_intrinsic_options(const YAML::Node& agent) {
  SacIntrinsicOptions o = sac_intrinsic_options().parse(agent, "agent");
  o.bonus = parse_bonus(agent);
  return o;
}

AgentSpec agent_spec(SacIntrinsicOptions options) {
  return {kName, [o = std::move(options)](std::int64_t obs_dim, std::int64_t act_dim,
                                          c10::Device device, std::uint64_t seed, int threads) {
            return std::make_unique<SacIntrinsic>(o, obs_dim, act_dim, device, seed, threads);
          }};
}

AgentEntry sac_intrinsic_entry() {
  return {.info = {.name = kName,
                   .description = "SAC + a fixed lambda * standardised bonus (the ensemble's "
                                  "information gain; no tuning)"},
          .takes_bonus = true,
          .options = sac_intrinsic_options().docs(),
          .parse = [](const YAML::Node& agent) {
            return agent_spec(parse_sac_intrinsic_options(agent)).make;
          }};
}

}  // namespace maxinfo::deep
