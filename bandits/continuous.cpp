#include "maxinfo/bandits/continuous.hpp"

#include <chrono>
#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/information_gain.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/gp/acquisition_optimizer.hpp"
#include "maxinfo/gp/likelihood.hpp"
#include "maxinfo/gp/pathwise_sample.hpp"
#include "maxinfo/gp/random_features.hpp"

namespace maxinfo::bandits {
namespace {

constexpr int kPathwiseFeatures = 1000;

// A schedule parameter of a spec, or null when the parameter is a keyword (auto, same).
std::unique_ptr<core::Schedule> schedule_or_null(const PolicySpec& spec, const std::string& key) {
  const YAML::Node n = spec.params[key];
  if (!n || (n.IsScalar() && (n.Scalar() == "auto" || n.Scalar() == "same"))) return nullptr;
  return core::make_schedule(n);
}

}  // namespace

RunTrace run_continuous_policy(const BanditSettings& s, const PolicySpec& spec,
                               const BanditInstance& inst, std::int64_t replicate) {
  const std::string& name = spec.name;
  const int d = inst.dim;
  const std::int64_t T = s.horizon;
  if (name == "boltzmann" || name == "boltzmann-maxinfo") {
    for (const char* key : {"tau", "lambda"}) {
      const YAML::Node n = spec.params[key];
      if (n && n.IsScalar() && n.Scalar() == "auto") {
        usage_fail("config key 'policy." + name + "." + key +
                   "' = auto: auto-tuned temperatures need a fixed arm set; in the continuous "
                   "mode give a schedule");
      }
    }
  }
  const auto rep = static_cast<std::uint64_t>(replicate);
  const std::uint64_t id = label_id(spec.label);
  core::Rng rng = core::make_rng(s.seed, {core::stream_id(core::StreamPurpose::policy), rep, id});
  const std::uint64_t refit_seed =
      core::derive_seed(s.seed, {core::stream_id(core::StreamPurpose::init), rep, id});

  gp::GaussianProcess model(s.model.gp);
  model.reserve(T);
  const Eigen::VectorXd lower = Eigen::VectorXd::Zero(d), upper = Eigen::VectorXd::Ones(d);
  gp::AcquisitionOptions acq;
  acq.global_evaluations = s.continuous_evaluations;
  acq.local_evaluations = 100;
  acq.relative_tolerance = 1e-8;
  const auto epsilon =
      spec.params["epsilon"]
          ? core::make_probability_schedule(spec.params["epsilon"], "policy." + name + ".epsilon")
          : nullptr;
  const auto tau = schedule_or_null(spec, "tau");
  const auto lambda = schedule_or_null(spec, "lambda");
  // delta is gp-ucb's (its default comes from the registry through spec.params).
  const double delta = name == "gp-ucb" ? spec.params["delta"].as<double>() : 0.0;
  const bool fixed_beta = spec.params["beta"] && spec.params["beta"].Scalar() != "srinivas";
  const double M = static_cast<double>(s.continuous_candidates);

  auto uniform_point = [&] {
    Eigen::VectorXd x(d);
    for (int j = 0; j < d; ++j) x[j] = core::uniform01(rng);
    return x;
  };
  // Maximisers of the posterior criteria over the box.
  auto maximize = [&](const gp::Objective& f) {
    return gp::maximize_in_box(f, lower, upper, acq).x;
  };
  auto mean_objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const gp::PointPosterior p = model.predict_point(x, g != nullptr);
    if (g) *g = p.mean_gradient;
    return p.mean;
  };
  auto variance_objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const gp::PointPosterior p = model.predict_point(x, g != nullptr);
    if (g) *g = p.variance_gradient;
    return p.latent_variance;
  };

  RunTrace tr;
  const auto n = static_cast<std::size_t>(T);
  tr.arm.assign(n, -1);
  tr.point.resize(n * static_cast<std::size_t>(d));
  tr.observation.resize(n);
  tr.regret.resize(n);
  tr.simple_regret.resize(n);
  tr.explored.resize(n);
  tr.epsilon.assign(n, std::nan(""));
  tr.tau.assign(n, std::nan(""));
  tr.lambda.assign(n, std::nan(""));
  tr.best_value = inst.best_value;
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t t = 1; t <= T; ++t) {
    const auto i = static_cast<std::size_t>(t - 1);
    Eigen::VectorXd x;
    bool explored = false;
    if (model.size() == 0) {
      x = uniform_point();  // no data: every criterion is flat
      explored = true;
    } else if (name == "greedy") {
      x = maximize(mean_objective);
    } else if (name == "eps-greedy" || name == "eps-maxinfo") {
      tr.epsilon[i] = epsilon->value(t, T);
      explored = core::uniform01(rng) < tr.epsilon[i];
      x = !explored              ? maximize(mean_objective)
          : name == "eps-greedy" ? uniform_point()
                                 : maximize(variance_objective);
    } else if (name == "max-variance") {
      x = maximize(variance_objective);
      explored = true;
    } else if (name == "gp-ucb") {
      const double beta = fixed_beta ? spec.params["beta"].as<double>()
                                     : srinivas_beta(M, static_cast<double>(t), delta);
      const double root = std::sqrt(beta);
      x = maximize([&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
        const gp::PointPosterior p = model.predict_point(z, g != nullptr);
        const double sd = std::sqrt(std::max(p.latent_variance, 1e-300));
        if (g) *g = p.mean_gradient + root * p.variance_gradient / (2 * sd);
        return p.mean + root * sd;
      });
    } else if (name == "gp-ts") {
      const gp::RandomFourierFeatures features(model.kernel(), kPathwiseFeatures, rng);
      const gp::PathwiseSample sample(model, features, rng);
      x = maximize([&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
        return sample.value_and_gradient(z, g);
      });
    } else if (name == "boltzmann" || name == "boltzmann-maxinfo") {
      const auto m = static_cast<Eigen::Index>(M);
      Eigen::MatrixXd cand(m, d);
      for (Eigen::Index k = 0; k < m; ++k) cand.row(k) = uniform_point().transpose();
      const gp::Prediction p = model.predict(cand);
      const double temperature = tau->value(t, T);
      tr.tau[i] = temperature;
      Eigen::VectorXd logits = p.mean;
      if (name == "boltzmann-maxinfo") {
        const double weight = lambda ? lambda->value(t, T) : temperature;  // 'same': eq. 7
        tr.lambda[i] = weight;
        for (Eigen::Index k = 0; k < m; ++k)
          logits[k] += weight * core::gaussian_information_gain(p.latent_variance[k],
                                                                model.noise_variance());
      }
      logits /= temperature;
      Eigen::VectorXd prob;
      const Eigen::Index k = sample_softmax(logits, prob, rng);
      x = cand.row(k).transpose();
      Eigen::Index top;
      p.mean.maxCoeff(&top);
      explored = k != top;
    } else {
      usage_fail("policy '" + name + "' has no continuous mode (it needs independent arms)");
    }
    const double f = inst.value_at(x);
    const double y = inst.observe_value(f, t);
    model.add(x, y);
    if (s.model.refit_every > 0 && model.size() % s.model.refit_every == 0) {
      model.set_hyperparameters(refit_hyperparameters(model.hyperparameters(), model.inputs(),
                                                      model.targets(), s.model, refit_seed));
    }
    // The recommendation: the observed point of largest posterior mean, μ(X_n) = y − σ² α.
    const Eigen::VectorXd mu_data = model.targets() - model.noise_variance() * model.alpha();
    Eigen::Index best;
    mu_data.maxCoeff(&best);
    const double f_rec = inst.value_at(model.inputs().row(best).transpose());
    for (int j = 0; j < d; ++j) tr.point[i * static_cast<std::size_t>(d) + j] = x[j];
    tr.observation[i] = y;
    tr.regret[i] = inst.best_value - f;
    tr.simple_regret[i] = inst.best_value - f_rec;
    tr.explored[i] = explored ? 1 : 0;
  }
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

}  // namespace maxinfo::bandits
