// MaxInfoREDQ (the official maxinforedq; docs/theory.md §5.10): REDQ's learner (N batched
// critics, a random-subset target, the ensemble-mean actor, UTD 20, one actor step per 20
// critic steps) with maxinfosac's bonus and dual temperature: maxinfosac with REDQ's settings.

#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

AgentEntry maxinforedq_entry() {
  return {.info = {.name = "maxinforedq",
                   .description = "MaxInfoREDQ: REDQ + beta * a standardised bonus (the "
                                  "information gain), beta auto-tuned",
                   // `deep train --threads 1` on pendulum-swingup (ci build)
                   .steps_per_second = 1.9,
                   .updates_per_step = 20},
          .takes_bonus = true,
          .options = core::join_options(maxinfosac_options().docs(), redq_critic_options().docs()),
          .parse = [](const YAML::Node& agent) {
            MaxInfoSacOptions o = parse_maxinfosac_options(agent);
            o.sac.critic = parse_redq_critics(agent);
            return agent_spec(o, "maxinforedq").make;
          }};
}

}  // namespace maxinfo::deep
