// ε-MaxInfo on your own objective: a GP bandit over 200 points of [0, 1] (docs/theory.md §2).
#include <cmath>
#include <cstdio>

#include <maxinfo/bandits/belief.hpp>
#include <maxinfo/bandits/policy.hpp>
#include <maxinfo/bandits/runner.hpp>
#include <maxinfo/core/rng.hpp>
#include <maxinfo/core/schedule.hpp>

// Replace with your function; observations get N(0, 0.1²) noise below.
double objective(double x) {
  return std::sin(3.0 * M_PI * x) * std::exp(-x);
}

int main() {
  namespace mb = maxinfo::bandits;
  const std::int64_t horizon = 150;
  mb::BanditInstance arms;  // the candidate points and f there (for the regret)
  arms.arms = Eigen::VectorXd::LinSpaced(200, 0.0, 1.0);
  arms.values = arms.arms.col(0).unaryExpr([](double x) { return objective(x); });
  arms.best_value = arms.values.maxCoeff(&arms.best_arm);

  mb::EpsilonOptions options;  // ε_t = t^(−1/3), the default of `maxinfo bandit`
  options.epsilon = maxinfo::core::power_schedule(1.0, 1.0 / 3.0);
  mb::EpsMaxInfo policy(options);
  mb::ModelSettings model;  // the learner's GP: RBF, lengthscale 0.2, noise variance 0.01
  model.gp.kernel = maxinfo::gp::Kernel::isotropic(maxinfo::gp::KernelType::rbf, 1, 0.2, 1.0);
  mb::ArmDomain domain(mb::make_belief(arms, model, 1, horizon));

  maxinfo::core::Rng rng(7);
  double regret = 0.0;
  for (std::int64_t t = 1; t <= horizon; ++t) {
    const Eigen::Index a = policy.select(domain, t, horizon, rng);
    domain.observe(a, objective(arms.arms(a, 0)) + 0.1 * maxinfo::core::standard_normal(rng));
    regret += arms.best_value - arms.values(a);
  }
  const Eigen::Index best = domain.recommend();
  const double simple = arms.best_value - arms.values(best);
  std::printf("cumulative regret %.3f, recommended x = %.3f (best %.3f), simple regret %.4f\n",
              regret, arms.arms(best, 0), arms.arms(arms.best_arm, 0), simple);
  return simple < 0.05 ? 0 : 1;  // a working ε-MaxInfo finds the maximum within 150 steps
}
