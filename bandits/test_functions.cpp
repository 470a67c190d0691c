#include "maxinfo/bandits/test_functions.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "maxinfo/bandits/problem.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/registry.hpp"

namespace maxinfo::bandits {
namespace {

constexpr double kPi = std::numbers::pi;

// Every objective accepts only points of the unit cube: a point outside it means the caller
// forgot the rescaling, which silently wrong values would hide.
void check_unit_point(const char* name, const Eigen::Ref<const Eigen::VectorXd>& u,
                      int expected_dim) {
  if (expected_dim > 0 && u.size() != expected_dim) {
    throw UsageError(std::string(name) + ": expects a point of dimension " +
                     std::to_string(expected_dim) + ", got dimension " + std::to_string(u.size()));
  }
  if (u.size() < 1) throw UsageError(std::string(name) + ": expects dimension >= 1, got 0");
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    if (!(u[j] >= 0.0 && u[j] <= 1.0)) {
      throw UsageError(std::string(name) + ": coordinate " + std::to_string(j) + " is " +
                       core::format_double(u[j]) + "; points must lie in [0, 1]");
    }
  }
}

// Hartmann family: h(x) = Σ_i α_i exp(−Σ_j A_ij (x_j − P_ij)²), the negation of the usual form.
template <int D>
double hartmann_sum(const double (&A)[4][D], const double (&P)[4][D],
                    const Eigen::Ref<const Eigen::VectorXd>& x) {
  constexpr double alpha[4] = {1.0, 1.2, 3.0, 3.2};
  double total = 0.0;
  for (int i = 0; i < 4; ++i) {
    double inner = 0.0;
    for (int j = 0; j < D; ++j) {
      const double diff = x[j] - P[i][j];
      inner += A[i][j] * diff * diff;
    }
    total += alpha[i] * std::exp(-inner);
  }
  return total;
}

}  // namespace

double branin(const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_unit_point("branin", u, 2);
  const double x1 = -5.0 + 15.0 * u[0];
  const double x2 = 15.0 * u[1];
  const double b = 5.1 / (4.0 * kPi * kPi);
  const double c = 5.0 / kPi;
  const double t = 1.0 / (8.0 * kPi);
  const double q = x2 - b * x1 * x1 + c * x1 - 6.0;
  return -(q * q + 10.0 * (1.0 - t) * std::cos(x1) + 10.0);
}

double hartmann3(const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_unit_point("hartmann3", u, 3);
  constexpr double A[4][3] = {
      {3.0, 10.0, 30.0}, {0.1, 10.0, 35.0}, {3.0, 10.0, 30.0}, {0.1, 10.0, 35.0}};
  constexpr double P[4][3] = {{0.3689, 0.1170, 0.2673},
                              {0.4699, 0.4387, 0.7470},
                              {0.1091, 0.8732, 0.5547},
                              {0.0381, 0.5743, 0.8828}};
  return hartmann_sum<3>(A, P, u);
}

