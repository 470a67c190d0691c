#include "maxinfo/core/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::core {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// A number for to_yaml: YAML's own spelling for infinity, else the shortest round-trip text.
YAML::Node yaml_number(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(format_double(v));
}

void check_step(std::int64_t t) {
  if (t < 1) fail("schedule: step t must be >= 1, got " + std::to_string(t));
}

class Constant final : public Schedule {
 public:
  explicit Constant(double v) : v_(v) {}
  double value(std::int64_t t, std::int64_t) const override {
    check_step(t);
    return v_;
  }
  std::string name() const override { return "constant"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["value"] = yaml_number(v_);
    return n;
  }
  double supremum() const override { return v_; }

 private:
  double v_;
};

class Power final : public Schedule {
 public:
  Power(double c, double alpha, double cap) : c_(c), alpha_(alpha), cap_(cap) {}
  double value(std::int64_t t, std::int64_t) const override {
    check_step(t);
    return std::min(cap_, c_ * std::pow(static_cast<double>(t), -alpha_));
  }
  std::string name() const override { return "power"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["c"] = yaml_number(c_);
    n["alpha"] = yaml_number(alpha_);
    n["cap"] = yaml_number(cap_);
    return n;
  }
  // t^-alpha <= 1 for alpha >= 0, so the largest value is the one at t = 1
  double supremum() const override { return std::min(cap_, c_); }

 private:
  double c_, alpha_, cap_;
};

class InverseLog final : public Schedule {
 public:
  explicit InverseLog(double c) : c_(c) {}
  double value(std::int64_t t, std::int64_t) const override {
    check_step(t);
    return c_ / std::log(static_cast<double>(t) + std::numbers::e);
  }
  std::string name() const override { return "inverse-log"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["c"] = yaml_number(c_);
    return n;
  }
  // decreasing in t: the largest value is c / log(1 + e) at t = 1
  double supremum() const override { return c_ / std::log(1.0 + std::numbers::e); }

 private:
  double c_;
};

class Linear final : public Schedule {
 public:
  Linear(double start, double end, double fraction) : start_(start), end_(end), frac_(fraction) {}
  double value(std::int64_t t, std::int64_t horizon) const override {
    check_step(t);
    if (horizon < 1) fail("schedule 'linear' needs a horizon >= 1, got " + std::to_string(horizon));
    const double t_end = frac_ * static_cast<double>(horizon);
    const double td = static_cast<double>(t);
    if (td >= t_end || t_end <= 1.0) return end_;
    return start_ + (end_ - start_) * (td - 1.0) / (t_end - 1.0);
  }
  std::string name() const override { return "linear"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["start"] = yaml_number(start_);
    n["end"] = yaml_number(end_);
    n["fraction"] = yaml_number(frac_);
    return n;
  }
  // a straight line from start to end, then end: the larger endpoint
  double supremum() const override { return std::max(start_, end_); }

 private:
  double start_, end_, frac_;
};

class ExploreFirst final : public Schedule {
 public:
  explicit ExploreFirst(std::int64_t steps) : steps_(steps) {}
  double value(std::int64_t t, std::int64_t) const override {
    check_step(t);
    return t <= steps_ ? 1.0 : 0.0;
  }
  std::string name() const override { return "explore-first"; }
  YAML::Node to_yaml() const override {
    YAML::Node n;
    n["type"] = name();
    n["steps"] = steps_;
    return n;
  }
  double supremum() const override { return steps_ > 0 ? 1.0 : 0.0; }

 private:
  std::int64_t steps_;
};

std::vector<std::string> param_names(const ScheduleInfo& info) {
  std::vector<std::string> names;
  for (const auto& p : info.params) names.push_back(p.first);
  return names;
}

