#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/rng.hpp"

namespace maxinfo::core {

// A value per step (an exploration rate, a temperature, a weight), shared by every module.
class Schedule {
 public:
  virtual ~Schedule() = default;
  // The value at step t (t starts at 1) of a run of `horizon` steps.
  virtual double value(std::int64_t t, std::int64_t horizon) const = 0;
  // The registry type name ("power", "linear", ...).
  virtual std::string name() const = 0;
  // {type: NAME, params...}; make_schedule(to_yaml()) rebuilds an equal schedule.
  virtual YAML::Node to_yaml() const = 0;
  // The largest value over every step t >= 1 and every horizon (every value is >= 0).
  virtual double supremum() const = 0;
};

// Builds a schedule from {type: NAME, params...} or a bare number (a constant); bad input
// throws UsageError "config key 'WHERE[.PARAM]': ..." naming the key, the value and what is
// allowed, in core::OptionsReader's words (where: the node's dotted config key).
std::unique_ptr<Schedule> make_schedule(const YAML::Node& node,
                                        const std::string& where = "schedule");

// Builds a schedule of probabilities (an exploration rate epsilon): make_schedule's checks, and
// every value it can produce, at any step and horizon, must lie in [0, 1]. Every error, at parse
// time, is a UsageError naming the config key `key` (e.g. "policy.eps-greedy.epsilon"), the
// schedule's parameters and the value it would reach. Bandits, tabular and deep agents all use it.
std::unique_ptr<Schedule> make_probability_schedule(const YAML::Node& node, const std::string& key);

// min(cap, c·t^(−alpha)) with the default cap (the `power` type), for C++ callers.
std::unique_ptr<Schedule> power_schedule(double c, double alpha);
// The constant `value` (the `constant` type).
std::unique_ptr<Schedule> constant_schedule(double value);
// From start to end linearly over `fraction` of the horizon, then end (the `linear` type).
std::unique_ptr<Schedule> linear_schedule(double start, double end, double fraction);

// What `maxinfo list schedules` says of a schedule type.
struct ScheduleInfo {
  std::string name, description;
  std::vector<std::pair<std::string, std::string>> params;  // name, default ("" = required)
};

// The parameters of one {type: NAME, ...} map, read for a ScheduleEntry's make through
// core::OptionsReader: every refusal is a UsageError "config key 'WHERE.PARAM': expected RANGE,
// got 'VALUE'", naming the schedule's type too.
class ScheduleParams {
 public:
  // node: the map (anything else: every parameter is missing); type: the schedule's name;
  // allowed: its parameter names (UsageError on any other key but `type`, in the registries'
  // wording); where: the node's dotted config key.
  ScheduleParams(const YAML::Node& node, std::string type, const std::vector<std::string>& allowed,
                 std::string where = "schedule");
  // The parameter as a finite double (or +inf when allow_inf), checked by ok, whose rule range
  // spells out; missing or null: fallback, or a UsageError when there is none.
  double number(const std::string& key, std::optional<double> fallback,
                const std::function<bool(double)>& ok, const std::string& range,
                bool allow_inf = false) const;
  // The parameter as a decimal integer checked by ok (required).
  std::int64_t integer(const std::string& key, const std::function<bool(std::int64_t)>& ok,
                       const std::string& range) const;

 private:
  // Throws "config key 'WHERE.KEY': expected RANGE (schedule TYPE), got 'VALUE'".
  [[noreturn]] void refuse(const std::string& key, const std::string& range) const;
  // Throws "config key 'WHERE.KEY': schedule TYPE needs it (RANGE)".
  [[noreturn]] void missing(const std::string& key, const std::string& range) const;

  YAML::Node node_;
  std::string type_;
  std::string where_;
};

// One schedule type: what it is, and how its parameters build it.
struct ScheduleEntry {
  ScheduleInfo info{};  // info.params: the only keys its map may hold besides `type`
  std::function<std::unique_ptr<Schedule>(const ScheduleParams&)> make{};
};

// Adds a schedule type to the one registry make_schedule reads (the five built-ins come first);
// Error (a program's mistake) on an empty or taken name or an empty make. Returns true, so
// `const bool registered = register_schedule({...});` at namespace scope registers at start-up.
bool register_schedule(ScheduleEntry entry);

// Every schedule type, with its parameters and their defaults, in registration order.
std::vector<ScheduleInfo> list_schedules();

// step-switch(k): the explore decision is drawn once per block of k steps and held within it,
// so that deep/ can compare per-step (k = 1) with persistent (k = 32) exploration.
class ExploreDecision {
 public:
  // hold_k >= 1, else UsageError; schedule must not be null.
  ExploreDecision(std::shared_ptr<const Schedule> schedule, std::int64_t hold_k);
  // Whether to explore at step t; draws uniform01(rng) < epsilon(t) only when t enters a new
  // block (t = 1, k+1, 2k+1, ... in sequential use), else repeats the block's decision.
  bool explore(std::int64_t t, std::int64_t horizon, Rng& rng);
  // The schedule's value at t.
  double epsilon(std::int64_t t, std::int64_t horizon) const;
  // The block length k.
  std::int64_t hold_k() const { return hold_k_; }
  // The underlying schedule.
  const Schedule& schedule() const { return *schedule_; }
  // The held block and its decision, for checkpoints (block -1: nothing drawn yet).
  std::pair<std::int64_t, bool> state() const { return {block_, decision_}; }
  // Restores a state() so a resumed run keeps holding the same block's decision.
  void restore(std::pair<std::int64_t, bool> state) {
    block_ = state.first;
    decision_ = state.second;
  }

 private:
  std::shared_ptr<const Schedule> schedule_;
  std::int64_t hold_k_;
  std::int64_t block_ = -1;  // the block whose decision is held; -1 before the first draw
  bool decision_ = false;
};

}  // namespace maxinfo::core
