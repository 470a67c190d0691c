#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/ziggurat.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "test_helpers.hpp"

namespace {

using namespace maxinfo;
using namespace maxinfo::bandits;
using maxinfo::bandits::testing::settings_with;

// Feeds the same observations (with repeats) to a belief and to an exact GaussianProcess.
struct Replay {
  std::vector<Eigen::Index> arms;
  std::vector<double> y;
};

Replay random_replay(const BanditInstance& inst, int n, std::uint64_t seed) {
  core::Rng rng = core::make_rng(seed, {1});
  Replay r;
  for (int j = 0; j < n; ++j) {
    // Half the pulls concentrate on 5 arms, as a converging policy's do.
    const auto a = static_cast<Eigen::Index>(j % 2 ? core::uniform_index(rng, 5)
                                                   : core::uniform_index(rng, inst.num_arms()));
    r.arms.push_back(a);
    r.y.push_back(inst.values[a] + inst.noise_sd * core::standard_normal(rng));
  }
  return r;
}

void expect_matches_exact_gp(ArmBelief& belief, const BanditInstance& inst,
                             const gp::Hyperparameters& hp, const Replay& r, double tol) {
  gp::GaussianProcess exact(hp);
  for (std::size_t j = 0; j < r.arms.size(); ++j) {
    belief.observe(r.arms[j], r.y[j]);
    exact.add(inst.arms.row(r.arms[j]).transpose(), r.y[j]);
  }
  const gp::Prediction p = exact.predict(inst.arms);
  EXPECT_LT((belief.mean() - p.mean).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT((belief.variance() - p.latent_variance).cwiseAbs().maxCoeff(), tol);
  for (Eigen::Index i = 0; i < inst.num_arms(); ++i) {
    EXPECT_NEAR(belief.information_gain()[i],
                0.5 * std::log1p(p.latent_variance[i] / hp.noise_variance), tol * 100);
  }
  EXPECT_EQ(belief.observations(), static_cast<std::int64_t>(r.arms.size()));
}

TEST(GpBeliefs, ArmSpaceAndDataFormsEqualTheExactPosterior) {
  const BanditSettings s = settings_with({"arms.count=120"});
  const BanditInstance inst = draw_instance(s.problem, 3, 0, 400);
  const Replay r = random_replay(inst, 400, 9);
  ArmSpaceGpBelief arm_space(inst.arms, s.model, 1, 400);
  expect_matches_exact_gp(arm_space, inst, s.model.gp, r, 1e-8);
  GpBelief data_form(inst.arms, s.model, 1, 400);
  expect_matches_exact_gp(data_form, inst, s.model.gp, r, 1e-8);
}

TEST(GpBeliefs, RefitRebuildsTheArmSpacePosteriorExactly) {
  BanditSettings s = settings_with(
      {"arms.count=80", "model.kernel=matern52", "model.lengthscale=0.5", "model.refit_every=50"});
  const BanditInstance inst = draw_instance(s.problem, 4, 0, 150);
  const Replay r = random_replay(inst, 150, 5);
  ArmSpaceGpBelief belief(inst.arms, s.model, 11, 150);
  for (std::size_t j = 0; j < r.arms.size(); ++j) belief.observe(r.arms[j], r.y[j]);
  // After the refit at n = 150 the posterior is the exact one under the fitted hyperparameters.
  const gp::Hyperparameters fitted = belief.hyperparameters();
  EXPECT_NE(fitted.kernel.lengthscales()[0], 0.5);
  gp::GaussianProcess exact(fitted);
  for (std::size_t j = 0; j < r.arms.size(); ++j)
    exact.add(inst.arms.row(r.arms[j]).transpose(), r.y[j]);
  const gp::Prediction p = exact.predict(inst.arms);
  EXPECT_LT((belief.mean() - p.mean).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((belief.variance() - p.latent_variance).cwiseAbs().maxCoeff(), 1e-7);
}

// Sample mean and covariance of many draws against the exact posterior; returns the largest
// covariance error in units of its Monte-Carlo standard error.
double covariance_z_score(const Eigen::MatrixXd& draws, const Eigen::VectorXd& mean,
                          const Eigen::MatrixXd& cov, double* mean_z) {
  const double N = static_cast<double>(draws.cols());
  const Eigen::VectorXd m = draws.rowwise().mean();
  const Eigen::MatrixXd c = draws.colwise() - m;
  const Eigen::MatrixXd S = c * c.transpose() / (N - 1);
  double worst = 0, worst_mean = 0;
  for (Eigen::Index i = 0; i < cov.rows(); ++i) {
    worst_mean = std::max(worst_mean, std::abs(m[i] - mean[i]) / std::sqrt(cov(i, i) / N));
    for (Eigen::Index j = 0; j <= i; ++j) {
      // Var of a sample covariance ≈ (Σ_ii Σ_jj + Σ_ij²) / N for Gaussian data.
      const double se = std::sqrt((cov(i, i) * cov(j, j) + cov(i, j) * cov(i, j)) / N);
      worst = std::max(worst, std::abs(S(i, j) - cov(i, j)) / se);
    }
  }
  *mean_z = worst_mean;
  return worst;
}

TEST(GpBeliefs, PathwiseSamplesHaveTheJointPosteriorAndIndependentDrawsDoNot) {
  const BanditSettings s = settings_with({"arms.count=12", "problem.lengthscale=0.4"});
  const BanditInstance inst = draw_instance(s.problem, 8, 0, 40);
  const Replay r = random_replay(inst, 40, 3);
  ArmSpaceGpBelief arm_space(inst.arms, s.model, 1, 40);
  GpBelief data_form(inst.arms, s.model, 1, 40);
  gp::GaussianProcess exact(s.model.gp);
  for (std::size_t j = 0; j < r.arms.size(); ++j) {
    arm_space.observe(r.arms[j], r.y[j]);
    data_form.observe(r.arms[j], r.y[j]);
    exact.add(inst.arms.row(r.arms[j]).transpose(), r.y[j]);
  }
  const Eigen::VectorXd mean = exact.predict(inst.arms).mean;
  const Eigen::MatrixXd cov = exact.posterior_covariance(inst.arms);
  const int N = 20000;
  core::Rng rng = core::make_rng(21, {2});
  Eigen::MatrixXd a(12, N), d(12, N), independent(12, N);
  Eigen::VectorXd draw;
  for (int k = 0; k < N; ++k) {
    arm_space.sample(rng, draw);
    a.col(k) = draw;
    data_form.sample(rng, draw);
    d.col(k) = draw;
    for (int i = 0; i < 12; ++i)  // the classic bug: each arm sampled on its own
      independent(i, k) = mean[i] + std::sqrt(cov(i, i)) * core::standard_normal(rng);
  }
  double mz = 0;
  // 78 covariance entries: a max |z| of 4.5 is rare for a correct sampler.
  EXPECT_LT(covariance_z_score(a, mean, cov, &mz), 4.5);
  EXPECT_LT(mz, 4.5);
  EXPECT_LT(covariance_z_score(d, mean, cov, &mz), 4.5);
  EXPECT_LT(mz, 4.5);
  EXPECT_GT(covariance_z_score(independent, mean, cov, &mz), 10.0);  // the check catches it
}

TEST(IndependentBeliefs, GaussianAndBetaPosteriorsInClosedForm) {
  ModelSettings m;
  m.arm_prior_mean = 0.5;
  m.arm_prior_count = 2.0;
  m.arm_noise_sd = 0.3;
  IndependentBelief g(3, RewardNoise::gaussian, m);
  g.observe(1, 1.0);
  g.observe(1, 2.0);
  // N(m0, σ²/κ) prior: mean (κ m0 + Σy)/(κ + N), variance σ²/(κ + N), gain ½ log(1 + 1/(κ + N)).
  EXPECT_DOUBLE_EQ(g.mean()[1], (2 * 0.5 + 3.0) / 4.0);
  EXPECT_DOUBLE_EQ(g.variance()[1], 0.09 / 4.0);
  EXPECT_DOUBLE_EQ(g.information_gain()[1], 0.5 * std::log1p(1.0 / 4.0));
  EXPECT_DOUBLE_EQ(g.mean()[0], 0.5);
  IndependentBelief b(2, RewardNoise::bernoulli, m);
  for (double y : {1.0, 1.0, 0.0}) b.observe(0, y);
  // Beta(1 + 2, 1 + 1): mean 3/5, variance ab / ((a+b)²(a+b+1)) = 6 / 150.
  EXPECT_DOUBLE_EQ(b.mean()[0], 0.6);
  EXPECT_DOUBLE_EQ(b.variance()[0], 6.0 / 150.0);
  core::Rng rng = core::make_rng(1, {1});
  double s = 0;
  Eigen::VectorXd draw;
  for (int k = 0; k < 20000; ++k) {
    b.sample(rng, draw);
    s += draw[0];
  }
  EXPECT_NEAR(s / 20000, 0.6, 0.006);
}

// A finite observation whose posterior would overflow (1e308, or sums past the doubles) is an
// Error that says so, and the belief is left as it was: the policy never reads an infinite or
// NaN mean (a mean of -inf once kept being selected).
TEST(Beliefs, AnObservationThatWouldOverflowIsRefusedAndLeavesTheBeliefUnchanged) {
  const BanditSettings s = settings_with({"arms.count=6"});
  const BanditInstance inst = draw_instance(s.problem, 3, 0, 50);
  ModelSettings m;
  std::vector<std::pair<std::string, std::unique_ptr<ArmBelief>>> beliefs;
  beliefs.emplace_back("arm space", std::make_unique<ArmSpaceGpBelief>(inst.arms, s.model, 1, 50));
  beliefs.emplace_back("data form", std::make_unique<GpBelief>(inst.arms, s.model, 1, 50));
  beliefs.emplace_back("gaussian arms",
                       std::make_unique<IndependentBelief>(6, RewardNoise::gaussian, m));
  for (auto& [name, b] : beliefs) {
    b->observe(1, 0.5);
    const Eigen::VectorXd mean = b->mean(), var = b->variance();
    for (double y : {1e308, -1e308, 1e200}) {
      bool threw = false;
      try {
        b->observe(0, y);
      } catch (const UsageError& e) {
        ADD_FAILURE() << name << ": an overflow is a runtime Error: " << e.what();
      } catch (const Error& e) {
        threw = true;
        EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("overflows")) << name;
      }
      EXPECT_TRUE(threw || (b->mean().allFinite() && b->variance().allFinite()))
          << name << ", y = " << y;
      if (!threw) continue;
      EXPECT_EQ(b->observations(), 1) << name;
      EXPECT_EQ(b->mean(), mean) << name;
      EXPECT_EQ(b->variance(), var) << name;
    }
    // a GP mean can reach s² √n ‖y − m‖ / σ² (1e308 is refused); an arm's mean is an average
    if (name != "gaussian arms") {
      EXPECT_EQ(b->observations(), 1) << name << ": 1e308 is refused";
    }
  }
  // sums that overflow only together are refused as well
  IndependentBelief g(2, RewardNoise::gaussian, m);
  g.observe(0, 1.5e308);
  EXPECT_THROW(g.observe(0, 1.5e308), Error);
  EXPECT_TRUE(g.mean().allFinite());
  // a Bernoulli reward outside [0, 1] is bad input
  IndependentBelief b(2, RewardNoise::bernoulli, m);
  EXPECT_THROW(b.observe(0, 1e308), UsageError);
  EXPECT_THROW(b.observe(0, -0.5), UsageError);
  EXPECT_TRUE(b.variance().allFinite());
  EXPECT_EQ(b.observations(), 0);
}

TEST(GpBeliefs, RepresentationChoiceFollowsTheCostModel) {
  EXPECT_TRUE(use_arm_space(500, 2000, "auto"));      // 2.5e5 ≤ 5e5 + 6.7e5
  EXPECT_FALSE(use_arm_space(5000, 200, "auto"));     // K² ≫ K T / 2 + T² / 6
  EXPECT_FALSE(use_arm_space(8000, 100000, "auto"));  // K × K too large to hold
  EXPECT_TRUE(use_arm_space(5000, 200, "arms"));
  EXPECT_FALSE(use_arm_space(10, 2000, "data"));
}

// Independent beliefs keep each arm's sampling constants (gamma shapes, sd) and gains up to date
// lazily: after any run of observations, sample() must draw exactly the per-arm posterior draws
// (Beta(1 + S, 1 + N − S) by beta_variate_ziggurat, or m + sd · ziggurat_normal, in arm order,
// from the same stream), and the gains must be the closed form, however seldom they are read.
TEST(IndependentBeliefs, LazySamplingConstantsAndGainsFollowEveryObservation) {
  ModelSettings m;
  m.arm_prior_mean = 0.3;
  m.arm_prior_count = 1.5;
  m.arm_noise_sd = 0.4;
  for (const RewardNoise noise : {RewardNoise::bernoulli, RewardNoise::gaussian}) {
    const Eigen::Index K = 6;
    IndependentBelief b(K, noise, m);
    core::Rng data = core::make_rng(21, {1});
    core::Rng rng = core::make_rng(21, {2});
    Eigen::VectorXd draw;
    int differ = 0, checks = 0;
    for (int step = 0; step < 3000; ++step) {
      // bursts of observations between samples, with repeated arms
      const int burst = static_cast<int>(core::uniform_index(data, 4));
      for (int j = 0; j < burst; ++j) {
        const auto arm = static_cast<Eigen::Index>(core::uniform_index(data, K));
        const double u = core::uniform01(data);
        b.observe(arm, noise == RewardNoise::bernoulli ? (u < 0.2 + 0.1 * arm ? 1.0 : 0.0) : u);
      }
      core::Rng reference = rng;
      b.sample(rng, draw);
      ASSERT_EQ(draw.size(), K);
      for (Eigen::Index i = 0; i < K; ++i) {
        const double N = static_cast<double>(b.counts()[static_cast<std::size_t>(i)]);
        const double S = b.sums()[i];
        if (noise == RewardNoise::bernoulli) {
          differ += draw[i] != core::beta_variate_ziggurat(reference, 1 + S, 1 + N - S) ? 1 : 0;
        } else {
          const double expected =
              b.mean()[i] + std::sqrt(b.variance()[i]) * core::ziggurat_normal(reference);
          differ += std::abs(draw[i] - expected) > 1e-15 * (1 + std::abs(expected)) ? 1 : 0;
        }
      }
      EXPECT_TRUE(reference == rng);
      if (step % 7 == 0) {
        for (Eigen::Index i = 0; i < K; ++i) {
          const double N = static_cast<double>(b.counts()[static_cast<std::size_t>(i)]);
          const double kappa = noise == RewardNoise::bernoulli ? 2.0 : 1.5;
          ASSERT_DOUBLE_EQ(b.information_gain()[i], 0.5 * std::log1p(1.0 / (kappa + N)));
        }
        ++checks;
      }
    }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(checks, 400);
    EXPECT_GT(b.observations(), 3000);
  }
}

}  // namespace
