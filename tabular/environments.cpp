#include "maxinfo/tabular/environments.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <random>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::tabular {
namespace {

std::int64_t pick(std::int64_t v, std::int64_t def) {
  return v == 0 ? def : v;
}

// Refuses a value out of range through core::OptionsReader::refuse, so its message is the one
// every option reader gives: "config key 'KEY': expected ALLOWED, got 'VALUE'" (key env.K or
// gamma). The values arrive typed (EnvParams), hence the one-key map to refuse from.
void need(bool ok, const std::string& key, const std::string& value, const std::string& allowed) {
  if (ok) return;
  YAML::Node values(YAML::NodeType::Map);
  values[key] = value;
  core::OptionsReader(values, "").refuse(key, allowed);
}

void require_size(std::int64_t n, std::int64_t lo, std::int64_t hi, const std::string& env) {
  need(n >= lo && n <= hi, "env.size", std::to_string(n),
       std::to_string(lo) + " <= size <= " + std::to_string(hi) + " for " + env);
}

// Refuses an env too large to plan for, with the estimate and the limit (before any allocation).
void require_memory(const std::string& env, std::int64_t S, std::int64_t A, double transitions,
                    const std::string& key) {
  const double bytes =
      estimated_run_bytes(static_cast<double>(S), static_cast<double>(A), transitions);
  if (bytes <= kMaxRunBytes) return;
  const auto gib = [](double b) {
    return core::format_double(std::round(b / (1 << 30) * 10) / 10);
  };
  usage_fail("config key 'env." + key + "': " + env + " with " + std::to_string(S) +
             " states and " + std::to_string(A) + " actions would need about " + gib(bytes) +
             " GiB of memory; the limit is " + gib(kMaxRunBytes) + " GiB; choose a smaller env." +
             key);
}

// RiverSwim: action 0 swims left (deterministic), action 1 right against the current.
struct RiverSwimNumbers {
  double right_start_stay, right_start_move;     // s0
  double right_back, right_stay, right_forward;  // interior states
  double right_end_back, right_end_stay;         // the last state
  double small_reward, large_reward;             // r(s0, left), r(s_{n-1}, right)
};

SparseMdp river_swim(std::int64_t n, double gamma, const RiverSwimNumbers& k,
                     const std::string& source) {
  MdpBuilder b(static_cast<Index>(n), 2, gamma, source);
  for (Index s = 0; s < n; ++s) {
    b.add_transition(s, 0, std::max(s - 1, 0), 1.0);
    if (s == 0) {
      b.add_transition(0, 1, 0, k.right_start_stay);
      b.add_transition(0, 1, 1, k.right_start_move);
    } else if (s == n - 1) {
      b.add_transition(s, 1, s - 1, k.right_end_back);
      b.add_transition(s, 1, s, k.right_end_stay);
    } else {
      b.add_transition(s, 1, s - 1, k.right_back);
      b.add_transition(s, 1, s, k.right_stay);
      b.add_transition(s, 1, s + 1, k.right_forward);
    }
  }
  b.set_reward(0, 0, k.small_reward);
  b.set_reward(static_cast<Index>(n - 1), 1, k.large_reward);
  return b.build();
}

}  // namespace

std::vector<std::uint8_t> deepsea_action_mapping(std::int64_t size, std::uint64_t seed) {
  // numpy's legacy seeding of MT19937 with a 32-bit integer is init_genrand, as std::mt19937
  std::mt19937 gen(static_cast<std::uint32_t>(seed & 0xffffffffu));
  std::vector<std::uint8_t> m(static_cast<std::size_t>(size * size));
  for (auto& x : m) {
    const double a = static_cast<double>(gen() >> 5), b = static_cast<double>(gen() >> 6);
    const double u = (a * 67108864.0 + b) / 9007199254740992.0;  // genrand_res53
    x = u > 0.5 ? 1 : 0;  // binomial(1, p = 0.5) by inversion: X = 1 iff u > (1 - p)^1
  }
  return m;
}

Index deepsea_state(std::int64_t size, std::int64_t row, std::int64_t column) {
  if (row == size) return static_cast<Index>(size * (size + 1) / 2);
  return static_cast<Index>(row * (row + 1) / 2 + column);
}