// The built-in types, in the order `maxinfo list schedules` shows them.
std::vector<ScheduleEntry> builtin_schedules() {
  const auto nonneg = [](double x) { return x >= 0; };
  const auto positive = [](double x) { return x > 0; };
  std::vector<ScheduleEntry> e;
  e.push_back(
      {.info = {"constant", "the same value at every step", {{"value", ""}}},
       .make = [](const ScheduleParams& p) {
         return std::make_unique<Constant>(p.number(
             "value", std::nullopt, [](double x) { return x >= 0; }, "a finite number >= 0"));
       }});
  e.push_back({.info = {"power",
                        "min(cap, c * t^-alpha); the paper's default eps_t with c = 1, alpha = 1/3",
                        {{"c", "1"}, {"alpha", "0.3333333333333333"}, {"cap", "1"}}},
               .make = [=](const ScheduleParams& p) {
                 const double c = p.number("c", 1.0, positive, "c > 0, finite");
                 const double alpha = p.number("alpha", 1.0 / 3.0, nonneg, "alpha >= 0, finite");
                 const double cap = p.number("cap", 1.0, positive, "cap > 0 (.inf for none)", true);
                 return std::make_unique<Power>(c, alpha, cap);
               }});
  e.push_back({.info = {"inverse-log", "c / log(t + e)", {{"c", "1"}}},
               .make = [=](const ScheduleParams& p) {
                 return std::make_unique<InverseLog>(p.number("c", 1.0, positive, "c > 0, finite"));
               }});
  e.push_back({.info = {"linear",
                        "from start at t = 1 to end at t = fraction * horizon, then held at end",
                        {{"start", "1"}, {"end", "0.1"}, {"fraction", "0.75"}}},
               .make = [=](const ScheduleParams& p) {
                 const double start = p.number("start", 1.0, nonneg, "start >= 0, finite");
                 const double end = p.number("end", 0.1, nonneg, "end >= 0, finite");
                 const double frac = p.number(
                     "fraction", 0.75, [](double x) { return x > 0 && x <= 1; },
                     "0 < fraction <= 1");
                 return std::make_unique<Linear>(start, end, frac);
               }});
  e.push_back({.info = {"explore-first", "1 for t <= steps, then 0", {{"steps", ""}}},
               .make = [](const ScheduleParams& p) {
                 return std::make_unique<ExploreFirst>(p.integer(
                     "steps", [](std::int64_t s) { return s >= 0; }, "an integer >= 0"));
               }});
  return e;
}

// Every type; a function-local static, so registrations from other files' static initialisers
// find it built whatever the initialisation order.
Registry<ScheduleEntry>& registry() {
  static Registry<ScheduleEntry> r(
      "schedule", [](const ScheduleEntry& e) -> const std::string& { return e.info.name; },
      builtin_schedules());
  return r;
}

std::string known_types() {
  return join(registry().names());
}

}  // namespace

ScheduleParams::ScheduleParams(const YAML::Node& node, std::string type,
                               const std::vector<std::string>& allowed, std::string where)
    : node_(node), type_(std::move(type)), where_(std::move(where)) {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (key == "type") continue;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      usage_fail("config key '" + where_ + "': schedule '" + type_ +
                 "': " + unknown_name_message("parameter", key, allowed));
    }
  }
}

void ScheduleParams::refuse(const std::string& key, const std::string& range) const {
  // The map's reader: a missing map reads every parameter as missing.
  const OptionsReader r(node_.IsMap() ? node_ : YAML::Node(YAML::NodeType::Map), where_);
  r.refuse(key, range + " (schedule '" + type_ + "')");
}

void ScheduleParams::missing(const std::string& key, const std::string& range) const {
  usage_fail("config key '" + where_ + "." + key + "': schedule '" + type_ + "' needs it (" +
             range + ")");
}

double ScheduleParams::number(const std::string& key, std::optional<double> fallback,
                              const std::function<bool(double)>& ok, const std::string& range,
                              bool allow_inf) const {
  const YAML::Node v = node_.IsMap() ? node_[key] : YAML::Node();
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    missing(key, range);
  }
  const std::optional<double> x = v.IsScalar() ? parse_double(v.Scalar()) : std::nullopt;
  const bool finite_enough = x && (std::isfinite(*x) || (allow_inf && *x > 0));
  if (!finite_enough || !ok(*x)) refuse(key, range);
  return *x;
}

std::int64_t ScheduleParams::integer(const std::string& key,
                                     const std::function<bool(std::int64_t)>& ok,
                                     const std::string& range) const {
  const YAML::Node v = node_.IsMap() ? node_[key] : YAML::Node();
  if (!v.IsDefined() || v.IsNull()) missing(key, range);
  // 010 would be ten here but eight to yaml-cpp and C: refused, saying how to write it.
  if (v.IsDefined() && v.IsScalar() && is_non_decimal_integer(v.Scalar()))
    refuse(key, range + kPlainDecimalNote);
  const std::optional<std::int64_t> x =
      v.IsDefined() && v.IsScalar() ? parse_int64(v.Scalar()) : std::optional<std::int64_t>();
  if (!x || !ok(*x)) refuse(key, range);
  return *x;
}

