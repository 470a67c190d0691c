#include "maxinfo/deep/agents/registry.hpp"

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

const std::vector<AgentInfo>& agent_infos() {
  static const std::vector<AgentInfo> kInfos = {
      {"sac",
       "soft actor-critic: twin critics, tanh-Gaussian actor, auto-tuned alpha",
       {"hidden", "learning_rate", "gamma", "tau", "alpha", "target_entropy"}},
      {"maxinfosac",
       "SAC + beta * ensemble information gain in critic target and actor loss, beta auto-tuned",
       {"hidden", "learning_rate", "gamma", "tau", "alpha", "target_entropy", "ensemble", "beta"}},
      {"eps-maxinfosac",
       "two SAC learners (extrinsic, intrinsic on IG) on one buffer; explore with prob epsilon(t), "
       "held for hold_steps",
       {"hidden", "learning_rate", "gamma", "tau", "alpha", "target_entropy", "ensemble", "epsilon",
        "hold_steps"}},
      {"sac-intrinsic",
       "SAC + a fixed lambda * ensemble information gain (no tuning)",
       {"hidden", "learning_rate", "gamma", "tau", "alpha", "target_entropy", "ensemble",
        "lambda"}},
  };
  return kInfos;
}

YAML::Node agent_defaults() {
  return YAML::Load(R"(
name: maxinfosac        # sac | maxinfosac | eps-maxinfosac | sac-intrinsic
hidden: [256, 256]      # actor and critic hidden widths (ReLU)
learning_rate: 0.0003   # Adam: actor, critic, alpha
gamma: 0.99
tau: 0.005              # Polyak rate of the target critic (and of maxinfosac's target actor)
alpha: {initial: 1.0, tune: true}      # entropy temperature; tune = dual descent toward target_entropy
target_entropy: auto    # auto = -|A|
ensemble: {members: 5, hidden: [256, 256], learning_rate: 0.0003, noise_std: 0.001}
beta: {initial: 1.0, tune: true, learning_rate: 0.0003}   # maxinfosac's information weight
lambda: 1.0             # sac-intrinsic's fixed information weight
epsilon: !open {type: linear, start: 1.0, end: 0.1, fraction: 0.75}   # eps-maxinfosac
hold_steps: 1           # eps-maxinfosac: env steps each explore decision is held (k)
)");
}

std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  const std::string name = agent["name"].as<std::string>();
  if (name == "sac") return std::make_unique<Sac>(agent, obs_dim, act_dim, device, seed);
  if (name == "maxinfosac") return make_maxinfosac(agent, obs_dim, act_dim, device, seed, threads);
  if (name == "eps-maxinfosac")
    return make_eps_maxinfosac(agent, obs_dim, act_dim, device, seed, threads);
  if (name == "sac-intrinsic")
    return make_sac_intrinsic(agent, obs_dim, act_dim, device, seed, threads);
  std::string known;
  for (const AgentInfo& a : agent_infos()) known += (known.empty() ? "" : ", ") + a.name;
  usage_fail("agent.name = '" + name + "' is unknown; known: " + known);
}

}  // namespace maxinfo::deep
