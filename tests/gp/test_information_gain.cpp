#include "maxinfo/gp/information_gain.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "test_helpers.hpp"

namespace maxinfo::gp {
namespace {

using ::testing::HasSubstr;

TEST(InformationGain, OnePointClosedForm) {
  EXPECT_NEAR(core::gaussian_information_gain(3.0, 1.0), 0.5 * std::log(4.0), 1e-15);
  EXPECT_NEAR(core::gaussian_information_gain(0.0, 0.5), 0.0, 1e-15);
  // A single point's set gain is the one-point gain at the prior variance.
  const Kernel k = Kernel::isotropic(KernelType::rbf, 2, 0.5, 2.0);
  EXPECT_NEAR(set_information_gain(k, 0.5, Eigen::MatrixXd::Zero(1, 2)), 0.5 * std::log(5.0),
              1e-14);
}

TEST(InformationGain, ChainRuleEqualsLogDet) {
  core::Rng rng = core::make_rng(31, {1});
  for (const auto& name : kernel_type_names()) {
    const Kernel k = Kernel::isotropic(parse_kernel_type(name), 2, 0.3, 1.2);
    const Eigen::MatrixXd X = testing::uniform_points(80, 2, rng);
    const std::vector<double> cum = cumulative_information_gain(k, 0.05, X);
    ASSERT_EQ(cum.size(), 80u);
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(80, 80) + k.matrix(X) / 0.05;
    const double logdet = std::log(M.determinant());
    EXPECT_NEAR(cum.back(), 0.5 * logdet, 1e-9) << name;
    EXPECT_NEAR(cum.back(), set_information_gain(k, 0.05, X), 1e-9) << name;
    for (std::size_t t = 1; t < cum.size(); ++t) EXPECT_GE(cum[t], cum[t - 1]);  // gains are >= 0
  }
}

TEST(InformationGain, GreedySetBoundsEveryRandomSet) {
  core::Rng rng = core::make_rng(32, {1});
  const Kernel k = Kernel::isotropic(KernelType::matern52, 2, 0.2, 1.0);
  const Eigen::MatrixXd cand = testing::uniform_points(400, 2, rng);
  const int T = 30;
  const GreedyGain g = greedy_information_gain(k, 0.01, cand, T);
  ASSERT_EQ(g.gain.size(), static_cast<std::size_t>(T));
  Eigen::MatrixXd chosen(T, 2);
  for (int t = 0; t < T; ++t) chosen.row(t) = cand.row(g.chosen[t]);
  EXPECT_NEAR(g.gain.back(), set_information_gain(k, 0.01, chosen), 1e-9);
  // Any T-subset's gain is at most γ_T ≤ G_T / (1 − 1/e); the greedy set beats random sets.
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd A(T, 2);
    for (int t = 0; t < T; ++t)
      A.row(t) = cand.row(static_cast<Eigen::Index>(core::uniform_index(rng, 400)));
    const double gain = set_information_gain(k, 0.01, A);
    EXPECT_LE(gain, g.upper_bound(T));
    EXPECT_LE(gain, g.lower_bound(T) + 1e-9);
  }
}

TEST(InformationGain, BadInputsNameTheProblem) {
  const Kernel k = Kernel::isotropic(KernelType::rbf, 2, 0.5, 1.0);
  EXPECT_THAT([&] { greedy_information_gain(k, 0.1, Eigen::MatrixXd(0, 2), 5); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("candidate set is empty")));
  EXPECT_THAT([&] { greedy_information_gain(k, 0.1, Eigen::MatrixXd::Zero(3, 2), 0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("T must be >= 1")));
  EXPECT_THAT([&] { set_information_gain(k, -1.0, Eigen::MatrixXd::Zero(3, 2)); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("noise variance must be positive")));
}

}  // namespace
}  // namespace maxinfo::gp