double hartmann6(const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_unit_point("hartmann6", u, 6);
  constexpr double A[4][6] = {{10.0, 3.0, 17.0, 3.5, 1.7, 8.0},
                              {0.05, 10.0, 17.0, 0.1, 8.0, 14.0},
                              {3.0, 3.5, 1.7, 10.0, 17.0, 8.0},
                              {17.0, 8.0, 0.05, 10.0, 0.1, 14.0}};
  constexpr double P[4][6] = {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
                              {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
                              {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
                              {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}};
  return hartmann_sum<6>(A, P, u);
}

double ackley(const Eigen::Ref<const Eigen::VectorXd>& u) {
  check_unit_point("ackley", u, 0);
  constexpr double a = 20.0;
  constexpr double b = 0.2;
  constexpr double c = 2.0 * kPi;
  constexpr double half_width = 32.768;
  const double d = static_cast<double>(u.size());
  double sum_sq = 0.0;
  double sum_cos = 0.0;
  for (Eigen::Index j = 0; j < u.size(); ++j) {
    const double x = half_width * (2.0 * u[j] - 1.0);
    sum_sq += x * x;
    sum_cos += std::cos(c * x);
  }
  return a * std::exp(-b * std::sqrt(sum_sq / d)) + std::exp(sum_cos / d) - a - std::numbers::e;
}

double TestFunction::value(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  if (fn == nullptr) throw UsageError("test function '" + name + "' has no value function");
  return fn(u);
}

int TestFunction::resolve_dim(int d) const {
  if (dim == 0) {
    if (d < 1) {
      throw UsageError("test function '" + name +
                       "' works in any dimension d >= 1; got d = " + std::to_string(d));
    }
    return d;
  }
  if (d != 0 && d != dim) {
    throw UsageError("test function '" + name + "' has dimension " + std::to_string(dim) +
                     ", got d = " + std::to_string(d));
  }
  return dim;
}

Eigen::VectorXd TestFunction::maximiser(int d) const {
  const int n = resolve_dim(d);
  if (argmax == nullptr) throw UsageError("test function '" + name + "' has no known maximiser");
  return argmax(n);
}

namespace {

// The built-in four, in the order `maxinfo list problems` prints them. max_value: the supremum
// found by polishing the published optimum (pattern search to 1e-13), rounded UP in the 14th
// digit so that no point of the cube exceeds it; the published minimisers are rounded, so their
// values sit just below it.
std::vector<TestFunction> builtin_test_functions() {
  return {
      {.name = "branin",
       .dim = 2,
       .max_value = -5.0 / (4.0 * kPi),
       .fn = &branin,
       .argmax = [](int) -> Eigen::VectorXd {
         return Eigen::Vector2d((kPi + 5.0) / 15.0, 2.275 / 15.0);
       },
       .description = "negated Branin-Hoo rescaled to [0,1]^2 (max -0.397887)"},
      {.name = "hartmann3",
       .dim = 3,
       .max_value = 3.8627797873327,
       .fn = &hartmann3,
       .argmax = [](int) -> Eigen::VectorXd {
         return Eigen::Vector3d(0.114614, 0.555649, 0.852547);
       },
       .description = "negated Hartmann-3 on [0,1]^3 (max 3.86278)"},
      {.name = "hartmann6",
       .dim = 6,
       .max_value = 3.3223680114156,
       .fn = &hartmann6,
       .argmax = [](int) -> Eigen::VectorXd {
         Eigen::VectorXd x(6);
         x << 0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573;
         return x;
       },
       .description = "negated Hartmann-6 on [0,1]^6 (max 3.32237)"},
      {.name = "ackley",
       .dim = 0,
       .max_value = 0.0,
       .fn = &ackley,
       .argmax = [](int d) -> Eigen::VectorXd { return Eigen::VectorXd::Constant(d, 0.5); },
       .description = "negated Ackley rescaled to [0,1]^d (max 0)"},
  };
}

// Built in on first use (a function-local static), so a test function registered from another
// file's static initialiser finds the built-in four in place whatever the initialisation order.
core::Registry<TestFunction>& registry() {
  static core::Registry<TestFunction> all(
      "test function", [](const TestFunction& f) -> const std::string& { return f.name; },
      builtin_test_functions());
  return all;
}

}  // namespace

bool register_test_function(TestFunction f) {
  // A bad entry is the program's mistake, as a duplicate is in the Registry: Error (exit 1).
  if (f.fn == nullptr) fail("registering a test function: '" + f.name + "' has no fn");
  if (f.dim < 0) fail("registering a test function: '" + f.name + "' has dim < 0");
  // Test functions and the problem families share `problem.name`: a family's name is taken.
  for (const ProblemFamily& family : problem_families()) {
    if (f.name == family.name) {
      fail("registering a test function: a problem family named '" + f.name +
           "' is already registered");
    }
  }
  registry().add(std::move(f));
  return true;
}

std::vector<std::string> test_function_names() {
  return registry().names();
}

const TestFunction* find_test_function(const std::string& name) {
  return registry().find(name);
}

TestFunction test_function(const std::string& name) {
  return registry().get(name);
}

}  // namespace maxinfo::bandits
