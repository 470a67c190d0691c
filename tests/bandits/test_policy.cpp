#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace {

using namespace maxinfo;
using namespace maxinfo::bandits;
using maxinfo::bandits::testing::bandit_config;
using maxinfo::bandits::testing::settings_with;
using maxinfo::bandits::testing::usage_message;
using ::testing::HasSubstr;

TEST(BanditFormulas, SrinivasBetaAndKlUcbIndex) {
  // β_t = 2 log(K t² π² / (6δ)): K = 500, t = 10, δ = 0.1.
  EXPECT_NEAR(srinivas_beta(500, 10, 0.1), 2 * std::log(500 * 100 * M_PI * M_PI / 0.6), 1e-12);
  for (double p : {0.0, 0.1, 0.5, 0.93}) {
    for (double n : {1.0, 10.0, 300.0}) {
      const double bound = std::log(1000.0);
      const double q = bernoulli_kl_ucb_index(p, n, bound);
      ASSERT_GE(q, p);
      ASSERT_LE(q, 1.0);
      // q solves n kl(p, q) = bound unless the bound is out of reach below q = 1.
      if (q < 1.0) {
        EXPECT_NEAR(n * bernoulli_kl(p, q), bound, 1e-6 * bound) << p << " " << n;
      }
      // Bisection reference.
      double lo = p, hi = 1.0;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (n * bernoulli_kl(p, mid) > bound ? hi : lo) = mid;
      }
      EXPECT_NEAR(q, lo, 1e-7) << p << " " << n;
    }
  }
}

TEST(BanditFormulas, ArgmaxBreaksTiesUniformly) {
  core::Rng rng = core::make_rng(1, {1});
  Eigen::VectorXd v(5);
  v << 1, 3, 2, 3, 3;
  int counts[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 30000; ++k) ++counts[argmax_random_tie(v, rng)];
  EXPECT_EQ(counts[0] + counts[2], 0);
  for (int i : {1, 3, 4}) EXPECT_NEAR(counts[i] / 30000.0, 1.0 / 3, 0.015);
}

// A policy over a fixed independent-arm belief with chosen counts and sums.
struct Fixture {
  BanditSettings settings;
  BanditInstance instance;
  std::unique_ptr<Policy> policy;
  std::unique_ptr<ArmDomain> domain;
  Fixture(const std::string& name, const std::vector<std::string>& extra, std::vector<int> pulls) {
    std::vector<std::string> sets = {"problem.name=gaussian-arms", "problem.means=[0.1, 0.5, 0.2]",
                                     "problem.noise_sd=0.2", "policies=[" + name + "]"};
    sets.insert(sets.end(), extra.begin(), extra.end());
    settings = settings_with(sets);
    instance = draw_instance(settings.problem, 0, 0, 100);
    auto belief = make_belief(instance, settings.model, 0, 100);
    for (std::size_t a = 0; a < pulls.size(); ++a)
      for (int k = 0; k < pulls[a]; ++k)
        belief->observe(static_cast<Eigen::Index>(a), instance.values[a]);
    domain = std::make_unique<ArmDomain>(std::move(belief));
    policy = make_policy(settings.policies[0], instance);
  }
  Choice select(std::int64_t t, std::int64_t horizon, core::Rng& rng) {
    return policy->select(*domain, t, horizon, rng);
  }
};

TEST(BanditPolicies, EpsMaxInfoExploresAtTheMostInformativeArm) {
  // ε = 1: always the arm with the largest gain (the least observed); ε = 0: always greedy.
  Fixture explore("eps-maxinfo", {"policy.eps-maxinfo.epsilon=1.0"}, {5, 9, 1});
  Fixture exploit("eps-maxinfo", {"policy.eps-maxinfo.epsilon=0.0"}, {5, 9, 1});
  core::Rng rng = core::make_rng(2, {1});
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(explore.select(k + 1, 100, rng), 2);
    EXPECT_TRUE(explore.policy->step_info().explored);
    EXPECT_EQ(exploit.select(k + 1, 100, rng), 1);
    EXPECT_DOUBLE_EQ(exploit.policy->step_info().epsilon, 0.0);
  }
}

