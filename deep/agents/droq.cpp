// DroQ (Hiraoka et al. 2022; docs/theory.md §5.10): SAC's learner whose two critics have
// Linear → Dropout (0.01) → LayerNorm → ReLU hidden layers, dropout active in the target critics
// too, an actor that maximises the critics' mean, and 20 updates per step. Only the settings
// differ from sac.

#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

const core::OptionSchema<CriticSettings>& droq_critic_options() {
  static const core::OptionSchema<CriticSettings> schema = [] {
    core::OptionSchema<CriticSettings> s;
    s.number("droq.dropout", &CriticSettings::dropout, "0.01",
             "DroQ's dropout probability after each hidden layer of the critics", "0 <= p < 1",
             [](double p) { return p >= 0 && p < 1; })
        .flag("droq.layer_norm", &CriticSettings::layer_norm, "true",
              "LayerNorm after each dropout of the critics");
    return s;
  }();
  return schema;
}

CriticSettings parse_droq_critics(const YAML::Node& agent) {
  CriticSettings c = droq_critic_options().parse(agent, "agent");
  c.actor_mean = true;
  return c;
}

AgentEntry droq_entry() {
  return {.info = {.name = "droq",
                   .description = "DroQ: SAC whose two critics use dropout and LayerNorm (active "
                                  "in the targets too), a mean-critic actor, UTD 20",
                   .steps_per_second = 4.5,
                   .updates_per_step = 20},
          .options = core::join_options(sac_options().docs(), droq_critic_options().docs()),
          .parse = [](const YAML::Node& agent) {
            SacSettings s = parse_sac_settings(agent);
            s.critic = parse_droq_critics(agent);
            return agent_spec(s, "droq").make;
          }};
}

}  // namespace maxinfo::deep
