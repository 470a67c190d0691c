#include "maxinfo/bandits/runner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "maxinfo/bandits/domain.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/statistics.hpp"

namespace maxinfo::bandits {

std::uint64_t label_id(const std::string& label) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : label) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

const core::OptionSchema<BanditSettings>& bandit_options() {
  static const core::OptionSchema<BanditSettings> schema = [] {
    using S = BanditSettings;
    core::OptionSchema<S> s;
    s.option({.key = "experiment",
              .accepts = "bandit",
              .default_yaml = "bandit",
              .doc = "which experiment the config is for (read by compare; `maxinfo bandit` "
                     "refuses another value)"},
             [](const core::OptionsReader& r, const std::string& k, S&) {
               if (const std::string e = r.text(k); e != "bandit") {
                 usage_fail("config key '" + r.dotted(k) + "' = '" + e +
                            "': this config is for `maxinfo " + e + "`, not `maxinfo bandit`");
               }
             })
        .seed("seed", &S::seed, "0",
              "master seed: every problem draw, noise sequence and policy stream derives from it")
        .integer("horizon", &S::horizon, "2000", "T, the steps of each run", 1, 1000000)
        .integer("replicates", &S::replicates, "20",
                 "independent problem draws; every policy sees the same draws and noise", 1, 100000)
        .integer("continuous.candidates", &S::continuous_candidates, "1000",
                 "continuous mode: the uniform points Boltzmann policies sample from per step", 2)
        .integer("continuous.evaluations", &S::continuous_evaluations, "300",
                 "continuous mode: DIRECT-L evaluations per step before the L-BFGS polish", 10,
                 std::numeric_limits<int>::max());
    return s;
  }();
  return schema;
}

std::vector<core::OptionDoc> bandit_config_keys() {
  std::vector<core::OptionDoc> keys = bandit_options().docs();
  for (const std::vector<core::OptionDoc>& part : {problem_keys(), model_keys()})
    keys.insert(keys.end(), part.begin(), part.end());
  keys.push_back(policies_key());
  return keys;
}

YAML::Node bandit_defaults() {
  YAML::Node d = core::defaults_of(bandit_config_keys(), core::NestedStyle::block);
  d["policy"] = policy_defaults()["policy"];
  return d;
}

BanditSettings parse_bandit_settings(const core::Config& cfg) {
  BanditSettings s = bandit_options().parse(cfg.root(), "");
  s.problem = parse_problem(cfg);
  s.model = parse_model(cfg, s.problem);
  s.policies = parse_policies(cfg, s.problem.kind(), s.problem.continuous());
  return s;
}

namespace {

RunTrace empty_trace(std::int64_t horizon, const BanditInstance& instance) {
  RunTrace tr;
  const auto n = static_cast<std::size_t>(horizon);
  tr.arm.resize(n);
  tr.observation.resize(n);
  tr.regret.resize(n);
  tr.simple_regret.resize(n);
  tr.explored.resize(n);
  tr.epsilon.resize(n);
  tr.tau.resize(n);
  tr.lambda.resize(n);
  tr.best_value = instance.best_value;
  return tr;
}

void record_info(RunTrace& tr, std::size_t i, const StepInfo& info) {
  tr.explored[i] = info.explored ? 1 : 0;
  tr.epsilon[i] = info.epsilon;
  tr.tau[i] = info.tau;
  tr.lambda[i] = info.lambda;
}

// A fixed arm set: the policy chooses an arm, the instance observes it with its common noise.
RunTrace run_on_arms(Policy& policy, ArmDomain& domain, const BanditInstance& instance,
                     std::int64_t T, core::Rng& rng) {
  RunTrace tr = empty_trace(T, instance);
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t t = 1; t <= T; ++t) {
    const Eigen::Index arm = policy.select(domain, t, T, rng);
    const double y = instance.observe(arm, t);
    domain.observe(arm, y);
    const auto i = static_cast<std::size_t>(t - 1);
    tr.arm[i] = arm;
    tr.observation[i] = y;
    tr.regret[i] = instance.best_value - instance.values[arm];
    tr.simple_regret[i] = instance.best_value - instance.values[domain.recommend()];
    record_info(tr, i, policy.step_info());
  }
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

// The box: the first point is uniform (no data: every criterion is flat), then the policy's;
// the recommendation is the observed point of largest posterior mean.
RunTrace run_on_box(Policy& policy, BoxDomain& domain, const BanditInstance& instance,
                    std::int64_t T, core::Rng& rng) {
  RunTrace tr = empty_trace(T, instance);
  const int d = instance.dim;
  tr.arm.assign(tr.arm.size(), -1);
  tr.point.resize(tr.arm.size() * static_cast<std::size_t>(d));
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t t = 1; t <= T; ++t) {
    const auto i = static_cast<std::size_t>(t - 1);
    Choice c = 0;
    if (domain.model().size() == 0) {
      c = domain.uniform(rng);
      StepInfo first;
      first.explored = true;
      record_info(tr, i, first);
    } else {
      c = policy.select(domain, t, T, rng);
      record_info(tr, i, policy.step_info());
    }
    const Eigen::VectorXd x = domain.chosen();
    const double f = instance.value_at(x);
    const double y = instance.observe_value(f, t);
    domain.observe(c, y);
    for (int j = 0; j < d; ++j) tr.point[i * static_cast<std::size_t>(d) + j] = x[j];
    tr.observation[i] = y;
    tr.regret[i] = instance.best_value - f;
    tr.simple_regret[i] = instance.best_value - instance.value_at(domain.recommend());
  }
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

}  // namespace