TEST(BanditPolicies, BoltzmannMaxInfoSamplesExpMuOverTauPlusGain) {
  // Paper eq. 7 (λ = τ): π ∝ exp(μ/τ + I). Empirical frequencies against the closed form, and the
  // same tolerance rejects plain Boltzmann's exp(μ/τ) (the information term matters here).
  const double tau = 0.1;
  Fixture f("boltzmann-maxinfo", {"policy.boltzmann-maxinfo.tau=0.1"}, {20, 20, 1});
  const ArmBelief& b = f.domain->belief();
  Eigen::VectorXd with_gain = (b.mean() / tau + b.information_gain()).array().exp();
  Eigen::VectorXd without = (b.mean() / tau).array().exp();
  with_gain /= with_gain.sum();
  without /= without.sum();
  core::Rng rng = core::make_rng(3, {1});
  const int N = 40000;
  Eigen::VectorXd freq = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < N; ++k) freq[f.select(5, 100, rng)] += 1.0 / N;
  auto max_z = [&](const Eigen::VectorXd& p) {
    double z = 0;
    for (int i = 0; i < 3; ++i)
      z = std::max(z, std::abs(freq[i] - p[i]) / std::sqrt(p[i] * (1 - p[i]) / N + 1e-12));
    return z;
  };
  EXPECT_LT(max_z(with_gain), 4.0);
  EXPECT_GT(max_z(without), 8.0);
  EXPECT_DOUBLE_EQ(f.policy->step_info().lambda, tau);
}

TEST(BanditPolicies, AutoTunedTemperatureReachesTheEntropyTarget) {
  // τ by dual descent toward H̄ = log(K)·0.5 on a fixed belief: the policy entropy settles there.
  Fixture f("boltzmann",
            {"policy.boltzmann.tau=auto", "policy.boltzmann.entropy_target=0.5",
             "policy.boltzmann.tau_tuner={initial: 1.0, learning_rate: 0.05}"},
            {20, 20, 20});
  core::Rng rng = core::make_rng(4, {1});
  for (int k = 0; k < 3000; ++k) f.select(k + 1, 3000, rng);
  const double tau = f.policy->step_info().tau;
  Eigen::VectorXd p = (f.domain->belief().mean() / tau).array().exp();
  p /= p.sum();
  const double H = -(p.array() * p.array().log()).sum();
  EXPECT_NEAR(H, 0.5 * std::log(3.0), 0.05);
}

TEST(BanditPolicies, IndexPoliciesPullEveryArmFirstThenUseTheirIndex) {
  Fixture ucb("ucb1", {}, {0, 0, 0});
  core::Rng rng = core::make_rng(5, {1});
  for (Eigen::Index a = 0; a < 3; ++a) {
    EXPECT_EQ(ucb.select(a + 1, 100, rng), a);
    ucb.domain->observe(a, ucb.instance.values[a]);
  }
  // After pulls {50, 50, 1}: arm 2's bonus sqrt(2 ln t / 1) dominates its lower mean.
  Fixture late("ucb1", {}, {50, 50, 1});
  EXPECT_EQ(late.select(101, 200, rng), 2);
  Fixture kl("kl-ucb", {}, {50, 50, 50});
  EXPECT_EQ(kl.select(151, 200, rng), 1);
}

