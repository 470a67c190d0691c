#include "maxinfo/core/temperature.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "maxinfo/core/error.hpp"

namespace maxinfo::core {
namespace {

using ::testing::HasSubstr;

// Entropy of the Boltzmann policy π(i) ∝ exp(μ_i / τ): increasing in τ, from 0 to log K.
double boltzmann_entropy(const std::vector<double>& mu, double tau) {
  double mx = mu[0];
  for (double m : mu) mx = std::max(mx, m);
  double z = 0.0;
  for (double m : mu) z += std::exp((m - mx) / tau);
  double h = 0.0;
  for (double m : mu) {
    const double p = std::exp((m - mx) / tau) / z;
    if (p > 0) h -= p * std::log(p);
  }
  return h;
}

const std::vector<double> kMu = {0.0, 0.1, 0.25, 0.3, 0.5, 0.55, 0.7, 0.8, 0.95, 1.0};

TEST(DualTemperature, SgdDrivesTheEntropyToItsTarget) {
  const double target = 0.5 * std::log(10.0);
  DualTemperatureOptions o;
  o.optimizer = DualOptimizer::sgd;
  o.learning_rate = 0.5;
  DualTemperature tau(o);
  for (int t = 0; t < 3000; ++t) tau.update(boltzmann_entropy(kMu, tau.value()), target);
  EXPECT_NEAR(boltzmann_entropy(kMu, tau.value()), target, 1e-6);
  EXPECT_FALSE(tau.saturated());
  EXPECT_EQ(tau.steps(), 3000);

  // The deliberately wrong sign (ascent) runs away from the target and saturates.
  DualTemperature wrong(o);
  for (int t = 0; t < 3000; ++t) wrong.update(target, boltzmann_entropy(kMu, wrong.value()));
  EXPECT_GT(std::abs(boltzmann_entropy(kMu, wrong.value()) - target), 0.1);
  EXPECT_TRUE(wrong.saturated());
}

TEST(DualTemperature, AdamFirstStepHasTheLearningRateAndConverges) {
  DualTemperatureOptions o;
  o.learning_rate = 0.01;
  for (double g : {1e-3, 1.0, 1e3}) {
    DualTemperature t(o);
    t.update(g, 0.0);
    EXPECT_NEAR(t.log_value(), -0.01, 1e-6) << g;  // bias-corrected Adam: |step| = lr
  }
  o.learning_rate = 0.05;
  DualTemperature tau(o);
  const double target = 0.3 * std::log(10.0);
  for (int t = 0; t < 4000; ++t) tau.update(boltzmann_entropy(kMu, tau.value()), target);
  EXPECT_NEAR(boltzmann_entropy(kMu, tau.value()), target, 1e-2);
}

TEST(DualTemperature, AnUnreachableTargetSaturatesInsteadOfOverflowing) {
  DualTemperatureOptions o;
  o.optimizer = DualOptimizer::sgd;
  o.learning_rate = 1.0;
  DualTemperature tau(o);
  for (int t = 0; t < 200; ++t)
    tau.update(boltzmann_entropy(kMu, tau.value()), 2.0 * std::log(10.0));
  EXPECT_TRUE(tau.saturated());
  EXPECT_EQ(tau.log_value(), o.max_log);
  EXPECT_TRUE(std::isfinite(tau.value()));
  EXPECT_THAT([&] { tau.update(std::nan(""), 0.0); },
              ::testing::ThrowsMessage<Error>(HasSubstr("non-finite")));
}

TEST(DualTemperature, OptionsFromYamlAreValidated) {
  const DualTemperatureOptions o =
      dual_temperature_options(YAML::Load("{initial: 0.2, learning_rate: 0.001, optimizer: sgd}"));
  EXPECT_EQ(o.initial, 0.2);
  EXPECT_EQ(o.learning_rate, 0.001);
  EXPECT_EQ(o.optimizer, DualOptimizer::sgd);
  EXPECT_EQ(dual_temperature_options(YAML::Node()).optimizer, DualOptimizer::adam);
  // core::OptionsReader's words, naming the full key
  EXPECT_THAT([] { dual_temperature_options(YAML::Load("{initial: -1}"), "policy.b.tau_tuner"); },
              ::testing::ThrowsMessage<UsageError>(::testing::StrEq(
                  "config key 'policy.b.tau_tuner.initial': expected a number > 0, got '-1'")));
  EXPECT_THAT(
      [] { dual_temperature_options(YAML::Load("{lr: 0.1}")); },
      ::testing::ThrowsMessage<UsageError>(HasSubstr("config key 'tuner': unknown key 'lr'")));
  EXPECT_THAT([] { dual_temperature_options(YAML::Load("{optimizer: rmsprop}")); },
              ::testing::ThrowsMessage<UsageError>(
                  HasSubstr("'tuner.optimizer': expected adam or sgd, got 'rmsprop'")));
  EXPECT_THAT([] { dual_temperature_options(YAML::Load("{learning_rate: abc}")); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("got 'abc'")));
  EXPECT_THAT([] { dual_temperature_options(YAML::Load("{beta1: 1}")); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("expected a number in [0, 1)")));
  EXPECT_THAT([] { dual_temperature_options(YAML::Load("0.5")); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("expected a map")));
}

TEST(Polyak, MatchesTheClosedForm) {
  std::vector<double> target = {1.0, -2.0, 0.5};
  const std::vector<double> source = {0.0, 1.0, 0.5};
  const double rate = 0.005;
  for (int k = 0; k < 1000; ++k) polyak_update(target, source, rate);
  const double keep = std::pow(1.0 - rate, 1000);
  EXPECT_NEAR(target[0], 0.0 + keep * (1.0 - 0.0), 1e-12);
  EXPECT_NEAR(target[1], 1.0 + keep * (-2.0 - 1.0), 1e-12);
  EXPECT_NEAR(target[2], 0.5, 1e-15);
  polyak_update(target, source, 1.0);  // rate 1 copies
  EXPECT_EQ(target, source);
  EXPECT_THAT([&] { polyak_update(target, source, 0.0); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("allowed: (0, 1]")));
  std::vector<double> short_target = {1.0};
  EXPECT_THAT([&] { polyak_update(short_target, source, 0.5); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("target has 1 entries, source 3")));
}

}  // namespace
}  // namespace maxinfo::core
