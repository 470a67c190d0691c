// REDQ (Chen et al. 2021; docs/theory.md §5.10): SAC's learner with N = 10 critics held as one
// batched computation (deep/nets/critic_ensemble.hpp), the target's min over a random subset of M =
// 2 of them (drawn per update without replacement, shared by the batch), an actor that maximises
// their mean, 20 updates per step and one actor and α update per 20 critic updates (the official
// jaxrl code's policy delay). Only the settings differ from sac.

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

const core::OptionSchema<CriticSettings>& redq_critic_options() {
  static const core::OptionSchema<CriticSettings> schema = [] {
    core::OptionSchema<CriticSettings> s;
    s.integer("redq.critics", &CriticSettings::critics, "10",
              "REDQ's N: critics, held as one batched tensor per layer", 1)
        .integer("redq.target_subset", &CriticSettings::target_subset, "2",
                 "REDQ's M <= N: the target's min over M critics drawn per update", 1)
        .integer("redq.actor_every", &CriticSettings::actor_every, "20",
                 "critic updates per actor and alpha update (the official code: "
                 "updates_per_step)",
                 1);
    return s;
  }();
  return schema;
}

CriticSettings parse_redq_critics(const YAML::Node& agent) {
  CriticSettings c = redq_critic_options().parse(agent, "agent");
  c.actor_mean = true;
  if (c.target_subset > c.critics)
    throw UsageError("config key 'agent.redq.target_subset': expected an integer in [1, " +
                     std::to_string(c.critics) + "] (at most agent.redq.critics), got '" +
                     std::to_string(c.target_subset) + "'");
  return c;
}

AgentEntry redq_entry() {
  return {.info = {.name = "redq",
                   .description = "REDQ: SAC with N batched critics, the target's min over a "
                                  "random M of them, an ensemble-mean actor, UTD 20",
                   // `deep train --threads 1` on pendulum-swingup (ci build), critic by critic
                   .steps_per_second = 4.2,
                   .updates_per_step = 20},
          .options = core::join_options(sac_options().docs(), redq_critic_options().docs()),
          .parse = [](const YAML::Node& agent) {
            SacSettings s = parse_sac_settings(agent);
            s.critic = parse_redq_critics(agent);
            return agent_spec(s, "redq").make;
          }};
}

}  // namespace maxinfo::deep
