#include "maxinfo/tabular/mdp.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::tabular {
namespace {

constexpr double kRowTolerance = 1e-9;

std::string num(double v) {
  return core::format_double(v);
}

std::string sa_text(Index s, Index a) {
  return "(s=" + std::to_string(s) + ", a=" + std::to_string(a) + ")";
}

}  // namespace

void validate(const SparseMdp& m, const std::string& source) {
  const std::string where = source + ": ";
  if (m.num_states < 1)
    usage_fail(where + "'states' must be >= 1, got " + std::to_string(m.num_states));
  if (m.num_actions < 1)
    usage_fail(where + "'actions' must be >= 1, got " + std::to_string(m.num_actions));
  if (!(m.gamma >= 0.0 && m.gamma < 1.0))
    usage_fail(where + "'gamma' must lie in [0, 1), got " + num(m.gamma));
  const std::int64_t rows = static_cast<std::int64_t>(m.num_states) * m.num_actions;
  if (static_cast<std::int64_t>(m.row_start.size()) != rows + 1 || m.row_start.front() != 0 ||
      m.row_start.back() != m.num_transitions() || m.probability.size() != m.next_state.size()) {
    usage_fail(where + "transition arrays are inconsistent with " + std::to_string(m.num_states) +
               " states and " + std::to_string(m.num_actions) + " actions");
  }
  if (m.reward.rows() != m.num_states || m.reward.cols() != m.num_actions)
    usage_fail(where + "'rewards' must be " + std::to_string(m.num_states) + " rows of " +
               std::to_string(m.num_actions) + " values");
  if (m.initial.size() != m.num_states)
    usage_fail(where + "'initial' must have " + std::to_string(m.num_states) + " entries, got " +
               std::to_string(m.initial.size()));
  for (Index s = 0; s < m.num_states; ++s) {
    for (Index a = 0; a < m.num_actions; ++a) {
      const std::int64_t k = m.row(s, a);
      if (!std::isfinite(m.reward(s, a)))
        usage_fail(where + "reward " + sa_text(s, a) + " must be finite, got " +
                   num(m.reward(s, a)));
      if (m.row_start[k + 1] <= m.row_start[k])
        usage_fail(where + "transition " + sa_text(s, a) +
                   " has no successor; every state-action pair needs P(.|s,a)");
      double sum = 0.0;
      for (std::int64_t j = m.row_start[k]; j < m.row_start[k + 1]; ++j) {
        const double p = m.probability[j];
        const Index n = m.next_state[j];
        if (n < 0 || n >= m.num_states)
          usage_fail(where + "transition " + sa_text(s, a) + ": next state " + std::to_string(n) +
                     " is outside [0, " + std::to_string(m.num_states - 1) + "]");
        if (!(p >= 0.0 && p <= 1.0))
          usage_fail(where + "transition " + sa_text(s, a) + " -> " + std::to_string(n) +
                     ": probability " + num(p) + " is outside [0, 1]");
        if (j > m.row_start[k] && m.next_state[j] <= m.next_state[j - 1])
          usage_fail(where + "transition " + sa_text(s, a) +
                     ": successors must be sorted and distinct");
        sum += p;
      }
      if (std::abs(sum - 1.0) > kRowTolerance)
        usage_fail(where + "transition " + sa_text(s, a) + ": probabilities sum to " + num(sum) +
                   ", must sum to 1 within 1e-9");
    }
  }
  double total = 0.0;
  for (Index s = 0; s < m.num_states; ++s) {
    const double p = m.initial[s];
    if (!(p >= 0.0 && p <= 1.0))
      usage_fail(where + "'initial' entry " + std::to_string(s) + " is " + num(p) +
                 ", must lie in [0, 1]");
    total += p;
  }
  if (std::abs(total - 1.0) > kRowTolerance)
    usage_fail(where + "'initial' sums to " + num(total) + ", must sum to 1 within 1e-9");
}

