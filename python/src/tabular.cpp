// maxinfo.tabular: MDPs from numpy, the soft Bellman solvers, the Theorem 3.1 checks, and the
// environments and agents by name (docs/python.md).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>

#include "convert.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/tabular/agents.hpp"
#include "maxinfo/tabular/checks.hpp"
#include "maxinfo/tabular/environments.hpp"
#include "maxinfo/tabular/experiment.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::python {
namespace {

namespace tab = tabular;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void check_probability(double p, const std::string& where) {
  if (!std::isfinite(p))
    throw UsageError("P" + where + " = " + core::format_double(p) +
                     ": every probability must be finite");
  if (p < 0.0 || p > 1.0)
    throw UsageError("P" + where + " = " + core::format_double(p) +
                     ": probabilities must lie in [0, 1]");
}

// An MDP from dense P (S, A, S) or a scipy.sparse matrix (S·A, S), R (S, A) and γ.
tab::SparseMdp make_mdp(py::handle P, const Array& R, double gamma, py::handle initial) {
  if (R.ndim() != 2) throw UsageError("R: expected shape (S, A), got " + shape_of(R));
  const auto S = static_cast<tab::Index>(R.shape(0)), A = static_cast<tab::Index>(R.shape(1));
  if (S < 1 || A < 1) throw UsageError("R: expected S >= 1 states and A >= 1 actions");
  tab::SparseMdp mdp;
  mdp.num_states = S;
  mdp.num_actions = A;
  mdp.gamma = gamma;
  mdp.reward = Eigen::Map<const tab::QTable>(R.data(), S, A);
  if (!mdp.reward.allFinite()) throw UsageError("R: every reward must be finite");
  mdp.row_start.assign(1, 0);
  if (py::hasattr(P, "tocsr")) {  // scipy.sparse, rows s·A + a
    const py::object csr = P.attr("tocsr")();
    const py::tuple shape = csr.attr("shape");
    if (shape[0].cast<py::ssize_t>() != S * A || shape[1].cast<py::ssize_t>() != S)
      throw UsageError("P: a sparse P must have shape (S*A, S) = (" + std::to_string(S * A) + ", " +
                       std::to_string(S) + ")");
    csr.attr("sort_indices")();
    const auto indptr = csr.attr("indptr").cast<py::array_t<std::int64_t, py::array::forcecast>>();
    const auto indices =
        csr.attr("indices").cast<py::array_t<std::int64_t, py::array::forcecast>>();
    const auto data = csr.attr("data").cast<Array>();
    for (py::ssize_t k = 0; k < S * A; ++k) {
      for (auto j = indptr.at(k); j < indptr.at(k + 1); ++j) {
        const double p = data.at(j);
        check_probability(p, "[" + std::to_string(k) + ", " + std::to_string(indices.at(j)) + "]");
        if (p == 0.0) continue;
        mdp.next_state.push_back(static_cast<tab::Index>(indices.at(j)));
        mdp.probability.push_back(p);
      }
      mdp.row_start.push_back(static_cast<std::int64_t>(mdp.next_state.size()));
    }
  } else {
    const Array dense = P.cast<Array>();
    if (dense.ndim() != 3 || dense.shape(0) != S || dense.shape(1) != A || dense.shape(2) != S)
      throw UsageError("P: expected shape (S, A, S) = (" + std::to_string(S) + ", " +
                       std::to_string(A) + ", " + std::to_string(S) + ") to match R, got " +
                       shape_of(dense));
    const double* p = dense.data();
    for (tab::Index s = 0; s < S; ++s)
      for (tab::Index a = 0; a < A; ++a) {
        for (tab::Index t = 0; t < S; ++t) {
          const double v = *p++;
          check_probability(v, "[" + std::to_string(s) + ", " + std::to_string(a) + ", " +
                                   std::to_string(t) + "]");
          if (v == 0.0) continue;
          mdp.next_state.push_back(t);
          mdp.probability.push_back(v);
        }
        mdp.row_start.push_back(static_cast<std::int64_t>(mdp.next_state.size()));
      }
  }
  if (initial.is_none()) {
    mdp.initial = Eigen::VectorXd::Constant(S, 1.0 / S);
  } else {
    mdp.initial = initial.cast<Eigen::VectorXd>();
    if (mdp.initial.size() != S)
      throw UsageError("initial: expected " + std::to_string(S) + " probabilities");
  }
  if (!(gamma >= 0.0 && gamma < 1.0))
    throw UsageError("gamma = " + core::format_double(gamma) + ": expected 0 <= gamma < 1");
  tab::validate(mdp, "MDP");
  return mdp;
}

tab::QTable bonus_of(const tab::SparseMdp& mdp, py::handle bonus) {
  if (bonus.is_none()) return {};
  const Array b = bonus.cast<Array>();
  if (b.ndim() != 2 || b.shape(0) != mdp.num_states || b.shape(1) != mdp.num_actions)
    throw UsageError("bonus: expected shape (S, A) = (" + std::to_string(mdp.num_states) + ", " +
                     std::to_string(mdp.num_actions) + "), got " + shape_of(b));
  tab::QTable q = Eigen::Map<const tab::QTable>(b.data(), mdp.num_states, mdp.num_actions);
  if (!q.allFinite()) throw UsageError("bonus: every value must be finite");
  return q;
}

tab::IterationOptions iteration_options(double tolerance, std::int64_t max_iterations,
                                        const std::atomic<bool>* stop) {
  tab::IterationOptions o;
  o.tolerance = tolerance;
  o.max_iterations = max_iterations;
  if (stop != nullptr) o.should_stop = [stop] { return stop->load(); };
  return o;
}

py::dict solution(const tab::QTable& q, const tab::QTable& bonus, tab::SoftParams p) {
  py::dict d;
  d["Q"] = q;
  d["V"] = tab::soft_state_value(q, bonus, p);
  d["pi"] = tab::soft_improvement(q, bonus, p);
  return d;
}

// The keys run_agent's env_params takes: the declared env.* keys (tabular::env_options) but the
// name, which is run_agent's `env` argument, then gamma.
std::vector<std::string> env_keys() {
  std::vector<std::string> keys;
  for (const core::OptionDoc& d : tab::env_options().docs())
    if (d.key != "name") keys.push_back(d.key);
  keys.push_back("gamma");
  return keys;
}

// run_agent's env_params: the EnvParams keys and gamma, each as its type (numpy scalars
// included) through the config's reader, so a float for an integer key, say, is refused naming
// the key, the value and what is allowed. 0 or a negative probability is the env's default, as
// in make_environment's keywords (the CLI's env.* keys spell that default ~ instead).
tab::EnvParams run_env_params(const std::string& env_name, const py::dict& env) {
  tab::EnvParams p;
  p.name = env_name;
  const YAML::Node values = to_yaml(env, "env");
  const core::OptionsReader r(values, "env");
  auto seed_of = [&](const std::string& k) {
    const YAML::Node v = values[k];
    const auto x = v.IsScalar() ? core::parse_uint64(v.Scalar()) : std::nullopt;
    if (!x) r.refuse(k, "a non-negative integer");
    return *x;
  };
  for (auto kv : values) {
    const std::string k = kv.first.Scalar();
    if (k == "size")
      p.size = r.integer(k, 0);
    else if (k == "actions")
      p.actions = r.integer(k, 0);
    else if (k == "branching")
      p.branching = r.integer(k, 0);
    else if (k == "fail_prob")
      p.fail_prob = r.number(k);
    else if (k == "slip")
      p.slip = r.number(k);
    else if (k == "mapping_seed")
      p.mapping_seed = seed_of(k);
    else if (k == "randomize_actions")
      p.randomize_actions = r.flag(k);
    else if (k == "seed")
      p.seed = seed_of(k);
    else if (k == "horizon")
      p.horizon = r.integer(k, 0);
    else if (k == "gamma")
      p.gamma = r.number(k);
    else
      // the registries' one wording for an unknown name, the closest key suggested
      usage_fail("config key 'env': " + core::unknown_name_message("key", k, env_keys()));
  }
  return p;
}

// run_agent's agent: its defaults with `options` over them; a key the agent does not have is
// refused with the closest one (an unknown agent is left to parse_agent, which names it).
tab::AgentSpec run_agent_spec(const std::string& agent, const py::dict& options) {
  const YAML::Node defaults = tab::agent_defaults()[agent];
  YAML::Node params =
      defaults.IsDefined() ? YAML::Clone(defaults) : YAML::Node(YAML::NodeType::Map);
  std::vector<std::string> known;
  if (defaults.IsDefined())
    for (auto kv : defaults) known.push_back(kv.first.Scalar());
  for (auto kv : options) {
    const std::string k = py::str(kv.first);
    if (defaults.IsDefined() && !defaults[k].IsDefined())
      usage_fail("config key 'agent." + agent +
                 "': " + core::unknown_name_message("key", k, known));
    params[k] = to_yaml(kv.second, "agent." + agent + "." + k);
  }
  return tab::parse_agent(agent, params);
}

}  // namespace

