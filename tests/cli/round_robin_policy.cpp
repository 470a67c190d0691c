// A policy that lives only in a test: registered at start-up of the maxinfo-test-policy binary
// (experiments/main.cpp plus this file), so CliBandit tests run it end to end through
// `maxinfo bandit`, as a researcher adds one of their own.
#include <memory>

#include "maxinfo/bandits/policy.hpp"

namespace {

namespace mb = maxinfo::bandits;

// Plays arm (t − 1 + offset) mod K: a fixed sweep whose choices a test can predict.
struct RoundRobinOptions final : mb::PolicyOptions {
  std::int64_t offset = 0;
};

class RoundRobin final : public mb::Policy {
 public:
  explicit RoundRobin(const RoundRobinOptions& options) : options_(options) {}
  mb::Choice select(mb::Domain& domain, std::int64_t t, std::int64_t,
                    maxinfo::core::Rng&) override {
    info_ = {};
    const auto K = static_cast<std::int64_t>(domain.size());
    const mb::Choice arm = (t - 1 + options_.offset) % K;
    info_.explored = domain.leaves_greedy(arm);
    return arm;
  }

 private:
  RoundRobinOptions options_;
};

const bool registered = mb::register_policy(mb::policy_entry<RoundRobinOptions>(
    {.name = "round-robin",
     .rule = "arm (t - 1 + offset) mod K",
     .citation = "a test-only policy",
     .kernel_problems = true,
     .independent_problems = true,
     .continuous = false},
    maxinfo::core::OptionSchema<RoundRobinOptions>().integer("offset", &RoundRobinOptions::offset,
                                                             "0", "the arm played at t = 1", 0),
    [](const RoundRobinOptions& o, const mb::BanditInstance&) {
      return std::make_unique<RoundRobin>(o);
    }));

}  // namespace