RunTrace run_policy(const BanditSettings& settings, const PolicySpec& spec,
                    const BanditInstance& instance, std::int64_t replicate) {
  using core::StreamPurpose;
  const auto rep = static_cast<std::uint64_t>(replicate);
  const std::uint64_t id = label_id(spec.label);
  core::Rng rng = core::make_rng(settings.seed, {core::stream_id(StreamPurpose::policy), rep, id});
  const std::uint64_t belief_seed =
      core::derive_seed(settings.seed, {core::stream_id(StreamPurpose::init), rep, id});
  const std::int64_t T = settings.horizon;
  std::unique_ptr<Policy> policy = make_policy(spec, instance);
  if (!instance.function.empty()) {
    BoxOptions box;
    box.dim = instance.dim;
    box.candidates = settings.continuous_candidates;
    box.global_evaluations = settings.continuous_evaluations;
    BoxDomain domain(box, settings.model, belief_seed, T);
    return run_on_box(*policy, domain, instance, T, rng);
  }
  ArmDomain domain(make_belief(instance, settings.model, belief_seed, T));
  return run_on_arms(*policy, domain, instance, T, rng);
}

BanditResults run_bandit(const BanditSettings& s, std::size_t threads,
                         const std::function<void(std::size_t, std::size_t)>& on_done) {
  const auto R = static_cast<std::size_t>(s.replicates);
  const std::size_t P = s.policies.size();
  std::vector<BanditInstance> instances(R);
  core::parallel_for(R, threads, [&](std::size_t r) {
    instances[r] = draw_instance(s.problem, s.seed, static_cast<std::int64_t>(r), s.horizon);
  });
  BanditResults res;
  res.horizon = s.horizon;
  res.dim = s.problem.dim;
  res.continuous = s.problem.continuous();
  for (const PolicySpec& p : s.policies) res.labels.push_back(p.label);
  res.traces.assign(P, std::vector<RunTrace>(R));
  std::atomic<std::size_t> done{0};
  // Replicate-major order keeps each instance hot in cache while its policies run.
  core::parallel_for(R * P, threads, [&](std::size_t task) {
    const std::size_t r = task / P, p = task % P;
    res.traces[p][r] = run_policy(s, s.policies[p], instances[r], static_cast<std::int64_t>(r));
    const std::size_t d = ++done;
    if (on_done) on_done(d, R * P);
  });
  return res;
}

std::vector<double> cumulative_regret(const RunTrace& trace) {
  std::vector<double> c(trace.regret.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = acc += trace.regret[i];
  return c;
}

MeanCurve mean_curve(const std::vector<RunTrace>& traces,
                     const std::function<std::vector<double>(const RunTrace&)>& series) {
  MeanCurve m;
  if (traces.empty()) return m;
  std::vector<std::vector<double>> all;
  for (const RunTrace& t : traces) all.push_back(series(t));
  const std::size_t n = all.front().size(), R = all.size();
  m.mean.assign(n, 0.0);
  m.se.assign(n, 0.0);
  std::vector<double> column(R);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t r = 0; r < R; ++r) column[r] = all[r][i];
    m.mean[i] = core::mean(column);
    m.se[i] = core::standard_error(column);
  }
  return m;
}

std::vector<PolicySummary> summarize(const BanditResults& results, std::uint64_t seed) {
  std::vector<PolicySummary> out;
  const std::int64_t T = results.horizon;
  std::vector<double> t(static_cast<std::size_t>(T));
  for (std::int64_t i = 0; i < T; ++i) t[static_cast<std::size_t>(i)] = static_cast<double>(i + 1);
  for (std::size_t p = 0; p < results.labels.size(); ++p) {
    const auto& traces = results.traces[p];
    PolicySummary s;
    s.label = results.labels[p];
    s.replicates = traces.size();
    std::vector<std::vector<double>> curves;
    std::vector<double> final_regret, simple, explored;
    double seconds = 0.0;
    for (const RunTrace& tr : traces) {
      curves.push_back(cumulative_regret(tr));
      final_regret.push_back(curves.back().back());
      simple.push_back(tr.simple_regret.back());
      double e = 0;
      for (auto x : tr.explored) e += x;
      explored.push_back(e / static_cast<double>(tr.explored.size()));
      seconds += tr.seconds;
    }
    const core::MeanInterval fr = core::mean_interval(final_regret);
    s.final_regret_mean = fr.mean;
    s.final_regret_se = fr.se;
    s.final_regret_lower = fr.lower;
    s.final_regret_upper = fr.upper;
    s.simple_regret_mean = core::mean(simple);
    s.simple_regret_se = core::standard_error(simple);
    s.explored_fraction = core::mean(explored);
    s.microseconds_per_step = 1e6 * seconds / static_cast<double>(traces.size() * T);
    if (T >= 20) {
      try {
        const core::ExponentEstimate e = core::fit_exponent_over_replicates(
            t, curves, static_cast<double>(T) / 10.0, static_cast<double>(T),
            core::derive_seed(seed, {label_id(s.label)}));
        s.exponent = e.exponent;
        s.exponent_lower = e.lower;
        s.exponent_upper = e.upper;
      } catch (const Error&) {
        // zero regret on the whole window: no slope to fit
        s.exponent = s.exponent_lower = s.exponent_upper = std::nan("");
      }
    } else {
      s.exponent = s.exponent_lower = s.exponent_upper = std::nan("");
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace maxinfo::bandits
