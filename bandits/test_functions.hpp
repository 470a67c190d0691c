// Benchmark objectives for the GP bandit, rescaled to the unit cube and negated to be MAXIMISED.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace maxinfo::bandits {

/// Negated Branin–Hoo on [0,1]²: u maps affinely to x1 ∈ [−5, 10], x2 ∈ [0, 15]; max −5/(4π).
double branin(const Eigen::Ref<const Eigen::VectorXd>& u);
/// Negated Hartmann-3 on [0,1]³ (its usual domain already); max ≈ 3.86278.
double hartmann3(const Eigen::Ref<const Eigen::VectorXd>& u);
/// Negated Hartmann-6 on [0,1]⁶ (its usual domain already); max ≈ 3.32237.
double hartmann6(const Eigen::Ref<const Eigen::VectorXd>& u);
/// Negated Ackley (a = 20, b = 0.2, c = 2π) in any d ≥ 1: u maps to [−32.768, 32.768]^d; max 0.
double ackley(const Eigen::Ref<const Eigen::VectorXd>& u);

/// One benchmark objective: name, dimension, value on [0,1]^d, known maximum and a maximiser.
struct TestFunction {
  /// f on [0,1]^d, without checks.
  using ValueFn = double (*)(const Eigen::Ref<const Eigen::VectorXd>&);

  /// The registry name, e.g. "branin".
  std::string name{};
  int dim = 0;             // 0 = any dimension d >= 1
  double max_value = 0.0;  // sup over [0,1]^d (never below the value at maximiser())
  /// The raw function behind value() (no dimension or domain check).
  ValueFn fn = nullptr;
  /// One maximiser for dimension d (already resolved), or nullptr when none is known.
  using MaximiserFn = Eigen::VectorXd (*)(int d);
  MaximiserFn argmax = nullptr;
  /// One line for `maxinfo list problems`.
  std::string description{};

  /// f(u) for u in [0,1]^d; throws UsageError on a wrong dimension or u outside the cube.
  double value(const Eigen::Ref<const Eigen::VectorXd>& u) const;
  /// One maximiser in unit coordinates; d is required (>= 1) when dim == 0, else 0 or dim.
  Eigen::VectorXd maximiser(int d = 0) const;
  /// The dimension to use: dim itself, or d when dim == 0; throws UsageError when d does not fit.
  int resolve_dim(int d) const;
};

/// Adds an objective as a bandit problem: `problem.name: NAME` then runs on random, grid or file
/// arms and in the continuous mode, with its regret against max_value (call it from a static
/// initialiser of its file). Error (the program's mistake: exit 1) when the name is empty or
/// taken (test functions and the problem families share one namespace), fn is null, or dim < 0.
/// Returns true.
bool register_test_function(TestFunction f);
/// The registry entry of a test function ("branin", "hartmann3", "hartmann6", "ackley" or a
/// registered one); an unknown name throws core::Registry's UsageError ("unknown test function
/// 'x'; did you mean 'y'? known: ...").
TestFunction test_function(const std::string& name);
/// The registry entry of a test function, or nullptr when no test function has that name.
const TestFunction* find_test_function(const std::string& name);
/// Every registered name: the built-in four first, then in registration order.
std::vector<std::string> test_function_names();

}  // namespace maxinfo::bandits
