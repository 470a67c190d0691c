#include "maxinfo/core/temperature.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::core {
namespace {

void require(bool ok, const std::string& key, double value, const std::string& range) {
  if (!ok || std::isnan(value)) {
    throw UsageError("temperature '" + key + "' = " + format_double(value) +
                     " is out of range; allowed: " + range);
  }
}

void validate(const DualTemperatureOptions& o) {
  require(o.initial > 0.0 && std::isfinite(o.initial), "initial", o.initial, "> 0 and finite");
  require(o.learning_rate > 0.0 && std::isfinite(o.learning_rate), "learning_rate", o.learning_rate,
          "> 0 and finite");
  require(o.beta1 >= 0.0 && o.beta1 < 1.0, "beta1", o.beta1, "[0, 1)");
  require(o.beta2 >= 0.0 && o.beta2 < 1.0, "beta2", o.beta2, "[0, 1)");
  require(o.epsilon > 0.0 && std::isfinite(o.epsilon), "epsilon", o.epsilon, "> 0 and finite");
  require(o.min_log < o.max_log, "min_log", o.min_log, "< max_log");
  const double l = std::log(o.initial);
  require(l >= o.min_log && l <= o.max_log, "initial", o.initial, "exp(min_log) .. exp(max_log)");
}

}  // namespace

DualTemperatureOptions dual_temperature_options(const YAML::Node& node, const std::string& where) {
  DualTemperatureOptions o;
  if (!node.IsDefined() || node.IsNull()) return o;
  if (!node.IsMap()) {
    usage_fail("config key '" + where +
               "': expected a map {initial, learning_rate, optimizer, beta1, beta2, epsilon}, "
               "got " +
               describe_yaml(node));
  }
  const std::vector<std::string> keys = {"initial", "learning_rate", "optimizer",
                                         "beta1",   "beta2",         "epsilon"};
  for (const auto& kv : node)
    if (std::find(keys.begin(), keys.end(), kv.first.Scalar()) == keys.end())
      usage_fail("config key '" + where +
                 "': " + unknown_name_message("key", kv.first.Scalar(), keys));
  // Every key is optional: an absent one keeps DualTemperatureOptions' default.
  const OptionsReader r(node, where);
  const auto positive = [](double x) { return x > 0; };
  const auto unit = [](double x) { return x >= 0 && x < 1; };
  if (r.has("initial")) o.initial = r.number("initial", positive, "a number > 0");
  if (r.has("learning_rate")) o.learning_rate = r.number("learning_rate", positive, "a number > 0");
  if (r.has("beta1")) o.beta1 = r.number("beta1", unit, "a number in [0, 1)");
  if (r.has("beta2")) o.beta2 = r.number("beta2", unit, "a number in [0, 1)");
  if (r.has("epsilon")) o.epsilon = r.number("epsilon", positive, "a number > 0");
  if (r.has("optimizer")) {
    if (r.is("optimizer", "adam"))
      o.optimizer = DualOptimizer::adam;
    else if (r.is("optimizer", "sgd"))
      o.optimizer = DualOptimizer::sgd;
    else
      r.refuse("optimizer", "adam or sgd");
  }
  validate(o);
  return o;
}

DualTemperature::DualTemperature(const DualTemperatureOptions& options)
    : options_(options), log_(0.0) {
  validate(options_);
  log_ = std::log(options_.initial);
}

void DualTemperature::update(double measured, double target) {
  if (!std::isfinite(measured) || !std::isfinite(target)) {
    std::ostringstream msg;
    msg << "temperature update with a non-finite value (measured " << measured << ", target "
        << target << ") at step " << steps_ + 1;
    throw Error(msg.str());
  }
  const double g = measured - target;  // ∂/∂θ of θ · (measured − target)
  ++steps_;
  double step = options_.learning_rate * g;
  if (options_.optimizer == DualOptimizer::adam) {
    m_ = options_.beta1 * m_ + (1.0 - options_.beta1) * g;
    v_ = options_.beta2 * v_ + (1.0 - options_.beta2) * g * g;
    const double t = static_cast<double>(steps_);
    const double m_hat = m_ / (1.0 - std::pow(options_.beta1, t));
    const double v_hat = v_ / (1.0 - std::pow(options_.beta2, t));
    step = options_.learning_rate * m_hat / (std::sqrt(v_hat) + options_.epsilon);
  }
  const double next = log_ - step;
  const double held = std::clamp(next, options_.min_log, options_.max_log);
  if (held != next) saturated_ = true;
  log_ = held;
}

void DualTemperature::restore(const State& state) {
  if (!std::isfinite(state.log_value) || !std::isfinite(state.m) || !std::isfinite(state.v) ||
      state.v < 0.0 || state.steps < 0) {
    throw Error("temperature restore: the saved state is not finite or not valid");
  }
  log_ = state.log_value;
  m_ = state.m;
  v_ = state.v;
  steps_ = state.steps;
  saturated_ = state.saturated;
}

double DualTemperature::value() const {
  return std::exp(log_);
}

void polyak_update(std::span<double> target, std::span<const double> source, double rate) {
  if (target.size() != source.size()) {
    throw UsageError("polyak update: target has " + std::to_string(target.size()) +
                     " entries, source " + std::to_string(source.size()));
  }
  if (!(rate > 0.0 && rate <= 1.0)) {
    throw UsageError("polyak rate = " + format_double(rate) + " is out of range; allowed: (0, 1]");
  }
  for (std::size_t i = 0; i < target.size(); ++i) target[i] += rate * (source[i] - target[i]);
}

}  // namespace maxinfo::core
