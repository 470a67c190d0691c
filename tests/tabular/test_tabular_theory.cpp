// Theory checks of Theorem 3.1 (docs/theory.md §4) on random Garnet MDPs and the built-in
// environments. Every check is also run on a deliberately broken variant, which must fail it,
// so a check that cannot fail would be caught here. Plus the DeepSea exploration result.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/tabular/agents.hpp"
#include "maxinfo/tabular/checks.hpp"
#include "maxinfo/tabular/environments.hpp"
#include "maxinfo/tabular/experiment.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::tabular {
namespace {

struct Case {
  std::string label;
  SparseMdp mdp;
  QTable bonus;
};

// Random Garnets at several γ and sizes plus every built-in environment, each with a bonus.
std::vector<Case> cases() {
  std::vector<Case> out;
  int seed = 0;
  for (double gamma : {0.5, 0.9, 0.99})
    for (auto [S, A, B] : {std::tuple{5, 2, 2}, std::tuple{30, 4, 3}}) {
      EnvParams p;
      p.name = "garnet";
      p.size = S;
      p.actions = A;
      p.branching = B;
      p.gamma = gamma;
      p.seed = static_cast<std::uint64_t>(seed++);
      const Environment e = make_environment(p);
      out.push_back({e.description + " gamma=" + std::to_string(gamma), e.mdp,
                     sampled_posterior(e.mdp, 5, 1.0, 11).information_gain});
    }
  for (const EnvInfo& info : list_environments()) {
    EnvParams p;
    p.name = info.name;
    p.gamma = 0.9;
    if (info.name == "deepsea") p.size = 6;
    if (info.name == "gridworld") p.size = 4;
    const Environment e = make_environment(p);
    out.push_back({e.description, e.mdp, sampled_posterior(e.mdp, 5, 1.0, 12).information_gain});
  }
  out.push_back({"two-state", two_state_example(0.9),
                 sampled_posterior(two_state_example(0.9), 5, 1.0, 13).information_gain});
  return out;
}

constexpr SoftParams kParams{0.2, 0.5};

double vmax(const Case& c) {
  return std::max(1.0, (c.mdp.reward.cwiseAbs().maxCoeff() + kParams.beta * c.bonus.maxCoeff() +
                        kParams.alpha * std::log(c.mdp.num_actions)) /
                           (1.0 - c.mdp.gamma));
}

TEST(TheoryCheck1, SoftOperatorsAreMonotoneGammaContractionsAndBrokenOnesAreCaught) {
  for (const Case& c : cases()) {
    core::Rng rng = core::make_rng(1, {2});
    const Index S = c.mdp.num_states, A = c.mdp.num_actions;
    const double g = c.mdp.gamma, scale = vmax(c);
    const auto opt = measure_contraction(
        [&](const QTable& q) { return apply_soft_optimality(c.mdp, q, c.bonus, kParams); }, S, A,
        40, scale, rng);
    EXPECT_LE(opt.modulus, g + 1e-9) << c.label;
    EXPECT_GT(opt.modulus, 0.3 * g) << c.label;  // the measurement is not vacuous
    EXPECT_LE(opt.monotonicity_violation, 1e-9 * scale) << c.label;
    const Policy pi = Policy::Constant(S, A, 1.0 / A);
    const auto ev = measure_contraction(
        [&](const QTable& q) { return apply_soft_evaluation(c.mdp, q, pi, c.bonus, kParams); }, S,
        A, 40, scale, rng);
    EXPECT_LE(ev.modulus, g + 1e-9) << c.label;
    EXPECT_LE(ev.monotonicity_violation, 1e-9 * scale) << c.label;

    // broken 1: the backup uses γ' > γ
    const SparseMdp wrong = with_gamma(c.mdp, g + 0.5 * (1.0 - g));
    const auto b1 = measure_contraction(
        [&](const QTable& q) { return apply_soft_optimality(wrong, q, c.bonus, kParams); }, S, A,
        40, scale, rng);
    EXPECT_GT(b1.modulus, g + 1e-3) << c.label << ": a gamma' > gamma operator must fail the check";
    // broken 2: a policy that is not normalised (rows sum to 2)
    const Policy unnormalised = Policy::Constant(S, A, 2.0 / A);
    const auto b2 = measure_contraction(
        [&](const QTable& q) {
          return apply_soft_evaluation(c.mdp, q, unnormalised, c.bonus, kParams);
        },
        S, A, 40, scale, rng);
    EXPECT_GT(b2.modulus, g + 1e-3) << c.label << ": a non-normalised policy must fail the check";
    // broken 3: a sign error, V = −softmax(−Q), is still a contraction but not monotone... and
    // backing up −V(Q) is anti-monotone: the monotonicity check must see it
    const auto b3 = measure_contraction(
        [&](const QTable& q) {
          return bellman_backup(c.mdp, -soft_state_value(q, c.bonus, kParams));
        },
        S, A, 40, scale, rng);
    EXPECT_GT(b3.monotonicity_violation, 1e-6 * scale) << c.label;
  }
}

TEST(TheoryCheck2, IterativeEvaluationReachesTheExactFixedPoint) {
  for (const Case& c : cases()) {
    const Index S = c.mdp.num_states, A = c.mdp.num_actions;
    core::Rng rng = core::make_rng(2, {3});
    Policy pi(S, A);
    for (Eigen::Index i = 0; i < pi.size(); ++i) pi.data()[i] = 0.05 + core::uniform01(rng);
    for (Index s = 0; s < S; ++s) pi.row(s) /= pi.row(s).sum();
    IterationOptions o;
    o.tolerance = 1e-11 * vmax(c);
    const QTable exact = soft_policy_evaluation_exact(c.mdp, pi, c.bonus, kParams);
    const auto iter = soft_policy_evaluation_iterative(c.mdp, pi, c.bonus, kParams, o);
    EXPECT_TRUE(iter.converged) << c.label;
    EXPECT_LE(sup_distance(iter.q, exact), 1e-8 * vmax(c)) << c.label;
    EXPECT_LE(sup_distance(apply_soft_evaluation(c.mdp, exact, pi, c.bonus, kParams), exact),
              1e-9 * vmax(c));
    // broken: an exact solver that uses γ' ≠ γ disagrees with the iteration
    const QTable wrong =
        soft_policy_evaluation_exact(with_gamma(c.mdp, 0.5 * c.mdp.gamma), pi, c.bonus, kParams);
    EXPECT_GT(sup_distance(iter.q, wrong), 1e-3) << c.label;
  }
}

TEST(TheoryCheck3, SoftPolicyImprovementIsMonotoneAndAWrongSignIsNot) {
  for (const Case& c : cases()) {
    const auto pir = soft_policy_iteration(c.mdp, c.bonus, kParams);
    ASSERT_GE(pir.q_history.size(), 2u) << c.label;
    EXPECT_LE(improvement_violation(pir.q_history), 1e-9 * vmax(c)) << c.label;
    // broken: "improvement" toward exp(−Q/α), from the soft-optimal policy
    std::vector<QTable> broken{pir.q};
    Policy pi = pir.policy;
    QTable q = pir.q;
    for (int k = 0; k < 3; ++k) {
      pi = soft_improvement(-q, QTable(), kParams);
      q = soft_policy_evaluation_exact(c.mdp, pi, c.bonus, kParams);
      broken.push_back(q);
    }
    if (c.mdp.num_actions > 1) {
      EXPECT_GT(improvement_violation(broken), 1e-3) << c.label;
    }
  }
}

TEST(TheoryCheck4, SoftPolicyIterationReachesTStarsFixedPointGeometrically) {
  for (const Case& c : cases()) {
    const double g = c.mdp.gamma, scale = vmax(c);
    const auto pir = soft_policy_iteration(c.mdp, c.bonus, kParams);
    EXPECT_TRUE(pir.converged) << c.label;
    EXPECT_LE(sup_distance(apply_soft_optimality(c.mdp, pir.q, c.bonus, kParams), pir.q),
              1e-9 * scale)
        << c.label;
    // value iteration's error to Q* shrinks by at least γ every step
    auto errors = [&](const SparseMdp& m) {
      std::vector<double> e;
      QTable q = QTable::Zero(c.mdp.num_states, c.mdp.num_actions);
      for (int k = 0; k < 3000 && (e.empty() || e.back() > 1e-8 * scale); ++k) {
        e.push_back(sup_distance(q, pir.q));
        q = apply_soft_optimality(m, q, c.bonus, kParams);
      }
      return e;
    };
    const RateFit fit = fit_geometric_rate(errors(c.mdp), 1e-8 * scale);
    EXPECT_LE(fit.worst_ratio, g + 1e-6) << c.label;
    EXPECT_LE(fit.fitted_rate, g + 1e-6) << c.label;
    // broken: improvement at a temperature that is not the evaluation's converges elsewhere
    SoftParams wrong_t = kParams;
    Policy pi = Policy::Constant(c.mdp.num_states, c.mdp.num_actions, 1.0 / c.mdp.num_actions);
    QTable q;
    for (int k = 0; k < 200; ++k) {
      q = soft_policy_evaluation_exact(c.mdp, pi, c.bonus, kParams);
      wrong_t.alpha = 2.0 * kParams.alpha;
      pi = soft_improvement(q, c.bonus, wrong_t);
    }
    // (only where π* is not numerically deterministic: there every temperature gives one policy)
    if (c.mdp.num_actions > 1 && pir.policy.minCoeff() > 1e-9) {
      EXPECT_GT(sup_distance(q, pir.q), 1e-4) << c.label;
    }
    // broken: iterating T* with γ' > γ does not reach Q* (the error stalls)
    const std::vector<double> e_wrong = errors(with_gamma(c.mdp, g + 0.5 * (1.0 - g)));
    EXPECT_GT(e_wrong.back(), 1e-4) << c.label;
  }
}

TEST(TheoryCheck5, LimitsAndTheSandwichBound) {
  for (const Case& c : cases()) {
    const double g = c.mdp.gamma;
    const Index A = c.mdp.num_actions;
    IterationOptions o;
    o.tolerance = 1e-11 * vmax(c);
    const auto hard = soft_value_iteration(c.mdp, QTable(), {0.0, 0.0}, o);
    const Eigen::VectorXd v_star = soft_state_value(hard.q, QTable(), {0.0, 0.0});
    const auto soft = soft_value_iteration(c.mdp, c.bonus, kParams, o);
    const Eigen::VectorXd v_soft = soft_state_value(soft.q, c.bonus, kParams);
    const double width =
        (kParams.alpha * std::log(A) + kParams.beta * c.bonus.maxCoeff()) / (1 - g);
    const double tol = 1e-8 * vmax(c);
    EXPECT_LE((v_star - v_soft).maxCoeff(), tol) << c.label;
    EXPECT_LE((v_soft - v_star).maxCoeff() - width, tol) << c.label;
    // β = 0 drops the bonus: SAC's soft values
    EXPECT_LE(sup_distance(soft_value_iteration(c.mdp, c.bonus, {kParams.alpha, 0.0}, o).q,
                           soft_value_iteration(c.mdp, QTable(), {kParams.alpha, 0.0}, o).q),
              tol);
    // α → 0: the soft values approach the hard values with the bonus, within α log|A| / (1 − γ)
    const auto hb = soft_value_iteration(c.mdp, c.bonus, {0.0, kParams.beta}, o);
    const Eigen::VectorXd v_hb = soft_state_value(hb.q, c.bonus, {0.0, kParams.beta});
    double prev = 1e300;
    for (double a : {1.0, 0.1, 0.01, 1e-3, 1e-6}) {
      const auto r = soft_value_iteration(c.mdp, c.bonus, {a, kParams.beta}, o);
      const double gap =
          (soft_state_value(r.q, c.bonus, {a, kParams.beta}) - v_hb).cwiseAbs().maxCoeff();
      EXPECT_LE(gap, a * std::log(A) / (1 - g) + tol) << c.label << " alpha " << a;
      EXPECT_LE(gap, prev + tol) << c.label;
      prev = gap;
    }
    // broken: log-MEAN-exp instead of log-sum-exp falls below V* (fails the lower bound)
    if (A > 1) {
      QTable q = QTable::Zero(c.mdp.num_states, A);
      const SoftParams sac{kParams.alpha, 0.0};
      for (int k = 0; k < 3000; ++k)
        q = bellman_backup(
            c.mdp, (soft_state_value(q, QTable(), sac).array() - sac.alpha * std::log(A)).matrix());
      const Eigen::VectorXd v_broken =
          soft_state_value(q, QTable(), sac).array() - sac.alpha * std::log(A);
      EXPECT_GT((v_star - v_broken).maxCoeff(), tol) << c.label;
    }
  }
}

TEST(TheoryCheck6, MaxInfoPolicyConvergesToTheExtrinsicSoftOptimalOne) {
  for (const Case& c : cases()) {
    if (c.mdp.num_actions < 2) continue;
    const SoftParams p{0.2, 0.5};
    IterationOptions o;
    o.tolerance = 1e-9;
    const auto sac = soft_value_iteration(c.mdp, QTable(), {p.alpha, 0.0}, o);
    const Policy target = soft_improvement(sac.q, QTable(), {p.alpha, 0.0});
    std::vector<double> tv, tv_frozen;
    // broken: a bonus that does not vanish with the counts (fixed, random, on the reward scale)
    core::Rng rng = core::make_rng(9, {1});
    QTable frozen(c.mdp.num_states, c.mdp.num_actions);
    for (Eigen::Index i = 0; i < frozen.size(); ++i)
      frozen.data()[i] = 5.0 * (1.0 + c.mdp.reward.cwiseAbs().maxCoeff()) * core::uniform01(rng);
    for (std::int64_t n : {10, 100, 1000, 10000}) {
      const SampledPosterior post = sampled_posterior(c.mdp, n, 1.0, 5);
      const auto r = soft_value_iteration(post.mean_model, post.information_gain, p, o);
      tv.push_back(policy_tv_distance(soft_improvement(r.q, post.information_gain, p), target));
      const auto rf = soft_value_iteration(post.mean_model, frozen, p, o);
      tv_frozen.push_back(policy_tv_distance(soft_improvement(rf.q, frozen, p), target));
    }
    EXPECT_LE(tv.back(), 0.2 * tv.front() + 1e-6) << c.label;
    EXPECT_LE(tv.back(), 0.05) << c.label;
    // the non-vanishing bonus keeps the policy away from π*
    EXPECT_GT(tv_frozen.back(), 3.0 * tv.back()) << c.label;
  }
}

TEST(TheoryChecks, TheReportPassesOnEveryBuiltInEnvironment) {
  for (const Case& c : cases()) {
    CheckOptions o;
    o.params = kParams;
    o.pairs = 20;
    const CheckReport r = run_theory_checks(c.mdp, o);
    for (const CheckRow& row : r.rows)
      EXPECT_TRUE(row.pass) << c.label << ": " << row.check << " " << row.measured << " > "
                            << row.bound;
    EXPECT_TRUE(r.all_pass) << c.label;
  }
}

// Check 4's trace stops at what doubles and the reference Q_PI can resolve: α = 1e300 (Q near
// 1e301) once took all 1e7 steps and failed; riverswim at γ = 0.999 failed by 11 steps because
// Q_PI itself is off by ~1e-11. Both now pass, and the bound still catches a slower operator.
TEST(TheoryChecks, Check4StopsAtTheResolvableToleranceAtExtremeScales) {
  auto vi_row = [](const CheckReport& r) {
    for (const CheckRow& row : r.rows)
      if (row.check == "4 VI iterations to tol") return row;
    ADD_FAILURE() << "no check-4 iteration row";
    return CheckRow{};
  };
  EnvParams p;
  p.name = "riverswim";
  p.gamma = 0.9;
  const Environment river = make_environment(p);
  CheckOptions huge;
  huge.params = {1e300, 0.5};
  huge.pairs = 5;
  const CheckReport rh = run_theory_checks(river.mdp, huge);
  EXPECT_TRUE(vi_row(rh).pass) << vi_row(rh).measured << " > " << vi_row(rh).bound;
  EXPECT_LT(rh.vi_iterations, 1000);  // log(64 eps) / log 0.9 ≈ 303, not the 1e7 cap
  EXPECT_GT(rh.vi_tolerance, 1e280);
  EXPECT_TRUE(rh.all_pass);

  p.gamma = 0.999;
  const Environment slow = make_environment(p);
  CheckOptions o;
  o.pairs = 5;
  const CheckReport rs = run_theory_checks(slow.mdp, o);
  const CheckRow r4 = vi_row(rs);
  EXPECT_TRUE(r4.pass) << r4.measured << " > " << r4.bound;
  // tight: within 3 % of the measured count, so a rate of 0.9991 instead of 0.999 would fail
  EXPECT_LT(r4.bound, 1.03 * r4.measured);
  EXPECT_GE(rs.vi_tolerance, 1e-10);
  EXPECT_LT(rs.vi_tolerance, 1e-9);
}

// DeepSea N = 10 (bsuite): deep exploration finds the treasure in a few hundred episodes,
// dithering (ε-greedy Q-learning) needs ~2^N and does not within 2000.
TEST(DeepSeaExploration, MaxInfoAndPsrlSolveEpsGreedyDoesNot) {
  EnvParams p;
  p.name = "deepsea";
  p.size = 10;
  const Environment env = make_environment(p);
  const AgentContext c{env.mdp.num_states, env.mdp.num_actions, env.horizon, 2000, 0.99};
  const YAML::Node defaults = agent_defaults();
  for (std::uint64_t seed : {1, 2, 3}) {
    for (const char* name : {"maxinfo-soft", "psrl"}) {
      auto agent = make_agent(name, defaults[name], c);
      core::Rng er = core::make_rng(seed, {1}), ar = core::make_rng(seed, {2});
      const EpisodeLog log = run_episodes(env, *agent, 500, er, ar);
      const std::int64_t solved = first_solved_episode(log.bad);
      EXPECT_GT(solved, 0) << name << " seed " << seed;
      EXPECT_LE(solved, 300) << name << " seed " << seed;
      EXPECT_TRUE(deepsea_solved(log.bad, 10));
      double good_late = 0;  // and it keeps collecting the treasure afterwards
      for (std::size_t e = 400; e < 500; ++e) good_late += log.returns[e] > 0.5 ? 1 : 0;
      EXPECT_GE(good_late, 60) << name << " seed " << seed;
    }
    auto q = make_agent("q-learning", defaults["q-learning"], c);
    core::Rng er = core::make_rng(seed, {1}), ar = core::make_rng(seed, {2});
    const EpisodeLog log = run_episodes(env, *q, 2000, er, ar);
    EXPECT_EQ(first_solved_episode(log.bad), 0) << "q-learning seed " << seed;
    EXPECT_FALSE(deepsea_solved(log.bad, 10));
  }
}

}  // namespace
}  // namespace maxinfo::tabular
