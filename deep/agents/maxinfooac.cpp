// MaxInfoOAC (the official torch maxinfooac; docs/theory.md §5.11): maxinfosac exploring as OAC
// does, with the official MaxInfoOAC settings (β_UB 1, δ 2); the bonus-inclusive critics give
// the upper bound.

#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {

AgentEntry maxinfooac_entry() {
  return {.info = {.name = "maxinfooac",
                   .description = "MaxInfoOAC: maxinfosac exploring with OAC's optimistic mean "
                                  "shift; evaluation unshifted",
                   .steps_per_second = 28.0,
                   .updates_per_step = 1},
          .takes_bonus = true,
          .options = core::join_options(maxinfosac_options().docs(), oac_options().docs()),
          .parse = [](const YAML::Node& agent) {
            MaxInfoSacOptions o = parse_maxinfosac_options(agent);
            o.sac.optimism = parse_optimism(agent, kMaxInfoOacOptimism);
            return agent_spec(o, "maxinfooac").make;
          }};
}

}  // namespace maxinfo::deep
