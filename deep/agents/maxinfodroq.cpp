// MaxInfoDroQ (docs/theory.md §5.10): DroQ's learner (two dropout and LayerNorm critics, the
// mean-critic actor, UTD 20) with maxinfosac's bonus and dual temperature: maxinfosac with
// DroQ's settings.

#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

AgentEntry maxinfodroq_entry() {
  return {.info = {.name = "maxinfodroq",
                   .description = "MaxInfoDroQ: DroQ + beta * a standardised bonus (the "
                                  "information gain), beta auto-tuned",
                   .steps_per_second = 1.65,
                   .updates_per_step = 20},
          .takes_bonus = true,
          .options = core::join_options(maxinfosac_options().docs(), droq_critic_options().docs()),
          .parse = [](const YAML::Node& agent) {
            MaxInfoSacOptions o = parse_maxinfosac_options(agent);
            o.sac.critic = parse_droq_critics(agent);
            return agent_spec(o, "maxinfodroq").make;
          }};
}

}  // namespace maxinfo::deep
