#include "maxinfo/bandits/domain.hpp"

#include <algorithm>
#include <cmath>

#include "maxinfo/core/argmax.hpp"
#include "maxinfo/core/information_gain.hpp"
#include "maxinfo/gp/pathwise_sample.hpp"
#include "maxinfo/gp/random_features.hpp"

namespace maxinfo::bandits {
namespace {

Eigen::Index argmax_tie(const Eigen::VectorXd& scores, core::Rng& rng) {
  return static_cast<Eigen::Index>(
      core::argmax_random_tie(scores.data(), static_cast<std::size_t>(scores.size()), rng));
}

}  // namespace

// ------------------------------------------------------------------------------------- arms

Choice ArmDomain::greedy(core::Rng& rng) {
  return argmax_tie(belief_->mean(), rng);
}

Choice ArmDomain::most_informative(core::Rng& rng) {
  return argmax_tie(belief_->information_gain(), rng);
}

Choice ArmDomain::most_uncertain(core::Rng& rng) {
  return argmax_tie(belief_->variance(), rng);
}

Choice ArmDomain::uniform(core::Rng& rng) {
  return static_cast<Choice>(
      core::uniform_index(rng, static_cast<std::size_t>(belief_->num_arms())));
}

Choice ArmDomain::upper_confidence(double beta, core::Rng& rng) {
  score_ = belief_->mean().array() + std::sqrt(beta) * belief_->variance().array().sqrt();
  return argmax_tie(score_, rng);
}

Choice ArmDomain::thompson(core::Rng& rng) {
  belief_->sample(rng, score_);
  return argmax_tie(score_, rng);
}

Eigen::Index ArmDomain::recommend() const {
  Eigen::Index best;
  belief_->mean().maxCoeff(&best);
  return best;
}

// -------------------------------------------------------------------------------------- box

BoxDomain::BoxDomain(const BoxOptions& options, const ModelSettings& model, std::uint64_t seed,
                     std::int64_t horizon)
    : options_(options),
      settings_(model),
      seed_(seed),
      model_(model.gp),
      lower_(Eigen::VectorXd::Zero(options.dim)),
      upper_(Eigen::VectorXd::Ones(options.dim)) {
  model_.reserve(horizon);
  acquisition_.global_evaluations = options.global_evaluations;
  acquisition_.local_evaluations = options.local_evaluations;
  acquisition_.relative_tolerance = options.relative_tolerance;
}

Choice BoxDomain::maximize(const gp::Objective& f) {
  chosen_ = gp::maximize_in_box(f, lower_, upper_, acquisition_).x;
  return 0;
}

Choice BoxDomain::greedy(core::Rng&) {
  return maximize([&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const gp::PointPosterior p = model_.predict_point(x, g != nullptr);
    if (g) *g = p.mean_gradient;
    return p.mean;
  });
}

// I(y_x; f | D) = ½ log(1 + σ²(x)/σ_n²) is increasing in σ²(x): the same maximiser.
Choice BoxDomain::most_informative(core::Rng& rng) {
  return most_uncertain(rng);
}

Choice BoxDomain::most_uncertain(core::Rng&) {
  return maximize([&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const gp::PointPosterior p = model_.predict_point(x, g != nullptr);
    if (g) *g = p.variance_gradient;
    return p.latent_variance;
  });
}

Choice BoxDomain::uniform(core::Rng& rng) {
  chosen_.resize(options_.dim);
  for (int j = 0; j < options_.dim; ++j) chosen_[j] = core::uniform01(rng);
  return 0;
}

Choice BoxDomain::upper_confidence(double beta, core::Rng&) {
  const double root = std::sqrt(beta);
  return maximize([&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
    const gp::PointPosterior p = model_.predict_point(z, g != nullptr);
    const double sd = std::sqrt(std::max(p.latent_variance, 1e-300));
    if (g) *g = p.mean_gradient + root * p.variance_gradient / (2 * sd);
    return p.mean + root * sd;
  });
}

Choice BoxDomain::thompson(core::Rng& rng) {
  const gp::RandomFourierFeatures features(model_.kernel(), options_.pathwise_features, rng);
  const gp::PathwiseSample sample(model_, features, rng);
  return maximize([&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
    return sample.value_and_gradient(z, g);
  });
}

const Eigen::VectorXd& BoxDomain::candidates(core::Rng& rng) {
  const auto m = static_cast<Eigen::Index>(options_.candidates);
  candidates_.resize(m, options_.dim);
  for (Eigen::Index k = 0; k < m; ++k)  // row by row: one point's coordinates, then the next
    for (int j = 0; j < options_.dim; ++j) candidates_(k, j) = core::uniform01(rng);
  gp::Prediction p = model_.predict(candidates_);
  candidate_mean_ = std::move(p.mean);
  candidate_variance_ = std::move(p.latent_variance);
  candidate_gain_.resize(0);
  return candidate_mean_;
}

const Eigen::VectorXd& BoxDomain::candidate_gain() {
  if (candidate_gain_.size() != candidate_variance_.size()) {
    candidate_gain_.resize(candidate_variance_.size());
    for (Eigen::Index k = 0; k < candidate_variance_.size(); ++k)
      candidate_gain_[k] =
          core::gaussian_information_gain(candidate_variance_[k], model_.noise_variance());
  }
  return candidate_gain_;
}

Choice BoxDomain::pick(Eigen::Index k) {
  chosen_ = candidates_.row(k).transpose();
  return 0;
}

void BoxDomain::observe(Choice, double y) {
  model_.add(chosen_, y);
  if (settings_.refit_every > 0 && model_.size() % settings_.refit_every == 0) {
    model_.set_hyperparameters(refit_hyperparameters(model_.hyperparameters(), model_.inputs(),
                                                     model_.targets(), settings_, seed_));
  }
}

Eigen::VectorXd BoxDomain::recommend() const {
  const Eigen::VectorXd mu_data = model_.targets() - model_.noise_variance() * model_.alpha();
  Eigen::Index best;
  mu_data.maxCoeff(&best);
  return model_.inputs().row(best).transpose();
}

}  // namespace maxinfo::bandits