SparseMdp two_state_example(double gamma) {
  MdpBuilder b(2, 2, gamma, "two-state example");
  b.add_transition(0, 0, 0, 0.5);
  b.add_transition(0, 0, 1, 0.5);
  b.add_transition(1, 0, 0, 0.8);
  b.add_transition(1, 0, 1, 0.2);
  b.add_transition(0, 1, 1, 1.0);
  b.add_transition(1, 1, 0, 0.1);
  b.add_transition(1, 1, 1, 0.9);
  b.set_reward(0, 0, 5);
  b.set_reward(0, 1, 10);
  b.set_reward(1, 0, -1);
  b.set_reward(1, 1, 2);
  return b.build();
}

double estimated_run_bytes(double S, double A, double transitions) {
  return S * A * (8.0 + 8.0 + 8.0 * 8.0) + transitions * 2.0 * (sizeof(Index) + sizeof(double));
}

namespace {

// The built-in environments' builders (EnvironmentEntry::build): each fills e.mdp, e.horizon,
// e.description and, where the env has them, e.terminal and e.bad_action.
void build_riverswim(const EnvParams& p, Environment& e) {
  const std::string src = "env '" + p.name + "'";
  const std::int64_t n = pick(p.size, 6);
  require_size(n, 2, 1'000'000, p.name);
  require_memory(p.name, n, 2, 3 * 2 * n, "size");
  e.horizon = pick(p.horizon, 20);
  const RiverSwimNumbers osband{0.4, 0.6, 0.05, 0.6, 0.35, 0.4, 0.6, 0.005, 1.0};
  // Strehl & Littman pay 10000 only when right at the end stays there (p = 0.3): expected 3000
  const RiverSwimNumbers sl{0.7, 0.3, 0.1, 0.6, 0.3, 0.7, 0.3, 5.0, 10000.0 * 0.3};
  e.mdp = river_swim(n, p.gamma, p.name == "riverswim" ? osband : sl, src);
  e.description = p.name + " size=" + std::to_string(n);
}

void build_deepsea(const EnvParams& p, Environment& e) {
  const std::string src = "env '" + p.name + "'";
  const std::int64_t n = pick(p.size, 10);
  require_size(n, 1, 2000, "deepsea");
  require_memory("deepsea", n * (n + 1) / 2 + 1, 2, 2 * (n * (n + 1) / 2 + 1), "size");
  e.horizon = pick(p.horizon, n);
  const std::vector<std::uint8_t> map =
      p.randomize_actions ? deepsea_action_mapping(n, p.mapping_seed)
                          : std::vector<std::uint8_t>(static_cast<std::size_t>(n * n), 1);
  const auto S = static_cast<Index>(n * (n + 1) / 2 + 1);
  const Index terminal = S - 1;
  MdpBuilder b(S, 2, p.gamma, src);
  e.bad_action.assign(static_cast<std::size_t>(S) * 2, 0);
  for (std::int64_t r = 0; r < n; ++r)
    for (std::int64_t c = 0; c <= r; ++c) {
      const Index s = deepsea_state(n, r, c);
      for (Index a = 0; a < 2; ++a) {
        const bool right = a == map[static_cast<std::size_t>(r * n + c)];
        // reward is computed before the move: +1 for right in the last column, 0.01/N per right
        double reward = 0.0;
        if (right) reward += (c == n - 1 ? 1.0 : 0.0) - 0.01 / static_cast<double>(n);
        const std::int64_t col = right ? std::min(c + 1, n - 1) : std::max<std::int64_t>(c - 1, 0);
        b.add_transition(s, a, deepsea_state(n, r + 1, col), 1.0);
        b.set_reward(s, a, reward);
        if (!right && r == c) e.bad_action[static_cast<std::size_t>(s) * 2 + a] = 1;
      }
    }
  for (Index a = 0; a < 2; ++a) b.add_transition(terminal, a, terminal, 1.0);
  e.mdp = b.build();
  e.terminal.assign(static_cast<std::size_t>(S), 0);
  e.terminal[static_cast<std::size_t>(terminal)] = 1;
  e.description = "deepsea N=" + std::to_string(n) +
                  " mapping_seed=" + std::to_string(p.mapping_seed) +
                  (p.randomize_actions ? "" : " (unrandomised)");
}

void build_chain(const EnvParams& p, Environment& e) {
  const std::string src = "env '" + p.name + "'";
  const std::int64_t n = pick(p.size, 5);
  require_size(n, 2, 1'000'000, "chain");
  require_memory("chain", n, 2, 2 * 2 * n, "size");
  const double fail = p.fail_prob < 0 ? 0.1 : p.fail_prob;
  need(fail <= 1.0, "env.fail_prob", core::format_double(fail), "0 <= fail_prob <= 1");
  e.horizon = pick(p.horizon, 20);
  MdpBuilder b(static_cast<Index>(n), 2, p.gamma, src);
  for (Index s = 0; s < n; ++s) {
    const Index left = std::max(s - 1, 0),
                right = static_cast<Index>(std::min<std::int64_t>(s + 1, n - 1));
    b.add_transition(s, 0, left, 1.0 - fail);
    b.add_transition(s, 0, right, fail);
    b.add_transition(s, 1, right, 1.0 - fail);
    b.add_transition(s, 1, left, fail);
    const double r = s == 0 ? 0.05 : (s == n - 1 ? 1.0 : 0.0);
    b.set_reward(s, 0, r);
    b.set_reward(s, 1, r);
  }
  e.mdp = b.build();
  e.description = "chain size=" + std::to_string(n) + " fail_prob=" + core::format_double(fail);
}

void build_garnet(const EnvParams& p, Environment& e) {
  const std::string src = "env '" + p.name + "'";
  const std::int64_t S = pick(p.size, 50), A = pick(p.actions, 4), B = pick(p.branching, 3);
  require_size(S, 1, 100'000'000, "garnet");
  need(A >= 1 && A <= 1'000'000, "env.actions", std::to_string(A),
       "1 <= actions <= 1e6 for garnet");
  need(B >= 1 && B <= S, "env.branching", std::to_string(B),
       "1 <= branching <= size (" + std::to_string(S) + ") for garnet");
  require_memory("garnet", S, A,
                 static_cast<double>(S) * static_cast<double>(A) * static_cast<double>(B),
                 p.size != 0 ? "size" : "actions");
  e.horizon = pick(p.horizon, 20);
  core::Rng rng = core::make_rng(p.seed, {core::stream_id(core::StreamPurpose::problem)});
  SparseMdp m;
  m.num_states = static_cast<Index>(S);
  m.num_actions = static_cast<Index>(A);
  m.gamma = p.gamma;
  m.reward = QTable(S, A);
  m.initial = Eigen::VectorXd::Zero(S);
  m.initial[0] = 1.0;
  m.row_start.reserve(static_cast<std::size_t>(S * A + 1));
  m.next_state.reserve(static_cast<std::size_t>(S * A * B));
  m.probability.reserve(static_cast<std::size_t>(S * A * B));
  m.row_start.push_back(0);
  std::vector<Index> succ(static_cast<std::size_t>(B));
  std::vector<double> cuts(static_cast<std::size_t>(B + 1));
  for (std::int64_t k = 0; k < S * A; ++k) {
    // B distinct successors by rejection (B ≤ S), probabilities from B − 1 sorted uniform cuts
    for (std::int64_t i = 0; i < B; ++i) {
      Index cand;
      do {
        cand = static_cast<Index>(core::uniform_index(rng, static_cast<std::size_t>(S)));
      } while (std::find(succ.begin(), succ.begin() + i, cand) != succ.begin() + i);
      succ[static_cast<std::size_t>(i)] = cand;
    }
    std::sort(succ.begin(), succ.end());
    cuts[0] = 0.0;
    cuts[static_cast<std::size_t>(B)] = 1.0;
    for (std::int64_t i = 1; i < B; ++i) cuts[static_cast<std::size_t>(i)] = core::uniform01(rng);
    std::sort(cuts.begin(), cuts.end());
    for (std::int64_t i = 0; i < B; ++i) {
      m.next_state.push_back(succ[static_cast<std::size_t>(i)]);
      m.probability.push_back(cuts[static_cast<std::size_t>(i + 1)] -
                              cuts[static_cast<std::size_t>(i)]);
    }
    m.row_start.push_back(static_cast<std::int64_t>(m.next_state.size()));
    m.reward.data()[k] = core::uniform01(rng);
  }
  validate(m, src);
  e.mdp = std::move(m);
  e.description = "garnet S=" + std::to_string(S) + " A=" + std::to_string(A) +
                  " branching=" + std::to_string(B) + " seed=" + std::to_string(p.seed);
}

void build_gridworld(const EnvParams& p, Environment& e) {
  const std::string src = "env '" + p.name + "'";
  const std::int64_t n = pick(p.size, 6);
  require_size(n, 2, 3000, "gridworld");
  require_memory("gridworld", n * n, 4, n * n * 4 * 5, "size");
  const double slip = p.slip < 0 ? 0.0 : p.slip;
  need(slip <= 1.0, "env.slip", core::format_double(slip), "0 <= slip <= 1");
  e.horizon = pick(p.horizon, 3 * n);
  const auto S = static_cast<Index>(n * n);
  const Index goal = S - 1;
  MdpBuilder b(S, 4, p.gamma, src);
  const int dr[4] = {-1, 0, 1, 0}, dc[4] = {0, 1, 0, -1};  // up, right, down, left
  for (Index s = 0; s < S; ++s) {
    const std::int64_t r = s / n, c = s % n;
    for (Index a = 0; a < 4; ++a) {
      if (s == goal) {
        b.add_transition(s, a, s, 1.0);
        continue;
      }
      double to_goal = 0.0;
      for (int m = 0; m < 4; ++m) {
        const double pm = (m == a ? 1.0 - slip : 0.0) + slip / 4.0;
        if (pm == 0.0) continue;
        const std::int64_t nr = std::clamp<std::int64_t>(r + dr[m], 0, n - 1);
        const std::int64_t nc = std::clamp<std::int64_t>(c + dc[m], 0, n - 1);
        const auto next = static_cast<Index>(nr * n + nc);
        b.add_transition(s, a, next, pm);
        if (next == goal) to_goal += pm;
      }
      b.set_reward(s, a, to_goal);  // +1 paid on entering the goal, as an expected reward
    }
  }
  e.mdp = b.build();
  e.terminal.assign(static_cast<std::size_t>(S), 0);
  e.terminal[static_cast<std::size_t>(goal)] = 1;
  e.description = "gridworld size=" + std::to_string(n) + " slip=" + core::format_double(slip);
}

// An env key that is ~ (the env's own default, which EnvParams spells 0) or a positive integer;
// 0 is no hidden "default" here, it is refused like any other value out of range.
void positive_or_default(core::OptionSchema<EnvParams>& s, const std::string& key,
                         std::int64_t EnvParams::*member, const std::string& doc) {
  s.option({.key = key,
            .accepts = "a positive integer (or ~ for the env's default)",
            .default_yaml = "~",
            .doc = doc},
           [member](const core::OptionsReader& r, const std::string& k, EnvParams& p) {
             const YAML::Node n = r.node(k);
             if (n.IsNull()) {
               p.*member = 0;
               return;
             }
             // Plain decimal only, as everywhere: 010 is not read as 10 (nor as octal 8).
             const bool non_decimal = n.IsScalar() && core::is_non_decimal_integer(n.Scalar());
             const auto v =
                 n.IsScalar() && !non_decimal ? core::parse_int64(n.Scalar()) : std::nullopt;
             if (!v || *v < 1)
               r.refuse(k, std::string("a positive integer") +
                               (non_decimal ? core::kPlainDecimalNote : "") +
                               " (or ~ for the env's default)");
             p.*member = *v;
           });
}

// A probability, in [0, 1].
std::function<bool(double)> probability() {
  return [](double x) { return x >= 0 && x <= 1; };
}

// The built-in environments, in the order `maxinfo tabular --help` and list_environments show.
std::vector<EnvironmentEntry> builtin_environments() {
  return {
      {.info = {.name = "riverswim",
                .description = "RiverSwim, Osband, Russo & Van Roy 2013 (TabulaRL): "
                               "r(s0,left)=0.005, r(end,right)=1",
                .params = {{"size", "6"}, {"horizon", "20"}}},
       .build = build_riverswim},
      {.info = {.name = "riverswim-sl",
                .description = "RiverSwim, Strehl & Littman 2008 numbers: r(s0,left)=5, 10000 "
                               "when right at the end stays",
                .params = {{"size", "6"}, {"horizon", "20"}}},
       .build = build_riverswim},
      {.info = {.name = "deepsea",
                .description = "bsuite DeepSea(N), deterministic: N x N grid, move cost 0.01/N, "
                               "+1 at (N-1,N-1), N steps",
                .params = {{"size", "10"},
                           {"mapping_seed", "42"},
                           {"randomize_actions", "true"},
                           {"horizon", "N"}}},
       .build = build_deepsea},
      {.info = {.name = "chain",
                .description = "rlberry Chain(L): the move fails (goes the other way) w.p. "
                               "fail_prob; r(s0)=0.05, r(end)=1",
                .params = {{"size", "5"}, {"fail_prob", "0.1"}, {"horizon", "20"}}},
       .build = build_chain},
      {.info = {.name = "garnet",
                .description = "random Garnet(S, A, branching): successors uniform, "
                               "probabilities a random partition, r ~ U(0,1)",
                .params = {{"size", "50"},
                           {"actions", "4"},
                           {"branching", "3"},
                           {"seed", "0"},
                           {"horizon", "20"}}},
       .build = build_garnet},
      {.info = {.name = "gridworld",
                .description = "size x size grid from (0,0), 4 moves, +1 on entering the "
                               "absorbing goal (size-1,size-1)",
                .params = {{"size", "6"}, {"slip", "0"}, {"horizon", "3*size"}}},
       .build = build_gridworld},
  };
}

// The one registry; a function-local static, so it is filled before any static registration
// (another file's `register_environment` at start-up) reaches it, whatever the order.
core::Registry<EnvironmentEntry>& mutable_registry() {
  static core::Registry<EnvironmentEntry> r(
      "environment", [](const EnvironmentEntry& e) -> const std::string& { return e.info.name; },
      builtin_environments());
  return r;
}

}  // namespace

