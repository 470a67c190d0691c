#include "maxinfo/deep/agents/registry.hpp"

#include <deque>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/information_bonus.hpp"
#include "maxinfo/deep/agents/sac.hpp"

namespace maxinfo::deep {

namespace {

// The built-in agents' entries: their infos, each parsed by parse_agent_options.
std::deque<AgentEntry> builtin_entries() {
  const std::vector<AgentInfo> infos = {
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
  std::deque<AgentEntry> entries;
  for (const AgentInfo& info : infos) {
    entries.push_back({info, YAML::Node(), [](const YAML::Node& agent) {
                         return agent_spec(parse_agent_options(agent)).make;
                       }});
  }
  return entries;
}

// Every entry; a deque, so a registration never moves the entries found before it.
std::deque<AgentEntry>& entries() {
  static std::deque<AgentEntry> all = builtin_entries();
  return all;
}

std::string known_names() {
  std::string known;
  for (const AgentEntry& e : entries()) known += (known.empty() ? "" : ", ") + e.info.name;
  return known;
}

// Whether an entry brings keys of its own (a null or undefined node brings none).
bool has_defaults(const AgentEntry& e) {
  return e.defaults.IsDefined() && !e.defaults.IsNull();
}

bool is_builtin(const std::string& name) {
  return name == "sac" || name == "maxinfosac" || name == "eps-maxinfosac" ||
         name == "sac-intrinsic";
}

}  // namespace

bool register_agent(AgentEntry entry) {
  if (find_agent(entry.info.name) != nullptr)
    usage_fail("register_agent: an agent named '" + entry.info.name + "' is already registered");
  if (!entry.parse) usage_fail("register_agent: agent '" + entry.info.name + "' has no parse");
  if (has_defaults(entry) && !entry.defaults.IsMap())
    usage_fail("register_agent: agent '" + entry.info.name + "': defaults must be a map of keys");
  entries().push_back(std::move(entry));
  return true;
}

const AgentEntry* find_agent(const std::string& name) {
  for (const AgentEntry& e : entries())
    if (e.info.name == name) return &e;
  return nullptr;
}

std::vector<AgentInfo> agent_infos() {
  std::vector<AgentInfo> infos;
  for (const AgentEntry& e : entries()) infos.push_back(e.info);
  return infos;
}

YAML::Node agent_defaults() {
  static const char* const kBuiltin = (R"(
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
  YAML::Node defaults = YAML::Load(kBuiltin);
  for (const AgentEntry& e : entries()) {
    if (!has_defaults(e)) continue;
    for (const auto& kv : e.defaults) {
      const std::string key = kv.first.Scalar();
      if (!defaults[key]) defaults[key] = YAML::Clone(kv.second);
    }
  }
  return defaults;
}

AgentSpec parse_agent(const YAML::Node& agent) {
  const std::string name = agent["name"].as<std::string>();
  const AgentEntry* entry = find_agent(name);
  if (entry == nullptr)
    usage_fail("agent.name = '" + name + "' is unknown; known: " + known_names());
  return {name, entry->parse(agent)};
}

AgentOptions parse_agent_options(const YAML::Node& agent) {
  AgentOptions o;
  o.name = agent["name"].as<std::string>();
  if (!is_builtin(o.name)) {
    usage_fail("agent.name = '" + o.name +
               "' is not a built-in agent; built-in: sac, maxinfosac, eps-maxinfosac, "
               "sac-intrinsic (parse_agent reads any registered one)");
  }
  const core::OptionsReader r(agent, "agent");
  o.sac = parse_sac_settings(agent);
  if (o.name == "sac") return o;
  o.ensemble = parse_ensemble_options(agent);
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

std::unique_ptr<Agent> make_agent(const AgentOptions& options, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  AgentOptions o = options;
  o.ensemble.obs_dim = obs_dim;
  o.ensemble.act_dim = act_dim;
  if (o.name == "sac") return std::make_unique<Sac>(o.sac, obs_dim, act_dim, device, seed);
  if (o.name == "maxinfosac") return make_maxinfosac(o, obs_dim, act_dim, device, seed, threads);
  if (o.name == "eps-maxinfosac")
    return make_eps_maxinfosac(o, obs_dim, act_dim, device, seed, threads);
  if (o.name == "sac-intrinsic")
    return make_sac_intrinsic(o, obs_dim, act_dim, device, seed, threads);
  usage_fail("agent.name = '" + o.name + "' is not a built-in agent");
}

AgentSpec agent_spec(AgentOptions options) {
  const std::string name = options.name;
  return {name, [o = std::move(options)](std::int64_t obs_dim, std::int64_t act_dim,
                                         c10::Device device, std::uint64_t seed, int threads) {
            return make_agent(o, obs_dim, act_dim, device, seed, threads);
          }};
}

std::unique_ptr<Agent> make_agent(const YAML::Node& agent, std::int64_t obs_dim,
                                  std::int64_t act_dim, c10::Device device, std::uint64_t seed,
                                  int threads) {
  return parse_agent(agent).make(obs_dim, act_dim, device, seed, threads);
}

}  // namespace maxinfo::deep
