// maxinfo.bandits: every registered policy stepped from Python, and whole experiments as arrays
// (docs/python.md).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>

#include "convert.hpp"
#include "maxinfo/bandits/runner.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/rng.hpp"

namespace maxinfo::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One policy with its belief over the caller's arms and its own random stream: the loop is
// select(t), then the caller's observation through observe(arm, y).
struct PolicyHandle {
  bandits::BanditSettings settings;
  bandits::BanditInstance instance;  // the arms (values unknown: zeros); the belief refers to it
  std::unique_ptr<bandits::ArmDomain> domain;
  std::unique_ptr<bandits::Policy> policy;
  core::Rng rng;
  std::string name;
};

std::unique_ptr<PolicyHandle> make_policy(const std::string& name, py::handle arms,
                                          std::int64_t horizon, std::uint64_t seed, double noise_sd,
                                          bool bernoulli, py::handle problem, py::handle model,
                                          const py::kwargs& options) {
  core::Config cfg(bandits::bandit_defaults());
  const bool independent = py::isinstance<py::int_>(arms);
  Eigen::MatrixXd X;
  if (independent) {
    const auto K = arms.cast<std::int64_t>();
    if (K < 1) throw UsageError("arms: expected a number of arms >= 1, got " + std::to_string(K));
    cfg.set(std::string("problem.name=") + (bernoulli ? "bernoulli-arms" : "gaussian-arms"));
    cfg.set("arms.count=" + std::to_string(K));
    X.resize(K, 0);
  } else {
    const Array a = arms.cast<Array>();
    if (a.ndim() != 2 && a.ndim() != 1)
      throw UsageError("arms: expected a number of arms or an array of shape (K, d)");
    const Eigen::Index K = a.shape(0), d = a.ndim() == 2 ? a.shape(1) : 1;
    if (K < 1 || d < 1) throw UsageError("arms: expected at least one arm with d >= 1");
    X = Eigen::Map<const RowMatrix>(a.data(), K, d);
    if (!X.allFinite()) throw UsageError("arms: every coordinate must be finite");
    if (bernoulli) throw UsageError("bernoulli: Bernoulli rewards need independent arms (an int)");
    cfg.set("problem.name=gp-sample");
    cfg.set("problem.dim=" + std::to_string(d));
  }
  cfg.set("problem.noise_sd=" + core::format_double(noise_sd));
  cfg.set("horizon=" + std::to_string(horizon));
  cfg.set("policies=[" + name + "]");
  if (!problem.is_none()) {
    YAML::Node n;
    n["problem"] = to_yaml(problem, "problem");
    cfg.merge_node(n, "make_policy's problem");
  }
  if (!model.is_none()) {
    YAML::Node n;
    n["model"] = to_yaml(model, "model");
    cfg.merge_node(n, "make_policy's model");
  }
  if (!options.empty()) {
    YAML::Node n;
    n["policy"][name] = to_yaml(options, "policy." + name);
    cfg.merge_node(n, "make_policy's options");
  }
  auto h = std::make_unique<PolicyHandle>();
  h->settings = bandits::parse_bandit_settings(cfg);
  h->name = name;
  bandits::BanditInstance& inst = h->instance;
  inst.kind = h->settings.problem.kind();
  inst.noise = h->settings.problem.noise();
  inst.noise_sd = noise_sd;
  inst.arms = std::move(X);
  inst.values = Eigen::VectorXd::Zero(inst.arms.rows());
  inst.best_arm = 0;
  inst.dim = static_cast<int>(inst.arms.cols());
  // The streams of `maxinfo bandit`'s replicate 0 for this policy under master seed `seed`.
  const std::uint64_t id = bandits::label_id(name);
  h->rng = core::make_rng(seed, {core::stream_id(core::StreamPurpose::policy), 0, id});
  const std::uint64_t belief_seed =
      core::derive_seed(seed, {core::stream_id(core::StreamPurpose::init), 0, id});
  h->domain = std::make_unique<bandits::ArmDomain>(
      bandits::make_belief(inst, h->settings.model, belief_seed, horizon));
  h->policy = bandits::make_policy(h->settings.policies.front(), inst);
  return h;
}