MdpBuilder::MdpBuilder(Index num_states, Index num_actions, double gamma, std::string source)
    : num_states_(num_states),
      num_actions_(num_actions),
      gamma_(gamma),
      source_(std::move(source)) {
  if (num_states < 1)
    usage_fail(source_ + ": 'states' must be >= 1, got " + std::to_string(num_states));
  if (num_actions < 1)
    usage_fail(source_ + ": 'actions' must be >= 1, got " + std::to_string(num_actions));
  if (!(gamma >= 0.0 && gamma < 1.0))
    usage_fail(source_ + ": 'gamma' must lie in [0, 1), got " + num(gamma));
  const double bytes =
      mdp_table_bytes(static_cast<double>(num_states), static_cast<double>(num_actions));
  if (bytes > kMaxMdpTableBytes) {
    usage_fail(source_ + ": " + std::to_string(num_states) + " states x " +
               std::to_string(num_actions) + " actions would need about " +
               num(std::round(bytes / (1 << 30))) + " GiB for the MDP's tables; the limit is " +
               num(kMaxMdpTableBytes / (1 << 30)) + " GiB");
  }
  reward_ = QTable::Zero(num_states, num_actions);
  initial_ = Eigen::VectorXd::Zero(num_states);
  initial_[0] = 1.0;
}

void MdpBuilder::check_state(Index s, const char* what) const {
  if (s < 0 || s >= num_states_)
    usage_fail(source_ + ": " + what + " " + std::to_string(s) + " is outside [0, " +
               std::to_string(num_states_ - 1) + "]");
}

void MdpBuilder::check_action(Index a) const {
  if (a < 0 || a >= num_actions_)
    usage_fail(source_ + ": action " + std::to_string(a) + " is outside [0, " +
               std::to_string(num_actions_ - 1) + "]");
}

void MdpBuilder::add_transition(Index s, Index a, Index next, double p) {
  check_state(s, "state");
  check_action(a);
  check_state(next, "next state");
  if (!(p >= 0.0 && p <= 1.0))
    usage_fail(source_ + ": transition " + sa_text(s, a) + " -> " + std::to_string(next) +
               ": probability " + num(p) + " is outside [0, 1]");
  entries_.push_back({s, a, next, p});
}

void MdpBuilder::set_reward(Index s, Index a, double r) {
  check_state(s, "state");
  check_action(a);
  reward_(s, a) = r;
}

void MdpBuilder::set_initial(const Eigen::VectorXd& initial) {
  if (initial.size() != num_states_)
    usage_fail(source_ + ": 'initial' must have " + std::to_string(num_states_) + " entries, got " +
               std::to_string(initial.size()));
  initial_ = initial;
}

SparseMdp MdpBuilder::build() const {
  std::vector<Entry> e = entries_;
  std::sort(e.begin(), e.end(), [](const Entry& x, const Entry& y) {
    if (x.s != y.s) return x.s < y.s;
    if (x.a != y.a) return x.a < y.a;
    return x.next < y.next;
  });
  SparseMdp m;
  m.num_states = num_states_;
  m.num_actions = num_actions_;
  m.gamma = gamma_;
  m.reward = reward_;
  m.initial = initial_;
  const std::int64_t rows = static_cast<std::int64_t>(num_states_) * num_actions_;
  m.row_start.assign(static_cast<std::size_t>(rows + 1), 0);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (i > 0 && e[i].s == e[i - 1].s && e[i].a == e[i - 1].a && e[i].next == e[i - 1].next) {
      m.probability.back() += e[i].p;  // duplicates add up
      continue;
    }
    m.next_state.push_back(e[i].next);
    m.probability.push_back(e[i].p);
    ++m.row_start[static_cast<std::size_t>(m.row(e[i].s, e[i].a) + 1)];
  }
  for (std::int64_t k = 0; k < rows; ++k) m.row_start[k + 1] += m.row_start[k];
  validate(m, source_);
  return m;
}

namespace {

std::string at(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

template <class T>
T scalar(const YAML::Node& n, const std::string& file, const std::string& key, const char* type) {
  if (!n.IsScalar())
    usage_fail(at(file, n) + ": key '" + key + "' must be " + type + ", got " +
               core::describe_yaml(n));
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    usage_fail(at(file, n) + ": key '" + key + "' must be " + type + ", got '" + n.Scalar() + "'");
  }
}

// A plain decimal integer: not yaml-cpp's as<>, which reads a leading 0 as octal (states: 010 would
// be 8 states).
long long integer(const YAML::Node& n, const std::string& file, const std::string& key) {
  const std::optional<std::int64_t> v = n.IsScalar() ? core::parse_int64(n.Scalar()) : std::nullopt;
  if (!v) {
    usage_fail(at(file, n) + ": key '" + key + "' must be an integer, got " +
               core::describe_yaml(n));
  }
  return *v;
}

double number(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar())
    usage_fail(at(file, n) + ": key '" + key + "' must be a number, got " + core::describe_yaml(n));
  const std::optional<double> v = core::parse_double(n.Scalar());
  if (!v)
    usage_fail(at(file, n) + ": key '" + key + "' must be a number, got '" + n.Scalar() + "'");
  return *v;
}

}  // namespace