std::unique_ptr<Schedule> make_schedule(const YAML::Node& node, const std::string& where) {
  if (node.IsDefined() && node.IsScalar()) {
    // A bare number is a constant; a bare word is a type with its default parameters.
    if (parse_double(node.Scalar())) {
      YAML::Node c;
      c["type"] = "constant";
      c["value"] = node.Scalar();
      return make_schedule(c, where);
    }
    YAML::Node t;
    t["type"] = node.Scalar();
    return make_schedule(t, where);
  }
  const std::string lead = "config key '" + where + "': ";
  if (!node.IsDefined() || !node.IsMap()) {
    usage_fail(lead + "expected a schedule, a number or a map {type: NAME, ...}, got " +
               describe_yaml(node) + "; known: " + known_types());
  }
  const YAML::Node type = node["type"];
  if (!type.IsDefined() || !type.IsScalar()) {
    usage_fail(lead + "a schedule needs 'type' (got " + describe_yaml(type) +
               "); known: " + known_types());
  }
  const ScheduleEntry& e = registry().get(type.Scalar(), lead);
  return e.make(ScheduleParams(node, e.info.name, param_names(e.info), where));
}

std::unique_ptr<Schedule> power_schedule(double c, double alpha) {
  YAML::Node n;
  n["type"] = "power";
  n["c"] = c;
  n["alpha"] = alpha;
  return make_schedule(n);
}

std::unique_ptr<Schedule> linear_schedule(double start, double end, double fraction) {
  YAML::Node n;
  n["type"] = "linear";
  n["start"] = start;
  n["end"] = end;
  n["fraction"] = fraction;
  return make_schedule(n);
}

std::unique_ptr<Schedule> constant_schedule(double value) {
  YAML::Node n;
  n["type"] = "constant";
  n["value"] = value;
  return make_schedule(n);
}

std::unique_ptr<Schedule> make_probability_schedule(const YAML::Node& node,
                                                    const std::string& key) {
  std::unique_ptr<Schedule> s = make_schedule(node, key);
  const double top = s->supremum();
  if (!(top <= 1.0)) {
    std::string params;
    for (const auto& kv : s->to_yaml()) {
      if (kv.first.Scalar() == "type") continue;
      params += (params.empty() ? "" : ", ") + kv.first.Scalar() + " = " + kv.second.Scalar();
    }
    throw UsageError("config key '" + key + "': schedule '" + s->name() + "' (" + params +
                     ") reaches " + format_double(top) +
                     "; an exploration probability must lie in [0, 1] at every step");
  }
  return s;
}

bool register_schedule(ScheduleEntry entry) {
  if (!entry.make) fail("registering a schedule: '" + entry.info.name + "' has no make");
  registry().add(std::move(entry));
  return true;
}

std::vector<ScheduleInfo> list_schedules() {
  std::vector<ScheduleInfo> out;
  for (const ScheduleEntry& e : registry().entries()) out.push_back(e.info);
  return out;
}

ExploreDecision::ExploreDecision(std::shared_ptr<const Schedule> schedule, std::int64_t hold_k)
    : schedule_(std::move(schedule)), hold_k_(hold_k) {
  if (!schedule_) fail("ExploreDecision: schedule is null");
  if (hold_k_ < 1) {
    throw UsageError("step-switch: hold_k = " + std::to_string(hold_k_) +
                     " is invalid; allowed: an integer >= 1");
  }
}

bool ExploreDecision::explore(std::int64_t t, std::int64_t horizon, Rng& rng) {
  if (t < 1) fail("ExploreDecision: step t must be >= 1, got " + std::to_string(t));
  const std::int64_t block = (t - 1) / hold_k_;
  if (block != block_) {
    decision_ = uniform01(rng) < schedule_->value(t, horizon);
    block_ = block;
  }
  return decision_;
}

double ExploreDecision::epsilon(std::int64_t t, std::int64_t horizon) const {
  return schedule_->value(t, horizon);
}

}  // namespace maxinfo::core