TEST(BanditPolicies, RegistryErrorsListWhatIsValid) {
  // an unknown name or parameter: core::Registry's one wording, the closest name suggested
  EXPECT_THAT(usage_message({"policies=[gp-ucb, nope]"}),
              HasSubstr("config key 'policies[1]': unknown policy 'nope'; known: greedy, "
                        "eps-greedy, eps-maxinfo, boltzmann, boltzmann-maxinfo, gp-ucb"));
  EXPECT_THAT(usage_message({"policies=[eps-maxinf]"}),
              HasSubstr("config key 'policies[0]': unknown policy 'eps-maxinf'; did you mean "
                        "'eps-maxinfo'? known: greedy, eps-greedy"));
  EXPECT_EQ(usage_message({"policies=[{name: eps-maxinfo, alfa: 1}]"}),
            "config key 'policies[0].alfa': unknown eps-maxinfo parameter 'alfa'; known: name, "
            "label, epsilon");
  EXPECT_EQ(usage_message({"policies=[{name: eps-maxinfo, epsilom: 0.1}]"}),
            "config key 'policies[0].epsilom': unknown eps-maxinfo parameter 'epsilom'; did you "
            "mean 'epsilon'? known: name, label, epsilon");
  EXPECT_THAT(usage_message({"policies=[ucb1]"}),
              HasSubstr("config key 'policies[0]': policy 'ucb1' does not apply to kernel "
                        "problems (it needs independent arms); the policies for this problem: "
                        "greedy, eps-greedy, eps-maxinfo, boltzmann, boltzmann-maxinfo, gp-ucb, "
                        "gp-ts, max-variance, ids"));
  EXPECT_THAT(usage_message({"problem.name=gaussian-arms", "policies=[gp-ts]"}),
              HasSubstr("does not apply to independent arms"));
  EXPECT_THAT(usage_message({"problem.name=branin", "arms.type=continuous", "policies=[ids]"}),
              HasSubstr("policy 'ids' has no continuous mode (it needs a fixed arm set); the "
                        "policies for this problem: greedy, eps-greedy, eps-maxinfo, boltzmann, "
                        "boltzmann-maxinfo, gp-ucb, gp-ts, max-variance"));
  EXPECT_THAT(usage_message({"policies=[]"}),
              HasSubstr("config key 'policies': expected 'default' or a non-empty list of policy "
                        "names, got"));
  EXPECT_THAT(usage_message({"policies=[greedy, greedy]"}), HasSubstr("appears twice"));
  EXPECT_THAT(usage_message({"policy.eps-greedy.epsilon=1.5", "policies=[eps-greedy]"}),
              HasSubstr("config key 'policy.eps-greedy.epsilon': schedule 'constant' (value = "
                        "1.5) reaches 1.5; an exploration probability must lie in [0, 1]"));
  EXPECT_THAT(usage_message({"policy.eps-maxinfo.epsilon.alpha=-1"}),
              HasSubstr("policy.eps-maxinfo.epsilon"));
  EXPECT_THAT(usage_message({"policy.gp-ucb.delta=2"}),
              HasSubstr("config key 'policy.gp-ucb.delta': expected a number in (0, 1), got '2'"));
  EXPECT_THAT(usage_message({"policy.boltzmann.tau=sometimes"}), HasSubstr("policy.boltzmann.tau"));
  // The box has no fixed arm set: rules that need one, and auto-tuned temperatures, are refused.
  const std::vector<std::string> box = {"problem.name=branin", "arms.type=continuous"};
  auto on_box = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), box.begin(), box.end());
    return usage_message(extra);
  };
  EXPECT_THAT(on_box({"policies=[ids]"}),
              HasSubstr("policy 'ids' has no continuous mode (it needs a fixed arm set)"));
  EXPECT_THAT(on_box({"policies=[boltzmann]", "policy.boltzmann.tau=auto"}),
              HasSubstr("config key 'policy.boltzmann.tau' = auto: auto-tuned temperatures need "
                        "a fixed arm set"));
  EXPECT_THAT(on_box({"policies=[boltzmann-maxinfo]", "policy.boltzmann-maxinfo.lambda=auto"}),
              HasSubstr("'policy.boltzmann-maxinfo.lambda' = auto"));
  EXPECT_NO_THROW(settings_with({"problem.name=branin", "arms.type=continuous",
                                 "policies=[boltzmann-maxinfo, gp-ucb, max-variance]"}));
  // A schedule parameter is edited inside the open default.
  const BanditSettings s = settings_with({"policy.eps-maxinfo.epsilon.alpha=0.25"});
  EXPECT_DOUBLE_EQ(s.policies[0].params["epsilon"]["alpha"].as<double>(), 0.25);
  EXPECT_EQ(s.policies[0].params["epsilon"]["type"].as<std::string>(), "power");
}

