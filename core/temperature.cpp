#include "maxinfo/core/temperature.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::core {
namespace {

void require(bool ok, const std::string& key, double value, const std::string& range) {
  if (!ok || std::isnan(value)) {
    throw UsageError("temperature '" + key + "' = " + format_double(value) +
                     " is out of range; allowed: " + range);
  }
}

double read_number(const YAML::Node& v, const std::string& key) {
  const std::optional<double> x = v.IsScalar() ? parse_double(v.Scalar()) : std::nullopt;
  if (!x)
    throw UsageError("temperature '" + key + "': '" + (v.IsScalar() ? v.Scalar() : "?") +
                     "' is not a number");
  return *x;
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

DualTemperatureOptions dual_temperature_options(const YAML::Node& node) {
  DualTemperatureOptions o;
  if (!node.IsDefined() || node.IsNull()) return o;
  if (!node.IsMap())
    throw UsageError("temperature settings must be a map {initial, learning_rate, optimizer, ...}");
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "initial")
      o.initial = read_number(v, key);
    else if (key == "learning_rate")
      o.learning_rate = read_number(v, key);
    else if (key == "beta1")
      o.beta1 = read_number(v, key);
    else if (key == "beta2")
      o.beta2 = read_number(v, key);
    else if (key == "epsilon")
      o.epsilon = read_number(v, key);
    else if (key == "optimizer") {
      const std::string name = v.IsScalar() ? v.Scalar() : "";
      if (name == "adam")
        o.optimizer = DualOptimizer::adam;
      else if (name == "sgd")
        o.optimizer = DualOptimizer::sgd;
      else
        throw UsageError("temperature 'optimizer' = '" + name + "'; allowed: adam, sgd");
    } else {
      throw UsageError("temperature: unknown key '" + key +
                       "'; allowed: initial, learning_rate, optimizer, beta1, beta2, epsilon");
    }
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