const core::OptionSchema<EnvParams>& env_options() {
  static const core::OptionSchema<EnvParams> schema = [] {
    using P = EnvParams;
    core::OptionSchema<P> s;
    s.text("name", &P::name, "deepsea",
           "the environment: riverswim | riverswim-sl | deepsea | chain | garnet | gridworld, or "
           "a registered one",
           "a registered environment");
    positive_or_default(s, "size", &P::size,
                        "chain length, DeepSea N, Garnet S, gridworld side; ~ = the env's default "
                        "(riverswim 6, deepsea 10, chain 5, garnet 50, gridworld 6)");
    positive_or_default(s, "actions", &P::actions, "garnet: actions (~ = 4)");
    positive_or_default(s, "branching", &P::branching, "garnet: successors per (s, a) (~ = 3)");
    s.number("fail_prob", &P::fail_prob, "0.1",
             "chain: the move goes the other way with this probability", "0 <= fail_prob <= 1",
             probability())
        .number("slip", &P::slip, "0", "gridworld: a uniformly random move with this probability",
                "0 <= slip <= 1", probability())
        .seed("mapping_seed", &P::mapping_seed, "42",
              "deepsea: bsuite's action-mapping seed (its sweep uses 42)")
        .flag("randomize_actions", &P::randomize_actions, "true",
              "deepsea: false = action 1 is right everywhere (debug)")
        .seed("seed", &P::seed, "0", "garnet: the draw");
    positive_or_default(s, "horizon", &P::horizon, "episode length; ~ = the env's default");
    return s;
  }();
  return schema;
}