// A duplicate or incomplete registration is the program's mistake: core::Registry's Error (exit 1),
// never a UsageError (exit 2), and the registry is unchanged.
TEST(BanditPolicies, ADuplicateOrIncompleteRegistrationIsAnError) {
  const std::size_t before = policy_entries().size();
  const auto program_error = [](PolicyEntry entry) {
    try {
      register_policy(std::move(entry));
    } catch (const UsageError& e) {
      return std::string("a UsageError: ") + e.what();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  ASSERT_NE(find_policy("greedy"), nullptr);
  EXPECT_EQ(program_error(*find_policy("greedy")),
            "registering a policy: a policy named 'greedy' is already registered");
  PolicyEntry no_make = *find_policy("gp-ucb");
  no_make.info.name = "gp-ucb-without-make";
  no_make.make = nullptr;
  EXPECT_EQ(program_error(no_make),
            "registering a policy: 'gp-ucb-without-make' needs a parse and a make function");
  PolicyEntry unnamed = *find_policy("gp-ucb");
  unnamed.info.name = "";
  EXPECT_EQ(program_error(unnamed), "registering a policy: the entry has no name");
  EXPECT_EQ(policy_entries().size(), before);
  EXPECT_EQ(find_policy("gp-ucb-without-make"), nullptr);
}

}  // namespace

namespace {

TEST(BanditPolicies, LazyKlUcbPicksTheExactArgmaxEveryStep) {
  // The incremental caps must never skip the true argmax of the exact KL-UCB indices.
  const BanditSettings s = settings_with({"problem.name=bernoulli-arms",
                                          "problem.means=[0.9, 0.85, 0.8, 0.5, 0.2, 0.05]",
                                          "policies=[kl-ucb]", "horizon=3000"});
  const BanditInstance inst = draw_instance(s.problem, 3, 0, 3000);
  auto policy = make_policy(s.policies[0], inst);
  ArmDomain domain(make_belief(inst, s.model, 0, 3000));
  const auto& arms = static_cast<const IndependentBelief&>(domain.belief());
  core::Rng rng = core::make_rng(1, {1});
  int checked = 0;
  for (std::int64_t t = 1; t <= 3000; ++t) {
    const Eigen::Index a = policy->select(domain, t, 3000, rng);
    bool all_pulled = true;
    for (auto c : arms.counts()) all_pulled = all_pulled && c > 0;
    if (all_pulled) {
      double best = -1;
      Eigen::Index best_arm = -1;
      for (Eigen::Index i = 0; i < 6; ++i) {
        const double n = static_cast<double>(arms.counts()[static_cast<std::size_t>(i)]);
        const double q = bernoulli_kl_ucb_index(arms.sums()[i] / n, n, std::log(double(t)));
        if (q > best) {
          best = q;
          best_arm = i;
        }
      }
      if (a != best_arm) {
        const auto idx = [&](Eigen::Index i) {
          const double n = static_cast<double>(arms.counts()[static_cast<std::size_t>(i)]);
          return bernoulli_kl_ucb_index(arms.sums()[i] / n, n, std::log(double(t)));
        };
        ASSERT_NEAR(idx(a), idx(best_arm), 1e-9) << "t = " << t;  // only a numerical tie may differ
      }
      ++checked;
    }
    domain.observe(a, inst.observe(a, t));
  }
  EXPECT_GT(checked, 2990);
}

}  // namespace

namespace {

// The incremental KL-UCB argmax against cold solves over long random update sequences: the arm
// played is half the time KlUcbArgmax's choice (kl-ucb's own trajectory) and half a uniform arm
// (so stale brackets, warm starts from far-off points and every arm's state get exercised);
// arms include p = 0 and p = 1 (index 1: saturated). After every select, the chosen arm must be
// the cold argmax (first arm on ties; only a numerical tie within 1e-9 may differ), every arm's
// warm-started index() must equal the cold bernoulli_kl_ucb_index within 1e-9, and the best mean
// must be the first argmax of sums / counts. One run has a bound that also shrinks at times
// (brackets reset), one the c log log t term. On kl-ucb's own trajectory the warm starts must keep
// the cost near one kl evaluation per step (cold solves would take about K × 4).
TEST(BanditFormulas, KlUcbArgmaxMatchesColdSolvesOverLongRandomUpdates) {
  struct Case {
    std::vector<double> means;
    double c;          // bound = log t + c log log t
    bool wobble;       // bound · (1 + 0.3 sin(t / 50)): not monotone
    double own_share;  // fraction of steps that play KlUcbArgmax's choice
    double max_evals;  // kl evaluations per select allowed
  };
  std::vector<double> many(40);
  core::Rng means_rng = core::make_rng(31, {1});
  for (double& v : many) v = core::uniform01(means_rng);
  const std::vector<Case> cases = {
      {{0.0, 0.02, 0.3, 0.5, 0.7, 0.97, 1.0}, 0.0, false, 0.5, 1e9},
      {many, 0.5, false, 0.5, 1e9},
      {{0.1, 0.5, 0.52, 0.9, 0.9}, 0.0, true, 0.5, 1e9},
      {{0.9, 0.85, 0.8, 0.5, 0.2, 0.05, 0.6, 0.7, 0.88}, 0.0, false, 1.0, 2.0},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Case& cs = cases[c];
    const auto K = static_cast<Eigen::Index>(cs.means.size());
    core::Rng rng = core::make_rng(32, {c});
    std::vector<std::int64_t> counts(static_cast<std::size_t>(K), 0);
    Eigen::VectorXd sums = Eigen::VectorXd::Zero(K);
    const auto pull = [&](Eigen::Index a) {
      ++counts[static_cast<std::size_t>(a)];
      sums[a] += core::uniform01(rng) < cs.means[static_cast<std::size_t>(a)] ? 1.0 : 0.0;
    };
    for (Eigen::Index a = 0; a < K; ++a) pull(a);
    KlUcbArgmax km;
    const int steps = K > 20 ? 4000 : 15000;
    int mismatches = 0, index_errors = 0, ties = 0;
    std::int64_t select_evaluations = 0;
    for (int step = 1; step <= steps; ++step) {
      const double t = static_cast<double>(K + step);
      const double lt = std::log(t);
      double bound = lt + (cs.c > 0 && lt > 1 ? cs.c * std::log(lt) : 0.0);
      if (cs.wobble) bound *= 1 + 0.3 * std::sin(t / 50);
      const std::int64_t before = km.kl_evaluations();  // (index() below evaluates too)
      const Eigen::Index a = km.select(counts, sums, bound);
      select_evaluations += km.kl_evaluations() - before;
      Eigen::Index best = 0, best_mean = 0;
      std::vector<double> cold(static_cast<std::size_t>(K));
      for (Eigen::Index i = 0; i < K; ++i) {
        const double n = static_cast<double>(counts[static_cast<std::size_t>(i)]);
        cold[static_cast<std::size_t>(i)] = bernoulli_kl_ucb_index(sums[i] / n, n, bound);
        if (cold[static_cast<std::size_t>(i)] > cold[static_cast<std::size_t>(best)]) best = i;
        const double best_n = static_cast<double>(counts[static_cast<std::size_t>(best_mean)]);
        if (sums[i] / n > sums[best_mean] / best_n) best_mean = i;
      }
      for (Eigen::Index i = 0; i < K; ++i)
        index_errors += std::abs(km.index(i) - cold[static_cast<std::size_t>(i)]) > 1e-9 ? 1 : 0;
      if (a != best) {
        ++ties;
        mismatches += std::abs(cold[static_cast<std::size_t>(a)] -
                               cold[static_cast<std::size_t>(best)]) > 1e-9
                          ? 1
                          : 0;
      }
      ASSERT_EQ(km.best_mean(), best_mean) << c << " " << step;
      pull(core::uniform01(rng) < cs.own_share
               ? a
               : static_cast<Eigen::Index>(core::uniform_index(rng, static_cast<std::size_t>(K))));
    }
    EXPECT_EQ(mismatches, 0) << c;
    EXPECT_EQ(index_errors, 0) << c;
    EXPECT_LT(ties, steps / 100) << c;
    const double evals = static_cast<double>(select_evaluations) / steps;
    EXPECT_LT(evals, cs.max_evals) << c;  // measured: 0.06, 1.08, 1.62 and 1.16
  }
}

TEST(BanditFormulas, IdsMixtureMinimisesTheInformationRatio) {
  // Against a fine grid over p for a few gap/gain pairs, including the interior optimum case.
  const double cases[][4] = {{0.0, 0.01, 1.0, 0.5},
                             {0.2, 0.05, 0.6, 0.4},
                             {0.5, 0.3, 0.1, 0.01},
                             {0.3, 0.2, 0.3, 0.2},
                             {0.05, 0.001, 0.9, 0.9}};
  for (const auto& c : cases) {
    const auto [p, ratio] = ids_mixture(c[0], c[1], c[2], c[3]);
    double grid = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 100000; ++k) {
      const double q = k / 100000.0;
      const double D = q * c[0] + (1 - q) * c[2], G = q * c[1] + (1 - q) * c[3];
      grid = std::min(grid, D * D / G);
    }
    EXPECT_NEAR(ratio, grid, 1e-7 * (1 + grid)) << c[0] << " " << c[1];
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
  }
  // A zero-gap arm with any information is chosen outright: the ratio is 0.
  EXPECT_DOUBLE_EQ(ids_mixture(0.0, 0.1, 0.5, 0.5).first, 1.0);
}

// ----------------------------------------------------- each policy's parameters, declared once

// The options a list of one policy parses to, on a problem it runs on.
template <class Options>
Options parsed_options(const std::string& name, std::vector<std::string> sets = {}) {
  const PolicyEntry* e = find_policy(name);
  EXPECT_NE(e, nullptr) << name;
  if (e != nullptr && !e->info.kernel_problems) sets.push_back("problem.name=gaussian-arms");
  sets.push_back("policies=[" + name + "]");
  const BanditSettings s = settings_with(sets);
  const Options* o = s.policies.at(0).options_as<Options>();
  EXPECT_NE(o, nullptr) << name;
  return o != nullptr ? *o : Options{};
}

void expect_same_schedule(const std::shared_ptr<const core::Schedule>& a,
                          const std::shared_ptr<const core::Schedule>& b, const std::string& what) {
  ASSERT_TRUE(a && b) << what;
  for (std::int64_t t : {1, 2, 10, 1000}) EXPECT_EQ(a->value(t, 2000), b->value(t, 2000)) << what;
}

// Parsing each policy's declared defaults gives its options struct's own initial values.
TEST(PolicyOptionSchemas, TheDeclaredDefaultsParseToTheOptionsInitialValues) {
  for (const char* name : {"eps-greedy", "eps-maxinfo"})
    expect_same_schedule(parsed_options<EpsilonOptions>(name).epsilon, EpsilonOptions{}.epsilon,
                         name);
  const BoltzmannOptions b = parsed_options<BoltzmannOptions>("boltzmann"), b0;
  expect_same_schedule(b.tau, b0.tau, "tau");
  expect_same_schedule(b.entropy_target, b0.entropy_target, "entropy_target");
  EXPECT_EQ(b.tau_tuner.initial, b0.tau_tuner.initial);
  EXPECT_EQ(b.tau_tuner.learning_rate, b0.tau_tuner.learning_rate);
  EXPECT_EQ(b.tau_tuner.optimizer, b0.tau_tuner.optimizer);
  const BoltzmannMaxInfoOptions m = parsed_options<BoltzmannMaxInfoOptions>("boltzmann-maxinfo"),
                                m0;
  expect_same_schedule(m.tau, m0.tau, "maxinfo tau");
  EXPECT_EQ(m.lambda_rule, m0.lambda_rule);
  EXPECT_EQ(m.lambda_tuner.learning_rate, m0.lambda_tuner.learning_rate);
  EXPECT_EQ(m.polyak, m0.polyak);
  for (const char* name : {"gp-ucb", "ids"}) {
    const ConfidenceOptions c = parsed_options<ConfidenceOptions>(name);
    EXPECT_TRUE(std::isnan(c.beta)) << name;
    EXPECT_EQ(c.delta, ConfidenceOptions{}.delta) << name;
  }
  EXPECT_TRUE(std::isnan(parsed_options<Ucb1Options>("ucb1").scale));
  EXPECT_EQ(parsed_options<KlUcbOptions>("kl-ucb").c, KlUcbOptions{}.c);
  EXPECT_TRUE(std::isnan(parsed_options<BoltzmannGumbelOptions>("boltzmann-gumbel").C));
  // and a value set is the value read
  EXPECT_EQ(parsed_options<ConfidenceOptions>("gp-ucb", {"policy.gp-ucb.beta=4"}).beta, 4.0);
  EXPECT_EQ(parsed_options<KlUcbOptions>("kl-ucb", {"policy.kl-ucb.c=3"}).c, 3.0);
}

// Every declared parameter is the config's `policy.NAME.KEY` and is read: a bad value of each
// is refused naming its full key.
TEST(PolicyOptionSchemas, EveryParameterIsAConfigKeyAndRefusesABadValue) {
  const YAML::Node defaults = policy_defaults()["policy"];
  for (const PolicyInfo& p : policy_registry()) {
    std::vector<std::string> declared, config;
    for (const core::OptionDoc& d : p.params) {
      declared.push_back(d.key);
      EXPECT_FALSE(d.accepts.empty()) << p.name << "." << d.key;
    }
    for (const auto& kv : defaults[p.name]) config.push_back(kv.first.Scalar());
    EXPECT_EQ(declared, config) << p.name;
    for (const core::OptionDoc& d : p.params) {
      // a map default (the tuners) is merged key by key: its first field gets the bad value
      const YAML::Node def = YAML::Load(d.default_yaml);
      const std::string field =
          def.IsMap() && def.Tag() != "!open" ? "." + def.begin()->first.Scalar() : "";
      std::vector<std::string> sets = {"policies=[" + p.name + "]",
                                       "policy." + p.name + "." + d.key + field + "=x"};
      if (!p.kernel_problems) sets.push_back("problem.name=gaussian-arms");
      EXPECT_THAT(usage_message(sets),
                  HasSubstr("config key 'policy." + p.name + "." + d.key + field + "'"))
          << p.name << "." << d.key;
    }
  }
}

}  // namespace
