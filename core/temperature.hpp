// Automatic temperature tuning shared by every module: dual descent on a log-temperature.
//
// SAC tunes its entropy weight α by descending log α · (H − H̄) (H the policy entropy, H̄ its
// target); MaxInfoSAC tunes its information weight β by descending log β · (IG_π − IG_π̄)
// (π̄ a Polyak-averaged target policy); the Boltzmann-MaxInfo bandit tunes τ and λ the same way
// (docs/theory.md §2, §5). All of them are one rule: log T ← log T − step(measured − target).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include <yaml-cpp/yaml.h>

namespace maxinfo::core {

/// The step rule applied to the scalar gradient: plain SGD, or Adam as in the official code.
enum class DualOptimizer { sgd, adam };

/// Settings of a tuned temperature; every field is validated by DualTemperature's constructor.
struct DualTemperatureOptions {
  double initial = 1.0;         // T at the start, > 0
  double learning_rate = 3e-4;  // > 0 (the paper's Adam learning rate)
  /// The step rule; Adam by default, as in the paper's code.
  DualOptimizer optimizer = DualOptimizer::adam;
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;  // Adam's, as in PyTorch / optax
  double min_log = -30.0, max_log = 30.0;  // log T is kept finite; reaching a bound is reported
};

/// Reads {initial, learning_rate, optimizer: adam|sgd, beta1, beta2, epsilon} (every key optional)
/// through core::OptionsReader; an unknown key or a bad value throws UsageError
/// "config key 'WHERE.KEY': expected ..., got 'V'" (where: the node's dotted config key).
DualTemperatureOptions dual_temperature_options(const YAML::Node& node,
                                                const std::string& where = "tuner");

/// A positive temperature T = exp(θ) tuned by dual descent on θ = log T.
class DualTemperature {
 public:
  /// Starts at options.initial; throws UsageError on invalid options.
  explicit DualTemperature(const DualTemperatureOptions& options = {});

  /// One step on the loss θ · (measured − target): θ ← θ − step(measured − target).
  /// With measured = entropy and target = H̄ this is SAC's α rule; with measured = IG under the
  /// current policy and target = IG under the Polyak target policy it is MaxInfoSAC's β rule.
  /// A non-finite measured or target throws Error (it would poison T for the rest of the run).
  void update(double measured, double target);

  /// The current temperature T = exp(log_value()).
  double value() const;  // T
  /// The log-temperature θ.
  double log_value() const { return log_; }  // θ = log T
  /// The number of update() calls so far.
  std::int64_t steps() const { return steps_; }
  /// Whether θ has been held at min_log or max_log (the dual problem had no interior solution).
  bool saturated() const { return saturated_; }
  /// The options the tuner was built with.
  const DualTemperatureOptions& options() const { return options_; }

  /// Everything update() changes, for checkpoints: restore(state()) resumes bit-identically.
  struct State {
    /// θ, and Adam's first and second moment estimates.
    double log_value = 0.0, m = 0.0, v = 0.0;
    /// The number of update() calls so far.
    std::int64_t steps = 0;
    /// Whether θ has been held at min_log or max_log.
    bool saturated = false;
  };
  /// The tuner's current state.
  State state() const { return {log_, m_, v_, steps_, saturated_}; }
  /// Restores a state() taken from a tuner with the same options; a non-finite value throws Error.
  void restore(const State& state);

 private:
  DualTemperatureOptions options_;
  double log_;
  double m_ = 0.0, v_ = 0.0;  // Adam moments
  std::int64_t steps_ = 0;
  bool saturated_ = false;
};

/// Polyak averaging toward `source`: target ← (1 − rate)·target + rate·source, elementwise.
/// rate must lie in (0, 1]; sizes must match (UsageError otherwise).
void polyak_update(std::span<double> target, std::span<const double> source, double rate);

}  // namespace maxinfo::core