SparseMdp load_mdp_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  // missing, not a regular file, invalid YAML or a key given twice: UsageError naming file:line
  const YAML::Node root = core::load_yaml_file(file, "MDP file");
  if (!root.IsMap()) usage_fail("MDP file '" + file + "' must hold a YAML map (docs/tabular.md)");
  static const char* const kAllowed[] = {"states",  "actions",     "gamma",          "initial",
                                         "rewards", "transitions", "transitions_csv"};
  for (const auto& kv : root) {
    // A complex key (`? [a]`) is no name; as<std::string>() would throw a bare YAML exception.
    if (!kv.first.IsScalar())
      usage_fail(at(file, kv.first) + ": a key must be a name, got " +
                 core::describe_yaml(kv.first));
    const std::string k = kv.first.Scalar();
    if (std::find(std::begin(kAllowed), std::end(kAllowed), k) == std::end(kAllowed))
      usage_fail(
          at(file, kv.first) + ": unknown key '" + k +
          "'; allowed: states, actions, gamma, initial, rewards, transitions, transitions_csv");
  }
  for (const char* k : {"states", "actions", "gamma", "rewards"})
    if (!root[k]) usage_fail("MDP file '" + file + "': missing key '" + k + "'");
  const bool inline_t = static_cast<bool>(root["transitions"]);
  const bool csv_t = static_cast<bool>(root["transitions_csv"]);
  if (inline_t == csv_t)
    usage_fail("MDP file '" + file + "': give exactly one of 'transitions' and 'transitions_csv'");

  const long long S = integer(root["states"], file, "states");
  const long long A = integer(root["actions"], file, "actions");
  if (S < 1 || S > 100'000'000)
    usage_fail(at(file, root["states"]) + ": key 'states' must be in [1, 1e8], got " +
               std::to_string(S));
  if (A < 1 || A > 1'000'000)
    usage_fail(at(file, root["actions"]) + ": key 'actions' must be in [1, 1e6], got " +
               std::to_string(A));
  const double gamma = number(root["gamma"], file, "gamma");
  MdpBuilder b(static_cast<Index>(S), static_cast<Index>(A), gamma, file);

  const YAML::Node rewards = root["rewards"];
  if (!rewards.IsSequence() || static_cast<long long>(rewards.size()) != S)
    usage_fail(at(file, rewards) + ": key 'rewards' must be a list of " + std::to_string(S) +
               " rows (one per state), got " + core::describe_yaml(rewards));
  for (long long s = 0; s < S; ++s) {
    const YAML::Node row = rewards[static_cast<std::size_t>(s)];
    const std::string key = "rewards[" + std::to_string(s) + "]";
    if (!row.IsSequence() || static_cast<long long>(row.size()) != A)
      usage_fail(at(file, row) + ": key '" + key + "' must list " + std::to_string(A) +
                 " rewards (one per action)");
    for (long long a = 0; a < A; ++a)
      b.set_reward(
          static_cast<Index>(s), static_cast<Index>(a),
          number(row[static_cast<std::size_t>(a)], file, key + "[" + std::to_string(a) + "]"));
  }
  if (const YAML::Node init = root["initial"]) {
    if (!init.IsSequence() || static_cast<long long>(init.size()) != S)
      usage_fail(at(file, init) + ": key 'initial' must list " + std::to_string(S) +
                 " probabilities");
    Eigen::VectorXd rho(S);
    for (long long s = 0; s < S; ++s)
      rho[s] =
          number(init[static_cast<std::size_t>(s)], file, "initial[" + std::to_string(s) + "]");
    b.set_initial(rho);
  }
  auto integer_in = [&](double v, const std::string& where, const std::string& key) {
    // Out of Index's range the cast below would be undefined; add_transition checks the range.
    if (!std::isfinite(v) || v != std::floor(v) || v < std::numeric_limits<Index>::min() ||
        v > std::numeric_limits<Index>::max())
      usage_fail(where + ": '" + key + "' must be an integer index, got " + num(v));
    return static_cast<Index>(v);
  };
  if (inline_t) {
    const YAML::Node t = root["transitions"];
    if (!t.IsSequence())
      usage_fail(at(file, t) +
                 ": key 'transitions' must be a list of [state, action, next_state, probability]");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const YAML::Node e = t[i];
      const std::string key = "transitions[" + std::to_string(i) + "]";
      if (!e.IsSequence() || e.size() != 4)
        usage_fail(at(file, e) + ": key '" + key +
                   "' must be [state, action, next_state, probability]");
      const std::string w = at(file, e);
      b.add_transition(integer_in(number(e[0], file, key), w, key + "[0] (state)"),
                       integer_in(number(e[1], file, key), w, key + "[1] (action)"),
                       integer_in(number(e[2], file, key), w, key + "[2] (next_state)"),
                       number(e[3], file, key + "[3]"));
    }
  } else {
    const std::string rel =
        scalar<std::string>(root["transitions_csv"], file, "transitions_csv", "a file name");
    const std::filesystem::path csv_path = path.parent_path() / rel;
    if (!std::filesystem::is_regular_file(csv_path))
      usage_fail(at(file, root["transitions_csv"]) + ": key 'transitions_csv': file '" +
                 csv_path.string() + "' does not exist");
    const core::CsvTable table = core::read_csv(csv_path);
    const std::size_t cs = table.column("state"), ca = table.column("action"),
                      cn = table.column("next_state"), cp = table.column("probability");
    const std::string cf = csv_path.string();
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const std::string w = cf + ":" + std::to_string(table.lines[r]);
      b.add_transition(integer_in(core::parse_double_field(table, r, cs, cf), w, "state"),
                       integer_in(core::parse_double_field(table, r, ca, cf), w, "action"),
                       integer_in(core::parse_double_field(table, r, cn, cf), w, "next_state"),
                       core::parse_double_field(table, r, cp, cf));
    }
  }
  return b.build();
}