void bind_tabular(py::module_& m) {
  m.doc() = "Finite MDPs, soft Bellman solvers with an information bonus, Theorem 3.1 checks";

  py::class_<tab::SparseMdp>(m, "MDP", "A finite discounted MDP (S, A, P, R, γ, ρ0).")
      .def(py::init(&make_mdp), py::arg("P"), py::arg("R"), py::arg("gamma"),
           py::arg("initial") = py::none(),
           "P: (S, A, S) dense or scipy.sparse (S*A, S) with rows s*A + a; R: (S, A); "
           "0 <= gamma < 1; initial: ρ0 (uniform when omitted). ValueError naming P, R, gamma "
           "or initial on a wrong shape, NaN, a negative probability or a row not summing to 1.")
      .def_readonly("num_states", &tab::SparseMdp::num_states, "S.")
      .def_readonly("num_actions", &tab::SparseMdp::num_actions, "A.")
      .def_readonly("gamma", &tab::SparseMdp::gamma, "The discount γ.")
      .def_property_readonly(
          "R", [](const tab::SparseMdp& mdp) { return mdp.reward; }, "r(s, a) (S, A).")
      .def_property_readonly(
          "P",
          [](const tab::SparseMdp& mdp) {
            const py::ssize_t S = mdp.num_states, A = mdp.num_actions;
            py::array_t<double> p({S, A, S});
            std::fill(p.mutable_data(), p.mutable_data() + S * A * S, 0.0);
            double* out = p.mutable_data();
            for (std::int64_t k = 0; k < S * A; ++k)
              for (auto j = mdp.row_start[static_cast<std::size_t>(k)];
                   j < mdp.row_start[static_cast<std::size_t>(k) + 1]; ++j)
                out[k * S + mdp.next_state[static_cast<std::size_t>(j)]] =
                    mdp.probability[static_cast<std::size_t>(j)];
            return p;
          },
          "P(s'|s, a) as a dense (S, A, S) array (a copy).")
      .def_property_readonly(
          "initial", [](const tab::SparseMdp& mdp) { return mdp.initial; }, "ρ0 (S,).");

  m.def(
      "soft_value_iteration",
      [](const tab::SparseMdp& mdp, double alpha, double beta, py::handle bonus, double tolerance,
         std::int64_t max_iterations) {
        const tab::QTable b = bonus_of(mdp, bonus);
        const tab::SoftParams p{alpha, beta};
        std::atomic<bool> stop{false};
        const tab::IterationResult r = run_interruptible(stop, [&] {
          return tab::soft_value_iteration(mdp, b, p,
                                           iteration_options(tolerance, max_iterations, &stop));
        });
        py::dict d = solution(r.q, b, p);
        d["trace"] = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
            r.steps.data(), static_cast<Eigen::Index>(r.steps.size())));
        d["iterations"] = r.iterations;
        d["converged"] = r.converged;
        return d;
      },
      py::arg("mdp"), py::arg("alpha"), py::arg("beta") = 0.0, py::arg("bonus") = py::none(),
      py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 1000000,
      "Soft value iteration Q ← r + βI + γ P V, V = α log Σ exp(Q/α) (α = 0: the hard max) to "
      "the tolerance of the a-posteriori bound; returns Q, V, pi, trace (‖Q_k − Q_{k−1}‖∞), "
      "iterations and converged. The GIL is released; Ctrl-C stops it between sweeps.");
  m.def(
      "soft_policy_iteration",
      [](const tab::SparseMdp& mdp, double alpha, double beta, py::handle bonus, double tolerance,
         std::int64_t max_iterations) {
        const tab::QTable b = bonus_of(mdp, bonus);
        const tab::SoftParams p{alpha, beta};
        std::atomic<bool> stop{false};
        const tab::PolicyIterationResult r = run_interruptible(stop, [&] {
          return tab::soft_policy_iteration(mdp, b, p,
                                            iteration_options(tolerance, max_iterations, &stop));
        });
        py::dict d = solution(r.q, b, p);
        d["pi"] = r.policy;
        std::vector<double> trace;
        for (std::size_t k = 1; k < r.q_history.size(); ++k)
          trace.push_back(tab::sup_distance(r.q_history[k], r.q_history[k - 1]));
        d["trace"] = trace;
        d["iterations"] = r.iterations;
        d["converged"] = r.converged;
        return d;
      },
      py::arg("mdp"), py::arg("alpha"), py::arg("beta") = 0.0, py::arg("bonus") = py::none(),
      py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 1000,
      "Soft policy iteration (exact evaluation, soft improvement); returns Q, V, pi, trace "
      "(‖Q^{π_k} − Q^{π_{k−1}}‖∞), iterations and converged.");
  m.def(
      "check_theorem",
      [](const tab::SparseMdp& mdp, double alpha, double beta, std::int64_t bonus_samples,
         double prior, int pairs, std::uint64_t seed) {
        if (!(alpha > 0.0) || !std::isfinite(alpha))
          throw UsageError("alpha: must be > 0 and finite, got " + core::format_double(alpha));
        if (!(beta >= 0.0) || !std::isfinite(beta))
          throw UsageError("beta: must be >= 0 and finite, got " + core::format_double(beta));
        tab::CheckOptions o;
        o.params = {alpha, beta};
        o.bonus_samples = bonus_samples;
        o.prior = prior;
        o.pairs = pairs;
        o.seed = seed;
        std::atomic<bool> stop{false};
        const tab::CheckReport rep =
            run_interruptible(stop, [&] { return tab::run_theory_checks(mdp, o); });
        py::list rows;
        for (const tab::CheckRow& r : rep.rows) {
          py::dict d;
          d["check"] = r.check;
          d["quantity"] = r.quantity;
          d["measured"] = r.measured;
          d["bound"] = r.bound;
          d["pass"] = r.pass;
          d["note"] = r.note;
          rows.append(d);
        }
        return rows;
      },
      py::arg("mdp"), py::arg("alpha") = 0.1, py::arg("beta") = 0.5, py::arg("bonus_samples") = 10,
      py::arg("prior") = 1.0, py::arg("pairs") = 50, py::arg("seed") = 0,
      "The six Theorem 3.1 checks of `maxinfo tabular check` (the same rows as its checks.csv): "
      "a list of {check, quantity, measured, bound, pass, note}.");

  m.def(
      "list_environments",
      [] {
        py::list l;
        for (const tab::EnvInfo& e : tab::list_environments()) {
          py::dict d;
          d["name"] = e.name;
          d["description"] = e.description;
          py::dict params;
          for (const auto& [k, v] : e.params) params[py::str(k)] = v;
          d["params"] = params;
          l.append(d);
        }
        return l;
      },
      "Every built-in environment with its parameters.");
  m.def(
      "make_environment",
      [](const std::string& name, std::int64_t size, std::int64_t actions, std::int64_t branching,
         double fail_prob, double slip, std::uint64_t mapping_seed, bool randomize_actions,
         std::uint64_t seed, std::int64_t horizon, double gamma) {
        tab::EnvParams p;
        p.name = name;
        p.size = size;
        p.actions = actions;
        p.branching = branching;
        p.fail_prob = fail_prob;
        p.slip = slip;
        p.mapping_seed = mapping_seed;
        p.randomize_actions = randomize_actions;
        p.seed = seed;
        p.horizon = horizon;
        p.gamma = gamma;
        const tab::Environment env = tab::make_environment(p);
        py::dict d;
        d["name"] = env.name;
        d["description"] = env.description;
        d["mdp"] = env.mdp;
        d["horizon"] = env.horizon;
        d["optimal_return"] = env.optimal_return;
        return d;
      },
      py::arg("name"), py::kw_only(), py::arg("size") = 0, py::arg("actions") = 0,
      py::arg("branching") = 0, py::arg("fail_prob") = -1.0, py::arg("slip") = -1.0,
      py::arg("mapping_seed") = 42, py::arg("randomize_actions") = true, py::arg("seed") = 0,
      py::arg("horizon") = 0, py::arg("gamma") = 0.99,
      "A built-in environment (0 or a negative probability = the env's default): its MDP, "
      "horizon, optimal return per episode and description.");
  m.def(
      "list_agents",
      [] {
        py::list l;
        for (const tab::AgentInfo& a : tab::list_agents()) {
          py::dict d;
          d["name"] = a.name;
          d["description"] = a.description;
          d["params"] = from_yaml(core::defaults_of(a.options));
          l.append(d);
        }
        return l;
      },
      "Every tabular agent with its parameters and defaults (~ = the described schedule).");
  m.def(
      "run_agent",
      [](const std::string& env_name, const std::string& agent, std::int64_t episodes,
         std::uint64_t seed, std::uint64_t replicate, std::uint64_t agent_index, py::dict env,
         py::dict options) {
        if (episodes < 1) throw UsageError("episodes: expected an integer >= 1");
        const tab::Environment e = tab::make_environment(run_env_params(env_name, env));
        const tab::AgentSpec spec = run_agent_spec(agent, options);
        std::atomic<bool> stop{false};
        // tabular::run_cell: the cell `maxinfo tabular run` (run_experiment) runs for
        // (replicate, agent index), its streams included.
        const tab::EpisodeLog log = run_interruptible(
            stop, [&] { return tab::run_cell(e, spec, episodes, seed, replicate, agent_index); });
        py::dict d;
        d["returns"] = log.returns;
        d["regrets"] = log.regrets;
        d["states_visited"] = log.states_visited;
        d["information_weight"] = log.information_weight;
        d["bad"] = std::vector<int>(log.bad.begin(), log.bad.end());
        return d;
      },
      py::arg("env"), py::arg("agent"), py::arg("episodes"), py::kw_only(), py::arg("seed") = 0,
      py::arg("replicate") = 0, py::arg("agent_index") = 0, py::arg("env_params") = py::dict(),
      py::arg("options") = py::dict(),
      "Runs one agent on a built-in environment for `episodes` episodes with `maxinfo tabular "
      "run`'s streams of (replicate, agent_index) under the master seed; returns per-episode "
      "returns, regrets, states_visited, information_weight and bad (as lists).");
}

}  // namespace maxinfo::python