py::dict policy_info(const bandits::PolicyInfo& p) {
  py::dict d;
  d["name"] = p.name;
  d["rule"] = p.rule;
  d["citation"] = p.citation;
  d["kernel_problems"] = p.kernel_problems;
  d["independent_problems"] = p.independent_problems;
  d["continuous"] = p.continuous;
  py::dict params;
  for (const core::OptionDoc& q : p.params) {
    std::string def = q.default_yaml;
    if (def.rfind("!open ", 0) == 0) def = def.substr(6);
    params[py::str(q.key)] = from_yaml(YAML::Load(def));
  }
  d["params"] = params;
  return d;
}

template <class T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The columns of steps.csv, one entry per (policy, replicate, step) in the file's row order.
py::dict steps_columns(const bandits::BanditResults& res) {
  std::vector<std::string> policy;
  std::vector<std::int64_t> replicate, t, arm, explored;
  std::vector<double> observation, regret, cumulative, simple, epsilon, tau, lambda;
  std::vector<std::vector<double>> x(static_cast<std::size_t>(res.continuous ? res.dim : 0));
  for (std::size_t p = 0; p < res.labels.size(); ++p) {
    for (std::size_t r = 0; r < res.traces[p].size(); ++r) {
      const bandits::RunTrace& tr = res.traces[p][r];
      double cum = 0.0;
      for (std::size_t i = 0; i < tr.regret.size(); ++i) {
        cum += tr.regret[i];
        policy.push_back(res.labels[p]);
        replicate.push_back(static_cast<std::int64_t>(r));
        t.push_back(static_cast<std::int64_t>(i + 1));
        arm.push_back(tr.arm[i]);
        for (std::size_t j = 0; j < x.size(); ++j) x[j].push_back(tr.point[i * x.size() + j]);
        observation.push_back(tr.observation[i]);
        regret.push_back(tr.regret[i]);
        cumulative.push_back(cum);
        simple.push_back(tr.simple_regret[i]);
        explored.push_back(tr.explored[i]);
        epsilon.push_back(tr.epsilon[i]);
        tau.push_back(tr.tau[i]);
        lambda.push_back(tr.lambda[i]);
      }
    }
  }
  py::dict d;
  d["policy"] = py::module_::import("numpy").attr("array")(policy);
  d["replicate"] = to_array(replicate);
  d["t"] = to_array(t);
  d["arm"] = to_array(arm);
  for (std::size_t j = 0; j < x.size(); ++j)
    d[py::str("x" + std::to_string(j + 1))] = to_array(x[j]);
  d["observation"] = to_array(observation);
  d["regret"] = to_array(regret);
  d["cumulative_regret"] = to_array(cumulative);
  d["simple_regret"] = to_array(simple);
  d["explored"] = to_array(explored);
  d["epsilon"] = to_array(epsilon);
  d["tau"] = to_array(tau);
  d["lambda"] = to_array(lambda);
  return d;
}

}  // namespace

