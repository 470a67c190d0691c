// OAC (Ciosek et al. 2019; docs/theory.md §5.11): SAC whose exploring action comes from a
// Gaussian whose pre-tanh mean is shifted along ∇_μ Q_UB, Q_UB = mean(Q_1, Q_2) + β_UB ·
// |Q_1 − Q_2| / 2, by √(2δ) in the policy covariance's norm (β_UB 4.66, δ 23.53, the paper's);
// training and evaluation are SAC's. Only the settings differ from sac.

#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

const core::OptionSchema<OptimismSettings>& oac_options() {
  static const core::OptionSchema<OptimismSettings> schema = [] {
    core::OptionSchema<OptimismSettings> s;
    s.option({.key = "oac.beta_ub",
              .accepts = "a number >= 0, or ~",
              .default_yaml = "~",
              .doc = "OAC's beta_UB of the upper bound Q_UB; ~ is the agent's own (oac 4.66, "
                     "maxinfooac 1)"},
             [](const core::OptionsReader& r, const std::string& k, OptimismSettings& o) {
               if (r.has(k))
                 o.beta_ub = r.number(
                     k, [](double x) { return x >= 0; }, "a number >= 0, or ~");
             })
        .option({.key = "oac.delta",
                 .accepts = "a number > 0, or ~",
                 .default_yaml = "~",
                 .doc = "OAC's delta: the shift is sqrt(2 delta) in the covariance's norm; ~ is "
                        "the agent's own (oac 23.53, maxinfooac 2)"},
                [](const core::OptionsReader& r, const std::string& k, OptimismSettings& o) {
                  if (r.has(k))
                    o.delta = r.number(
                        k, [](double x) { return x > 0; }, "a number > 0, or ~");
                });
    return s;
  }();
  return schema;
}

OptimismSettings parse_optimism(const YAML::Node& agent, OptimismSettings own) {
  own.on = true;
  return oac_options().parse(agent, "agent", own);
}

AgentEntry oac_entry() {
  return {.info = {.name = "oac",
                   .description = "OAC: SAC exploring with the mean shifted along the gradient of "
                                  "an upper bound of Q; evaluation unshifted",
                   .steps_per_second = 90.0},
          .options = core::join_options(sac_options().docs(), oac_options().docs()),
          .parse = [](const YAML::Node& agent) {
            SacSettings s = parse_sac_settings(agent);
            s.optimism = parse_optimism(agent, kOacOptimism);
            return agent_spec(s, "oac").make;
          }};
}

}  // namespace maxinfo::deep