const core::Registry<EnvironmentEntry>& environment_registry() {
  return mutable_registry();
}

bool register_environment(EnvironmentEntry entry) {
  // The registry checks the name (empty or taken); a missing build is the same kind of mistake.
  if (!entry.build) fail("registering an environment: '" + entry.info.name + "' has no build");
  mutable_registry().add(std::move(entry));
  return true;
}

std::vector<EnvInfo> list_environments() {
  std::vector<EnvInfo> infos;
  for (const EnvironmentEntry& e : environment_registry().entries()) infos.push_back(e.info);
  return infos;
}

Environment make_environment(const EnvParams& p) {
  need(p.gamma >= 0.0 && p.gamma < 1.0, "gamma", core::format_double(p.gamma), "0 <= gamma < 1");
  const EnvironmentEntry& entry = environment_registry().get(p.name, "config key 'env.name': ");
  Environment e;
  e.name = p.name;
  entry.build(p, e);
  need(e.horizon >= 1, "env.horizon", std::to_string(e.horizon), "horizon >= 1 (0 = default)");
  if (e.terminal.empty()) e.terminal.assign(static_cast<std::size_t>(e.mdp.num_states), 0);
  if (e.bad_action.empty())
    e.bad_action.assign(static_cast<std::size_t>(e.mdp.num_states) * e.mdp.num_actions, 0);
  e.optimal_return = finite_horizon_optimal_values(e.mdp, e.horizon).dot(e.mdp.initial);
  return e;
}

}  // namespace maxinfo::tabular