std::string mdp_to_yaml(const SparseMdp& m) {
  std::ostringstream o;
  o << "states: " << m.num_states << "\nactions: " << m.num_actions << "\ngamma: " << num(m.gamma)
    << "\ninitial: [";
  for (Index s = 0; s < m.num_states; ++s) o << (s ? ", " : "") << num(m.initial[s]);
  o << "]\nrewards:\n";
  for (Index s = 0; s < m.num_states; ++s) {
    o << "  - [";
    for (Index a = 0; a < m.num_actions; ++a) o << (a ? ", " : "") << num(m.reward(s, a));
    o << "]\n";
  }
  o << "transitions:  # [state, action, next_state, probability]\n";
  for (Index s = 0; s < m.num_states; ++s)
    for (Index a = 0; a < m.num_actions; ++a) {
      const std::int64_t k = m.row(s, a);
      for (std::int64_t j = m.row_start[k]; j < m.row_start[k + 1]; ++j)
        o << "  - [" << s << ", " << a << ", " << m.next_state[j] << ", " << num(m.probability[j])
          << "]\n";
    }
  return o.str();
}

Index sample_next_state(const SparseMdp& m, Index s, Index a, core::Rng& rng) {
  const std::int64_t k = m.row(s, a);
  const std::int64_t begin = m.row_start[k], end = m.row_start[k + 1];
  double u = core::uniform01(rng);
  for (std::int64_t j = begin; j < end - 1; ++j) {
    u -= m.probability[j];
    if (u < 0.0) return m.next_state[j];
  }
  return m.next_state[end - 1];  // the last successor absorbs rounding
}

Index sample_initial_state(const SparseMdp& m, core::Rng& rng) {
  double u = core::uniform01(rng);
  Index last = 0;
  for (Index s = 0; s < m.num_states; ++s) {
    if (m.initial[s] <= 0.0) continue;
    last = s;
    u -= m.initial[s];
    if (u < 0.0) return s;
  }
  return last;  // rounding: the last state with positive probability
}

SparseMdp with_gamma(const SparseMdp& mdp, double gamma) {
  SparseMdp m = mdp;
  m.gamma = gamma;
  validate(m, "with_gamma");
  return m;
}

}  // namespace maxinfo::tabular
