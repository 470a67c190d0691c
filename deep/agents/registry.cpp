#include "maxinfo/deep/agents/registry.hpp"

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/information_bonus.hpp"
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

AgentOptions parse_agent_options(const YAML::Node& agent, std::int64_t obs_dim,
                                 std::int64_t act_dim) {
  AgentOptions o;
  o.name = agent["name"].as<std::string>();
  bool known_name = false;
  std::string known;
  for (const AgentInfo& a : agent_infos()) {
    known += (known.empty() ? "" : ", ") + a.name;
    known_name = known_name || a.name == o.name;
  }
  if (!known_name) usage_fail("agent.name = '" + o.name + "' is unknown; known: " + known);
  const core::OptionsReader r(agent, "agent");
  o.sac = parse_sac_settings(agent);
  if (o.name == "sac") return o;
  o.ensemble = parse_ensemble_options(agent, obs_dim, act_dim);
  if (o.name == "maxinfosac") {
    const core::OptionsReader b(agent["beta"], "agent.beta");
    o.beta_initial = b.positive("initial");
    if (b.flag("tune")) {
      core::DualTemperatureOptions t;
      t.initial = o.beta_initial;
      t.learning_rate = b.positive("learning_rate");
      o.beta_tuning = t;
    }
  } else if (o.name == "eps-maxinfosac") {
    o.epsilon = r.probability_schedule("epsilon");
    o.hold_steps = r.integer("hold_steps", 1);
  } else if (o.name == "sac-intrinsic") {
    o.lambda = r.number(
        "lambda", [](double x) { return x >= 0; }, "a number >= 0");
  }
  return o;
}

std::unique_ptr<Agent> make_agent(const AgentOptions& o, std::int64_t obs_dim, std::int64_t act_dim,
                                  c10::Device device, std::uint64_t seed, int threads) {
  if (o.name == "sac") return std::make_unique<Sac>(o.sac, obs_dim, act_dim, device, seed);
  if (o.name == "maxinfosac") return make_maxinfosac(o, obs_dim, act_dim, device, seed, threads);
  if (o.name == "eps-maxinfosac")
    return make_eps_maxinfosac(o, obs_dim, act_dim, device, seed, threads);
  if (o.name == "sac-intrinsic")
    return make_sac_intrinsic(o, obs_dim, act_dim, device, seed, threads);
  usage_fail("agent.name = '" + o.name + "' is unknown");
}

std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  return make_agent(parse_agent_options(agent, obs_dim, act_dim), obs_dim, act_dim, device, seed,
                    threads);
}

}  // namespace maxinfo::deep
