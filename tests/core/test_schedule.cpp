#include "maxinfo/core/schedule.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"

namespace {

using maxinfo::UsageError;
using maxinfo::core::ExploreDecision;
using maxinfo::core::make_schedule;
using ::testing::HasSubstr;

std::unique_ptr<maxinfo::core::Schedule> from(const std::string& yaml) {
  return make_schedule(YAML::Load(yaml));
}

// The UsageError message from building a schedule, or "" if none was thrown.
std::string error_of(const std::string& yaml) {
  try {
    from(yaml);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// A schedule type that lives only in this test: `high` for the first `steps` steps, then `low`.
class StepDown final : public maxinfo::core::Schedule {
 public:
  StepDown(double high, double low, std::int64_t steps) : high_(high), low_(low), steps_(steps) {}
  double value(std::int64_t t, std::int64_t) const override { return t <= steps_ ? high_ : low_; }
  std::string name() const override { return "test-step-down"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["high"] = high_;
    n["low"] = low_;
    n["steps"] = steps_;
    return n;
  }
  double supremum() const override { return std::max(high_, low_); }

 private:
  double high_, low_;
  std::int64_t steps_;
};

// Registered at start-up, as a researcher's own file would.
const bool registered = maxinfo::core::register_schedule(
    {.info = {"test-step-down",
              "high for t <= steps, then low (a test-only schedule)",
              {{"high", "1"}, {"low", "0"}, {"steps", ""}}},
     .make = [](const maxinfo::core::ScheduleParams& p) {
       const auto nonneg = [](double x) { return x >= 0; };
       return std::make_unique<StepDown>(
           p.number("high", 1.0, nonneg, "high >= 0, finite"),
           p.number("low", 0.0, nonneg, "low >= 0, finite"),
           p.integer(
               "steps", [](std::int64_t s) { return s >= 0; }, "an integer >= 0"));
     }});

TEST(Schedule, ConstantFromMapAndBareNumber) {
  EXPECT_DOUBLE_EQ(from("{type: constant, value: 0.25}")->value(17, 100), 0.25);
  const auto bare = from("0.1");
  EXPECT_EQ(bare->name(), "constant");
  EXPECT_DOUBLE_EQ(bare->value(1, 10), 0.1);
}

TEST(Schedule, PowerClosedForm) {
  const auto s = from("{type: power}");
  EXPECT_EQ(s->name(), "power");
  EXPECT_NEAR(s->value(8, 0), 0.5, 1e-15);  // 8^(-1/3)
  EXPECT_DOUBLE_EQ(s->value(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(from("{type: power, c: 4, alpha: 0.5}")->value(4, 0), 1.0);  // capped at 1
  EXPECT_DOUBLE_EQ(from("{type: power, c: 4, alpha: 0.5, cap: 10}")->value(4, 0), 2.0);
  EXPECT_DOUBLE_EQ(from("{type: power, c: 2, alpha: 1}")->value(8, 0), 0.25);
}

TEST(Schedule, InverseLogClosedForm) {
  const auto s = from("{type: inverse-log, c: 2}");
  EXPECT_DOUBLE_EQ(s->value(1, 0), 2.0 / std::log(1.0 + std::numbers::e));
  EXPECT_DOUBLE_EQ(s->value(100, 0), 2.0 / std::log(100.0 + std::numbers::e));
}

TEST(Schedule, LinearEndpointsAndHold) {
  const auto s = from("{type: linear, start: 1.0, end: 0.1, fraction: 0.5}");
  const std::int64_t horizon = 201;  // ends at t = 100.5
  EXPECT_DOUBLE_EQ(s->value(1, horizon), 1.0);
  EXPECT_NEAR(s->value(50, horizon), 1.0 - 0.9 * 49.0 / 99.5, 1e-12);
  EXPECT_DOUBLE_EQ(s->value(101, horizon), 0.1);
  EXPECT_DOUBLE_EQ(s->value(201, horizon), 0.1);
  const auto d = from("{type: linear}");  // 1 -> 0.1 over 75% of the horizon
  EXPECT_DOUBLE_EQ(d->value(1, 101), 1.0);
  EXPECT_NEAR(d->value(38, 101), 1.0 - 0.9 * 37.0 / 74.75, 1e-12);
  EXPECT_DOUBLE_EQ(d->value(76, 101), 0.1);
  EXPECT_THROW(d->value(1, 0), maxinfo::Error);
}

TEST(Schedule, ExploreFirst) {
  const auto s = from("{type: explore-first, steps: 3}");
  EXPECT_DOUBLE_EQ(s->value(1, 10), 1.0);
  EXPECT_DOUBLE_EQ(s->value(3, 10), 1.0);
  EXPECT_DOUBLE_EQ(s->value(4, 10), 0.0);
  EXPECT_DOUBLE_EQ(from("{type: explore-first, steps: 0}")->value(1, 10), 0.0);
}

TEST(Schedule, RoundTripsThroughYaml) {
  for (const char* yaml :
       {"{type: constant, value: 0.3}", "{type: power, c: 0.7, alpha: 0.3, cap: .inf}",
        "{type: inverse-log, c: 1.5}",
        "{type: linear, start: 0.9, end: 0.05, fraction: 0.3333333333333333}",
        "{type: explore-first, steps: 12}"}) {
    const auto a = from(yaml);
    const auto b = make_schedule(a->to_yaml());
    EXPECT_EQ(a->name(), b->name()) << yaml;
    for (std::int64_t t : {1, 2, 5, 33, 100, 999}) {
      EXPECT_EQ(a->value(t, 1000), b->value(t, 1000)) << yaml << " t=" << t;
    }
  }
}

TEST(Schedule, ListHasEveryType) {
  std::vector<std::string> names;
  for (const auto& info : maxinfo::core::list_schedules()) names.push_back(info.name);
  EXPECT_THAT(names, ::testing::ElementsAre("constant", "power", "inverse-log", "linear",
                                            "explore-first", "test-step-down"));
}

// A registered type is listed, read from a config like a built-in (its parameters checked, its
// values bounded for a probability), and a second registration of a name is the program's Error.
TEST(Schedule, ARegisteredTypeIsUsedFromAConfig) {
  ASSERT_TRUE(registered);
  maxinfo::core::Config cfg(
      YAML::Load("agent: {epsilon: !open {type: linear, start: 1.0, end: 0.1, fraction: 0.75}}"));
  cfg.set("agent.epsilon={type: test-step-down, high: 0.5, low: 0.05, steps: 10}");
  const maxinfo::core::OptionsReader r(cfg.node("agent"), "agent");
  const auto s = r.probability_schedule("epsilon");
  EXPECT_EQ(s->name(), "test-step-down");
  EXPECT_DOUBLE_EQ(s->value(10, 100), 0.5);
  EXPECT_DOUBLE_EQ(s->value(11, 100), 0.05);
  EXPECT_EQ(make_schedule(s->to_yaml())->value(11, 100), 0.05);

  cfg.set("agent.epsilon={type: test-step-down, high: 2, steps: 10}");
  try {
    maxinfo::core::OptionsReader(cfg.node("agent"), "agent").probability_schedule("epsilon");
    FAIL() << "a probability above 1 accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("config key 'agent.epsilon': schedule 'test-step-down' ("));
  }
  EXPECT_EQ(error_of("{type: test-step-down}"),
            "config key 'schedule.steps': schedule 'test-step-down' needs it (an integer >= 0)");
  EXPECT_EQ(error_of("{type: test-step-down, steps: 1, c: 2}"),
            "config key 'schedule': schedule 'test-step-down': unknown parameter 'c'; known: high, "
            "low, steps");

  auto error_of_registering = [](maxinfo::core::ScheduleEntry e) {
    try {
      maxinfo::core::register_schedule(std::move(e));
    } catch (const UsageError&) {
      return std::string("UsageError");
    } catch (const maxinfo::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of_registering({.info = {"power", "again", {}},
                                  .make =
                                      [](const maxinfo::core::ScheduleParams&) {
                                        return maxinfo::core::constant_schedule(0.5);
                                      }}),
            "registering a schedule: a schedule named 'power' is already registered");
  EXPECT_EQ(error_of_registering({.info = {"no-make", "none", {}}, .make = nullptr}),
            "registering a schedule: 'no-make' has no make");
}

TEST(Schedule, BadInputsNameKeyAndValue) {
  // the one wording of an unknown name (core::Registry): the closest type when it is a typo
  EXPECT_EQ(error_of("{type: cosine}"),
            "config key 'schedule': unknown schedule 'cosine'; known: constant, power, "
            "inverse-log, linear, explore-first, test-step-down");
  EXPECT_EQ(error_of("lienar"),
            "config key 'schedule': unknown schedule 'lienar'; did you mean 'linear'? known: "
            "constant, power, inverse-log, linear, explore-first, test-step-down");
  EXPECT_THAT(error_of("{type: power, alhpa: 0.3}"), HasSubstr("alhpa"));
  EXPECT_THAT(error_of("{type: power, alhpa: 0.3}"), HasSubstr("alpha"));  // the allowed ones
  // a bad parameter in core::OptionsReader's words, naming the full key and the schedule
  EXPECT_EQ(error_of("{type: power, alpha: -0.5}"),
            "config key 'schedule.alpha': expected alpha >= 0, finite (schedule 'power'), got "
            "'-0.5'");
  EXPECT_THAT(error_of("{type: power, c: 0}"), HasSubstr("'schedule.c': expected c > 0"));
  EXPECT_THAT(error_of("{type: power, c: 0}"), HasSubstr("got '0'"));
  EXPECT_THAT(error_of("{type: power, c: .nan}"), HasSubstr("got '.nan'"));
  EXPECT_THAT(error_of("{type: inverse-log, c: -1}"),
              HasSubstr("(schedule 'inverse-log'), got '-1'"));
  EXPECT_THAT(error_of("{type: linear, fraction: 1.5}"), HasSubstr("'schedule.fraction'"));
  EXPECT_THAT(error_of("{type: linear, fraction: 1.5}"), HasSubstr("got '1.5'"));
  EXPECT_THAT(error_of("{type: linear, fraction: 0}"), HasSubstr("got '0'"));
  EXPECT_THAT(error_of("{type: linear, start: abc}"), HasSubstr("'schedule.start'"));
  EXPECT_THAT(error_of("{type: linear, start: abc}"), HasSubstr("got 'abc'"));
  EXPECT_THAT(error_of("{type: explore-first, steps: -1}"), HasSubstr("got '-1'"));
  EXPECT_THAT(error_of("{type: explore-first, steps: 2.5}"), HasSubstr("got '2.5'"));
  EXPECT_THAT(error_of("{type: explore-first, steps: 010}"), HasSubstr("plain decimal"));
  EXPECT_THAT(error_of("{type: explore-first}"), HasSubstr("'schedule.steps'"));
  EXPECT_THAT(error_of("{c: 1}"), HasSubstr("type"));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("expected a schedule, a number or a map"));
  try {
    ExploreDecision d(from("0.5"), 0);
    FAIL() << "hold_k = 0 accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hold_k = 0"));
  }
}

// The UsageError message from building a probability schedule for key "agent.x.epsilon".
std::string probability_error(const std::string& yaml) {
  try {
    maxinfo::core::make_probability_schedule(YAML::Load(yaml), "agent.x.epsilon");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Schedule, ProbabilitySchedulesRefuseAnyValueAboveOneAtParseTime) {
  // every schedule type, with parameters whose values exceed 1 somewhere
  EXPECT_THAT(probability_error("2"),
              HasSubstr("config key 'agent.x.epsilon': schedule 'constant' (value = 2) reaches 2"));
  EXPECT_THAT(probability_error("{type: constant, value: 1.5}"), HasSubstr("[0, 1]"));
  EXPECT_THAT(probability_error("{type: powr}"),
              HasSubstr("config key 'agent.x.epsilon': unknown schedule 'powr'; did you mean "
                        "'power'? known: constant, power,"));
  EXPECT_THAT(probability_error("{type: power, c: 3, cap: 2}"),
              HasSubstr("schedule 'power' (c = 3, alpha = 0.3333333333333333, cap = 2) reaches 2"));
  EXPECT_THAT(probability_error("{type: power, c: 2, cap: .inf}"), HasSubstr("reaches 2"));
  // inverse-log: c / log(1 + e) at t = 1 is above 1 once c > log(1 + e) = 1.3133
  EXPECT_THAT(probability_error("{type: inverse-log, c: 1.4}"), HasSubstr("'inverse-log'"));
  EXPECT_THAT(probability_error("{type: linear, start: 2, end: 0.1}"),
              HasSubstr("schedule 'linear' (start = 2, end = 0.1, fraction = 0.75) reaches 2"));
  EXPECT_THAT(probability_error("{type: linear, start: 0.5, end: 1.2}"), HasSubstr("reaches 1.2"));
  // make_schedule's own errors get the key too
  EXPECT_THAT(probability_error("{type: power, c: 0}"),
              HasSubstr("config key 'agent.x.epsilon.c': expected c > 0, finite (schedule "
                        "'power'), got '0'"));
  // probabilities at the edges, and schedules capped to 1, pass
  for (const char* ok :
       {"0", "1", "{type: power, c: 5}", "{type: power, c: 0.5, alpha: 0}",
        "{type: inverse-log, c: 1.3}", "{type: linear}", "{type: explore-first, steps: 10}"}) {
    EXPECT_EQ(probability_error(ok), "") << ok;
  }
  const auto s = maxinfo::core::make_probability_schedule(YAML::Load("{type: power, c: 5}"),
                                                          "agent.x.epsilon");
  EXPECT_DOUBLE_EQ(s->value(1, 10), 1.0);
  EXPECT_DOUBLE_EQ(s->supremum(), 1.0);
}

TEST(Schedule, SupremumIsTheLargestValueOverSteps) {
  for (const char* yaml : {"0.3", "{type: power, c: 0.8, alpha: 0.5}", "{type: inverse-log, c: 1}",
                           "{type: linear, start: 0.2, end: 0.9, fraction: 0.5}",
                           "{type: explore-first, steps: 3}", "{type: explore-first, steps: 0}"}) {
    const auto s = from(yaml);
    double top = 0.0;
    for (std::int64_t t = 1; t <= 200; ++t) top = std::max(top, s->value(t, 100));
    EXPECT_DOUBLE_EQ(s->supremum(), top) << yaml;
  }
}

TEST(Schedule, ExploreDecisionHoldsWithinBlocks) {
  const std::int64_t k = 32;
  ExploreDecision d(from("0.3"), k);
  auto rng = maxinfo::core::make_rng(5, {1});
  const std::int64_t blocks = 20000;
  std::int64_t explored_blocks = 0;
  bool prev = false;
  for (std::int64_t t = 1; t <= blocks * k; ++t) {
    const bool e = d.explore(t, blocks * k, rng);
    if ((t - 1) % k != 0) {
      ASSERT_EQ(e, prev) << "decision changed inside a block at t=" << t;
    } else {
      explored_blocks += e;
    }
    prev = e;
  }
  // SE of the frequency is sqrt(0.3 * 0.7 / 20000) = 3.2e-3; 5 sigma.
  EXPECT_NEAR(static_cast<double>(explored_blocks) / blocks, 0.3, 0.016);
  EXPECT_DOUBLE_EQ(d.epsilon(5, 100), 0.3);
}

TEST(Schedule, ExploreDecisionWithKOneIsPerStepDraws) {
  ExploreDecision d(from("{type: power}"), 1);
  auto a = maxinfo::core::make_rng(6, {2});
  auto b = maxinfo::core::make_rng(6, {2});
  const auto s = from("{type: power}");
  for (std::int64_t t = 1; t <= 5000; ++t) {
    const bool expected = maxinfo::core::uniform01(b) < s->value(t, 5000);
    ASSERT_EQ(d.explore(t, 5000, a), expected) << "t=" << t;
  }
}

}  // namespace