void bind_bandits(py::module_& m) {
  m.doc() = "GP and independent-arm bandit policies (ε-MaxInfo, Boltzmann-MaxInfo, GP-UCB, ...)";
  m.def(
      "list_policies",
      [] {
        py::list l;
        for (const bandits::PolicyInfo& p : bandits::policy_registry()) l.append(policy_info(p));
        return l;
      },
      "Every registered policy: name, rule, citation, where it applies and its parameters.");
  m.def(
      "default_config", [] { return from_yaml(bandits::bandit_defaults()); },
      "Every key `maxinfo bandit` accepts, with its default, as a dict.");

  py::class_<PolicyHandle>(m, "Policy",
                           "A policy with its belief over the arms; made by make_policy.")
      .def(
          "select",
          [](PolicyHandle& h, std::int64_t t) {
            if (t < 1) throw UsageError("t: expected a step >= 1, got " + std::to_string(t));
            return h.policy->select(*h.domain, t, h.settings.horizon, h.rng);
          },
          py::arg("t"), "The arm (an index into arms) to play at step t (1-based).")
      .def(
          "observe",
          [](PolicyHandle& h, Eigen::Index arm, double y) {
            if (arm < 0 || arm >= h.instance.num_arms())
              throw UsageError("arm: " + std::to_string(arm) + " is not in [0, " +
                               std::to_string(h.instance.num_arms()) + ")");
            if (!std::isfinite(y)) throw UsageError("y: the observation must be finite");
            h.domain->observe(arm, y);
          },
          py::arg("arm"), py::arg("y"), "Folds in the observation y of the arm just played.")
      .def(
          "recommend", [](const PolicyHandle& h) { return h.domain->recommend(); },
          "The arm of largest posterior mean (simple regret is measured there).")
      .def_property_readonly(
          "step_info",
          [](const PolicyHandle& h) {
            const bandits::StepInfo& s = h.policy->step_info();
            py::dict d;
            d["explored"] = s.explored;
            d["epsilon"] = s.epsilon;
            d["tau"] = s.tau;
            d["lambda"] = s.lambda;
            return d;
          },
          "What the last select() did: explored, and ε, τ, λ (NaN where the policy has none).")
      .def_property_readonly(
          "mean", [](const PolicyHandle& h) { return Eigen::VectorXd(h.domain->belief().mean()); },
          "The posterior mean of every arm (a copy).")
      .def_property_readonly(
          "variance",
          [](const PolicyHandle& h) { return Eigen::VectorXd(h.domain->belief().variance()); },
          "The latent posterior variance of every arm (a copy).")
      .def_property_readonly(
          "information_gain",
          [](const PolicyHandle& h) {
            return Eigen::VectorXd(h.domain->belief().information_gain());
          },
          "I(y_x; f | D) of one more observation of every arm, in nats (a copy).")
      .def(
          "_run_loop",
          [](PolicyHandle& h, const Array& values, const Array& noise, std::int64_t first_t) {
            // The loop a Python caller writes, in C++: the benchmarks' reference
            // (benchmarks/python). Step t plays a, observes values[a] + noise[t - first_t].
            std::vector<std::int64_t> arms(static_cast<std::size_t>(noise.size()));
            const double* f = values.data();
            const double* z = noise.data();
            for (py::ssize_t i = 0; i < noise.size(); ++i) {
              const Eigen::Index a =
                  h.policy->select(*h.domain, first_t + i, h.settings.horizon, h.rng);
              h.domain->observe(a, f[a] + z[i]);
              arms[static_cast<std::size_t>(i)] = a;
            }
            return arms;
          },
          py::arg("values"), py::arg("noise"), py::arg("first_t") = 1,
          "select(t) and observe(a, values[a] + noise[i]) for len(noise) steps from t = first_t, "
          "in C++ (a reference for benchmarks); returns the arms played.")
      .def_property_readonly(
          "num_arms", [](const PolicyHandle& h) { return h.instance.num_arms(); }, "K.")
      .def_property_readonly(
          "name", [](const PolicyHandle& h) { return h.name; }, "The registry name.")
      .def_property_readonly(
          "horizon", [](const PolicyHandle& h) { return h.settings.horizon; },
          "T, the run length the schedules use.");

  m.def("make_policy", &make_policy, py::arg("name"), py::arg("arms"), py::kw_only(),
        py::arg("horizon") = 1000, py::arg("seed") = 0, py::arg("noise_sd") = 0.1,
        py::arg("bernoulli") = false, py::arg("problem") = py::none(),
        py::arg("model") = py::none(),
        "A registered policy over `arms`: an array (K, d) of points (a GP belief; model keys as "
        "`maxinfo bandit`'s model.*) or a number of independent arms (Gaussian, or Bernoulli "
        "with bernoulli=True). Keyword options are the policy's parameters (policy.NAME.*); "
        "horizon is T for the schedules; seed gives `maxinfo bandit`'s replicate-0 streams. "
        "Unknown names and bad values raise ValueError with the CLI's message.");

  m.def(
      "run",
      [](py::handle config, std::size_t threads) {
        core::Config cfg(bandits::bandit_defaults());
        merge_config(cfg, config);
        const bandits::BanditSettings settings = bandits::parse_bandit_settings(cfg);
        std::atomic<bool> stop{false};
        const bandits::BanditResults res = run_interruptible(stop, [&] {
          return bandits::run_bandit(settings, threads, [&](std::size_t, std::size_t) {
            if (stop) throw Interrupted("maxinfo.bandits.run: interrupted");
          });
        });
        return steps_columns(res);
      },
      py::arg("config") = py::none(), py::arg("threads") = 0,
      "Runs a `maxinfo bandit` experiment (a config dict or YAML path; None = the built-in "
      "default) and returns steps.csv's columns as numpy arrays (results do not depend on "
      "threads). The GIL is released; Ctrl-C stops it between (policy, replicate) runs.");
}

}  // namespace maxinfo::python
