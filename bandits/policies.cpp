// Every bandit policy, top to bottom: the rules (one small class each, choosing from a Domain so
// that each is written once for arm sets and the box), then one registry entry per policy (its
// description, the parse of its typed options, its maker) and the registry functions, on one
// core::Registry.
#include <algorithm>
#include <cmath>
#include <deque>
#include <set>

#include "maxinfo/bandits/policy.hpp"
#include "maxinfo/core/argmax.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/temperature.hpp"

namespace maxinfo::bandits {

// Shared helpers.

Eigen::Index argmax_random_tie(const Eigen::Ref<const Eigen::VectorXd>& scores, core::Rng& rng) {
  return static_cast<Eigen::Index>(
      core::argmax_random_tie(scores.data(), static_cast<std::size_t>(scores.size()), rng));
}

std::pair<double, double> ids_mixture(double gap_a, double gain_a, double gap_b, double gain_b) {
  // ratio(p) = (Δ_b + p dΔ)² / (I_b + p dI); its stationary point solves 2 dΔ G = D dI.
  auto ratio = [&](double p) {
    const double D = gap_b + p * (gap_a - gap_b), G = gain_b + p * (gain_a - gain_b);
    if (G <= 0) return D <= 0 ? 0.0 : std::numeric_limits<double>::infinity();
    return D * D / G;
  };
  const double dD = gap_a - gap_b, dG = gain_a - gain_b;
  double best_p = 1.0, best = ratio(1.0);
  if (const double r0 = ratio(0.0); r0 < best) {
    best = r0;
    best_p = 0.0;
  }
  if (dD != 0 && dG != 0) {
    const double p = (gap_b * dG - 2 * dD * gain_b) / (dD * dG);
    if (p > 0 && p < 1 && ratio(p) < best) {
      best = ratio(p);
      best_p = p;
    }
  }
  return {best_p, best};
}

double bernoulli_kl(double p, double q) {
  constexpr double eps = 1e-15;
  p = std::clamp(p, eps, 1 - eps);  // kl is continuous at the ends; this avoids 0·log 0
  q = std::clamp(q, eps, 1 - eps);
  return p * std::log(p / q) + (1 - p) * std::log((1 - p) / (1 - q));
}

namespace {

// The root of kl(p, ·) = level from the bracket [lo, hi] as bernoulli_kl_ucb_solve documents it,
// with kl(p, q) given by kl_at(q), and kl at the returned q when it was evaluated there.
struct KlRoot {
  double q, kl;
  bool has_kl;  // kl = kl(p, q); false when q was not evaluated (level <= 0, or no convergence)
};

template <class KlAt>
KlRoot kl_root(const KlAt& kl_at, double p, double level, double lo, double hi) {
  if (level <= 0) return {p, 0.0, false};
  hi = std::min(hi, 1.0 - 1e-15);
  const double kl_hi = kl_at(hi);
  if (kl_hi <= level) return {hi >= 1.0 - 1e-15 ? 1.0 : hi, kl_hi, true};
  lo = std::max(lo, p);
  // kl(p, ·) is convex and increasing on [p, 1): Newton from above, safeguarded by bisection
  // on the bracket [lo, hi] (near q = 1 the slope is huge and Newton alone crawls).
  double q = hi, k = kl_hi, previous = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i) {
    if (i > 0) k = kl_at(q);
    const double g = k - level;
    if (std::abs(g) <= 1e-13 * std::max(1.0, level) || hi - lo <= 1e-13) return {q, k, true};
    (g > 0 ? hi : lo) = q;
    const double slope = (q - p) / (q * (1 - q));
    double next = slope > 0 ? q - g / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi) || std::abs(g) > 0.5 * previous) next = 0.5 * (lo + hi);
    previous = std::abs(g);
    q = next;
  }
  return {q, 0.0, false};
}

// Margin of the branch and bound in q: brackets closer than this are resolved by exact solves,
// far above the solver's round-off and tolerance in q.
constexpr double kKlMargin = 1e-9;

// Log-free upper bounds of the root of kl(p, q) = level, q ≥ p: from
// kl(p, q) = ∫_p^q (q − x)/(x(1 − x)) dx ≥ (q − p)² / (2 max_[p,q] x(1 − x)); the max is
// p(1 − p) for p ≥ 1/2, q(1 − q) when q ≤ 1/2, and 1/4 (Pinsker) always.
double kl_cap(double p, double level) {
  const double pinsker = p + std::sqrt(level / 2.0);
  double cap = pinsker;
  if (p >= 0.5) {
    cap = p + std::sqrt(2.0 * p * (1.0 - p) * level);
  } else {
    // the larger root of (q − p)² = 2 level q(1 − q); a bound when it is at most 1/2
    const double b = p + level, a = 1.0 + 2.0 * level;
    const double r = (b + std::sqrt(b * b - a * p * p)) / a;
    if (r <= 0.5) cap = r;
  }
  return std::min(1.0, std::min(cap, pinsker) + 1e-12);  // + round-off: a cap must not undershoot
}

// Every arm's level bound / n and bracket from its reference point, in one vectorised pass:
// kl(p, ·) convex and increasing, so q_ref lies below the root when kl_ref <= level (and stays
// below at higher levels: known_lo), and one Newton step from q_ref overshoots the root from
// either side.
void tangent_brackets(std::size_t K, double bound, const double* __restrict q_ref,
                      const double* __restrict kl_ref, const double* __restrict slope_inv,
                      const double* __restrict inv_n, double* __restrict known_lo,
                      double* __restrict level, double* __restrict lo, double* __restrict hi) {
  for (std::size_t i = 0; i < K; ++i) {
    const double l = bound * inv_n[i], g = kl_ref[i] - l;
    const double below = g <= 0 ? std::max(known_lo[i], q_ref[i]) : known_lo[i];
    level[i] = l;
    known_lo[i] = lo[i] = below;
    hi[i] = std::min(1.0, q_ref[i] - g * slope_inv[i]);
  }
}

}  // namespace

double bernoulli_kl_ucb_solve(double p, double level, double lo, double hi) {
  return kl_root([p](double q) { return bernoulli_kl(p, q); }, p, level, lo, hi).q;
}

double bernoulli_kl_ucb_index(double p, double n, double bound) {
  const double level = bound / n;  // find q ≥ p with kl(p, q) = level
  // Pinsker (kl ≥ 2(q − p)²) caps the root at p + sqrt(level / 2).
  return bernoulli_kl_ucb_solve(p, level, p,
                                std::min(1.0, p + std::sqrt(std::max(level, 0.0) / 2.0)));
}

double KlUcbArgmax::kl(std::size_t i, double q) const {
  // bernoulli_kl(p, q) with p's terms once per count: both clamped to [1e-15, 1 − 1e-15]
  ++evaluations_;
  q = std::clamp(q, 1e-15, 1 - 1e-15);
  return entropy_[i] - pc_[i] * std::log(q) - omp_[i] * std::log(1 - q);
}

void KlUcbArgmax::refresh(std::size_t i, std::int64_t count, double sum) {
  // New counts, new p: the old reference point becomes a warm start for the new root.
  if (!saturated_[i] && q_ref_[i] > p_[i]) hint_[i] = q_ref_[i];
  if (count_[i] > 0 && (saturated_[i] || q_ref_[i] > p_[i])) no_ref_.push_back(i);
  count_[i] = count;
  inv_n_[i] = 1.0 / static_cast<double>(count);
  p_[i] = sum / static_cast<double>(count);
  pc_[i] = std::clamp(p_[i], 1e-15, 1 - 1e-15);
  omp_[i] = 1 - pc_[i];
  entropy_[i] = pc_[i] * std::log(pc_[i]) + omp_[i] * std::log(omp_[i]);
  q_ref_[i] = known_lo_[i] = p_[i];
  kl_ref_[i] = slope_inv_[i] = 0.0;
  saturated_[i] = 0;
}

void KlUcbArgmax::set_reference(std::size_t i, double q, double kl_q) {
  const double p = p_[i];
  const bool had_one = saturated_[i] || q_ref_[i] > p;
  if (q >= 1.0) {
    saturated_[i] = 1;  // kl(p, 1 − 1e-15) ≤ level: so at every higher level
    q_ref_[i] = 1.0;
    kl_ref_[i] = -1e300;
    slope_inv_[i] = 0.0;
  } else if (q - p > 1e-6 * q * (1 - q)) {
    // (closer to p, the tangent step would amplify kl's round-off past the 1e-9 margin)
    q_ref_[i] = q;
    kl_ref_[i] = kl_q;
    slope_inv_[i] = q * (1 - q) / (q - p);
  } else {
    return;
  }
  if (!had_one) no_ref_.erase(std::find(no_ref_.begin(), no_ref_.end(), i));
}

void KlUcbArgmax::solve(std::size_t i) {
  solved_[i] = 1;
  if (saturated_[i]) {
    q_[i] = 1.0;
    return;
  }
  const KlRoot r = kl_root([&](double q) { return kl(i, q); }, p_[i], level_[i], lo_[i], hi_[i]);
  q_[i] = r.q;
  if (r.q >= 1.0 || r.has_kl) set_reference(i, r.q, r.kl);
}

// Its loops are sensitive to code placement: the same machine code starting 16 bytes past a
// 64-byte boundary ran measurably slower per kl-ucb step (docs/performance.md, "Library").
[[gnu::aligned(64)]] Eigen::Index KlUcbArgmax::select(const std::vector<std::int64_t>& counts,
                                                      const Eigen::VectorXd& sums, double bound) {
  const std::size_t K = counts.size();
  if (count_.size() != K) {
    count_.assign(K, 0);
    for (auto* v : {&inv_n_, &p_, &pc_, &omp_, &entropy_, &q_ref_, &kl_ref_, &slope_inv_,
                    &known_lo_, &level_, &lo_, &hi_, &q_})
      v->assign(K, 0.0);
    hint_.assign(K, -1.0);
    saturated_.assign(K, 0);
    solved_.assign(K, 0);
    no_ref_.clear();
    for (std::size_t i = 0; i < K; ++i) no_ref_.push_back(i);
  }
  if (bound < last_bound_) {
    // Lower bounds and saturation hold for growing bounds only (kl-ucb's log t grows).
    for (std::size_t i = 0; i < K; ++i) {
      known_lo_[i] = p_[i];
      if (saturated_[i]) {
        saturated_[i] = 0;
        q_ref_[i] = p_[i];
        kl_ref_[i] = slope_inv_[i] = 0.0;
        no_ref_.push_back(i);
      }
    }
  }
  last_bound_ = bound;
  for (std::size_t i = 0; i < K; ++i)
    if (count_[i] != counts[i]) refresh(i, counts[i], sums[static_cast<Eigen::Index>(i)]);
  // Every arm's bracket from its reference point (one Newton step: an upper bound either side).
  tangent_brackets(K, bound, q_ref_.data(), kl_ref_.data(), slope_inv_.data(), inv_n_.data(),
                   known_lo_.data(), level_.data(), lo_.data(), hi_.data());
  double* level = level_.data();
  double* lo = lo_.data();
  double* hi = hi_.data();
  double* known_lo = known_lo_.data();
  for (const std::size_t i : no_ref_) hi[i] = kl_cap(p_[i], level[i]);
  // Only arms whose cap reaches the highest lower bound can be the argmax.
  const auto index_k = static_cast<Eigen::Index>(K);
  const double floor = Eigen::Map<const Eigen::ArrayXd>(lo, index_k).maxCoeff() - kKlMargin;
  candidates_.resize(K);
  std::size_t n = 0;
  for (std::size_t i = 0; i < K; ++i) {  // branch-free: which arms pass is unpredictable
    candidates_[n] = i;
    n += hi[i] >= floor ? 1 : 0;
  }
  candidates_.resize(n);
  for (const std::size_t i : candidates_) solved_[i] = 0;
  // Branch and bound on their brackets.
  Eigen::Index best = -1;
  double best_q = -std::numeric_limits<double>::infinity();
  for (;;) {
    // the unsolved candidate with the highest cap (first on ties), and the others' highest cap
    std::size_t top = K;
    double others = -std::numeric_limits<double>::infinity();
    for (const std::size_t i : candidates_) {
      if (solved_[i]) continue;
      if (top == K || hi[i] > hi[top]) {
        if (top != K) others = std::max(others, hi[top]);
        top = i;
      } else {
        others = std::max(others, hi[i]);
      }
    }
    if (top == K) break;
    if (best >= 0 && hi[top] < best_q - kKlMargin) break;  // no unsolved arm can reach the best
    if (lo[top] - kKlMargin > std::max(others, best_q)) return static_cast<Eigen::Index>(top);
    const double h = hint_[top];
    hint_[top] = -1.0;
    if (h > p_[top] && h < 1 - 1e-15 && q_ref_[top] <= p_[top]) {
      // Warm start of an arm whose counts changed: one evaluation at its old point.
      set_reference(top, h, kl(top, h));
      if (q_ref_[top] > p_[top]) {
        const double g = kl_ref_[top] - level[top];
        if (g <= 0) known_lo[top] = std::max(known_lo[top], q_ref_[top]);
        lo[top] = known_lo[top];
        hi[top] = std::min(hi[top], q_ref_[top] - g * slope_inv_[top]);
      }
      continue;
    }
    solve(top);
    if (q_[top] > best_q || (q_[top] == best_q && static_cast<Eigen::Index>(top) < best)) {
      best_q = q_[top];
      best = static_cast<Eigen::Index>(top);
    }
  }
  return best;
}

double KlUcbArgmax::index(Eigen::Index arm) const {
  const auto i = static_cast<std::size_t>(arm);
  if (solved_[i] && std::find(candidates_.begin(), candidates_.end(), i) != candidates_.end())
    return q_[i];
  if (saturated_[i]) return 1.0;
  return kl_root([&](double q) { return kl(i, q); }, p_[i], level_[i], lo_[i], hi_[i]).q;
}

Eigen::Index KlUcbArgmax::best_mean() const {
  // the largest mean by a vectorised reduction, then its first arm
  const double top =
      Eigen::Map<const Eigen::ArrayXd>(p_.data(), static_cast<Eigen::Index>(p_.size())).maxCoeff();
  return static_cast<Eigen::Index>(std::find(p_.begin(), p_.end(), top) - p_.begin());
}

Eigen::Index sample_softmax(const Eigen::VectorXd& logits, Eigen::VectorXd& prob, core::Rng& rng) {
  const double top = logits.maxCoeff();
  prob = (logits.array() - top).exp();
  const double z = prob.sum();
  prob /= z;
  const double u = core::uniform01(rng);
  double acc = 0.0;
  for (Eigen::Index i = 0; i < prob.size(); ++i) {
    acc += prob[i];
    if (u < acc) return i;
  }
  return prob.size() - 1;  // u within round-off of 1
}

namespace {

double entropy(const Eigen::VectorXd& prob) {
  double h = 0.0;
  for (Eigen::Index i = 0; i < prob.size(); ++i)
    if (prob[i] > 0) h -= prob[i] * std::log(prob[i]);
  return h;
}

// The arm belief a rule for fixed arm sets reads (the registry keeps them off the box).
ArmBelief& arms_of(Domain& domain, const char* rule) {
  ArmBelief* b = domain.arm_belief();
  if (b == nullptr) fail(std::string(rule) + " needs a fixed arm set; it has no continuous mode");
  return *b;
}

// Index policies on independent arms read empirical means sums / counts.
const IndependentBelief& independent_arms(Domain& domain, const char* rule) {
  return static_cast<const IndependentBelief&>(arms_of(domain, rule));
}

// The first arm never pulled, or −1: index rules pull every arm once first.
Eigen::Index unpulled(const IndependentBelief& b) {
  const auto& c = b.counts();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == 0) return static_cast<Eigen::Index>(i);
  return -1;
}

double empirical_mean(const IndependentBelief& b, Eigen::Index i) {
  return b.sums()[i] / static_cast<double>(b.counts()[static_cast<std::size_t>(i)]);
}

// argmax_i index(i, N_i) over arms (every arm has been pulled), first index on ties.
template <class Index>
Eigen::Index best_by(const IndependentBelief& b, Index index) {
  Eigen::Index best = 0;
  double best_index = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < b.num_arms(); ++i) {
    const double v = index(i, static_cast<double>(b.counts()[static_cast<std::size_t>(i)]));
    if (v > best_index) {
      best_index = v;
      best = i;
    }
  }
  return best;
}

Eigen::Index empirical_best(const IndependentBelief& b) {
  Eigen::Index best = 0;
  double v = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < b.num_arms(); ++i) {
    if (b.counts()[static_cast<std::size_t>(i)] > 0 && empirical_mean(b, i) > v) {
      v = empirical_mean(b, i);
      best = i;
    }
  }
  return best;
}

double confidence_beta(const ConfidenceOptions& o, const Domain& domain, std::int64_t t) {
  return std::isnan(o.beta) ? srinivas_beta(domain.size(), static_cast<double>(t), o.delta)
                            : o.beta;
}

}  // namespace

// ------------------------------------------------------------------------------- the rules

Choice Greedy::select(Domain& domain, std::int64_t, std::int64_t, core::Rng& rng) {
  info_ = {};
  return domain.greedy(rng);
}

Choice EpsGreedy::select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) {
  info_ = {};
  info_.epsilon = options_.epsilon->value(t, horizon);
  info_.explored = core::uniform01(rng) < info_.epsilon;
  return info_.explored ? domain.uniform(rng) : domain.greedy(rng);
}

Choice EpsMaxInfo::select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) {
  info_ = {};
  info_.epsilon = options_.epsilon->value(t, horizon);
  info_.explored = core::uniform01(rng) < info_.epsilon;
  return info_.explored ? domain.most_informative(rng) : domain.greedy(rng);
}

Boltzmann::Boltzmann(const BoltzmannOptions& options) : maxinfo_(false) {
  static_cast<BoltzmannOptions&>(options_) = options;
  if (!options_.tau) tau_tuner_ = std::make_unique<core::DualTemperature>(options_.tau_tuner);
}

Boltzmann::Boltzmann(const BoltzmannMaxInfoOptions& options) : maxinfo_(true), options_(options) {
  if (!options_.tau) tau_tuner_ = std::make_unique<core::DualTemperature>(options_.tau_tuner);
  if (options_.lambda_rule == LambdaRule::tuned)
    lambda_tuner_ = std::make_unique<core::DualTemperature>(options_.lambda_tuner);
}

Choice Boltzmann::select(Domain& domain, std::int64_t t, std::int64_t horizon, core::Rng& rng) {
  info_ = {};
  const double tau = tau_tuner_ ? tau_tuner_->value() : options_.tau->value(t, horizon);
  double lambda = 0.0;
  if (maxinfo_) {
    lambda = options_.lambda_rule == LambdaRule::same ? tau
             : lambda_tuner_                          ? lambda_tuner_->value()
                                                      : options_.lambda->value(t, horizon);
    info_.lambda = lambda;
  }
  info_.tau = tau;
  if (!(tau > 0) || !std::isfinite(tau)) {
    fail("boltzmann: the temperature tau_t = " + core::format_double(tau) +
         " at t = " + std::to_string(t) + " is not positive and finite");
  }
  const Eigen::VectorXd& mu = domain.candidates(rng);
  if (maxinfo_) {
    logits_ = (mu + lambda * domain.candidate_gain()) / tau;
  } else {
    logits_ = mu / tau;
  }
  if (!logits_.allFinite()) {
    fail("boltzmann: the logits (mu + lambda I) / tau overflow at t = " + std::to_string(t) +
         " (tau = " + core::format_double(tau) + ", lambda = " + core::format_double(lambda) +
         ", max |mu| = " + core::format_double(mu.cwiseAbs().maxCoeff()) +
         "); rescale the rewards or raise tau");
  }
  const Eigen::Index k = sample_softmax(logits_, prob_, rng);
  Eigen::Index greedy;
  mu.maxCoeff(&greedy);
  info_.explored = mu[k] < mu[greedy];
  if (tau_tuner_) {
    const double target = std::log(domain.size()) * options_.entropy_target->value(t, horizon);
    tau_tuner_->update(entropy(prob_), target);
  }
  if (lambda_tuner_) {
    if (target_logits_.size() == 0) target_logits_ = logits_;
    core::polyak_update({target_logits_.data(), static_cast<std::size_t>(target_logits_.size())},
                        {logits_.data(), static_cast<std::size_t>(logits_.size())},
                        options_.polyak);
    const double top = target_logits_.maxCoeff();
    target_prob_ = (target_logits_.array() - top).exp();
    target_prob_ /= target_prob_.sum();
    const Eigen::VectorXd& gain = domain.candidate_gain();
    lambda_tuner_->update(prob_.dot(gain), target_prob_.dot(gain));
  }
  return domain.pick(k);
}

Choice GpUcb::select(Domain& domain, std::int64_t t, std::int64_t, core::Rng& rng) {
  info_ = {};
  const Choice c = domain.upper_confidence(confidence_beta(options_, domain, t), rng);
  info_.explored = domain.leaves_greedy(c);
  return c;
}

Choice Thompson::select(Domain& domain, std::int64_t, std::int64_t, core::Rng& rng) {
  info_ = {};
  const Choice c = domain.thompson(rng);
  info_.explored = domain.leaves_greedy(c);
  return c;
}

Choice MaxVariance::select(Domain& domain, std::int64_t, std::int64_t, core::Rng& rng) {
  info_ = {};
  info_.explored = true;
  return domain.most_uncertain(rng);
}

// Gap estimates Δ̂(x) = max_x' u(x') − l(x) from the confidence bounds μ ± √β σ, gains I(x); the
// minimiser over two-arm mixtures with a = argmin Δ̂ (the optimal support has at most two arms).
Choice InformationDirected::select(Domain& domain, std::int64_t t, std::int64_t, core::Rng& rng) {
  info_ = {};
  const ArmBelief& b = arms_of(domain, "ids");
  const Eigen::Index K = b.num_arms();
  const double beta = confidence_beta(options_, domain, t);
  const Eigen::ArrayXd width = std::sqrt(beta) * b.variance().array().sqrt();
  const double top = (b.mean().array() + width).maxCoeff();
  gap_ = (top - (b.mean().array() - width)).max(0.0);
  const Eigen::VectorXd& gain = b.information_gain();
  Eigen::Index a;
  gap_.minCoeff(&a);
  double best_ratio = std::numeric_limits<double>::infinity(), best_p = 1.0;
  Eigen::Index best_b = a;
  for (Eigen::Index j = 0; j < K; ++j) {
    const auto [p, ratio] = ids_mixture(gap_[a], gain[a], gap_[j], gain[j]);
    if (ratio < best_ratio) {
      best_ratio = ratio;
      best_p = p;
      best_b = j;
    }
  }
  const Eigen::Index arm = core::uniform01(rng) < best_p ? a : best_b;
  info_.explored = domain.leaves_greedy(arm);
  return arm;
}

Choice Ucb1::select(Domain& domain, std::int64_t t, std::int64_t, core::Rng&) {
  info_ = {};
  const IndependentBelief& b = independent_arms(domain, "ucb1");
  if (const Eigen::Index u = unpulled(b); u >= 0) {
    info_.explored = true;
    return u;
  }
  const double two_log_t = 2.0 * std::log(static_cast<double>(t));
  const double scale = options_.scale;
  const Eigen::Index best = best_by(b, [&](Eigen::Index i, double n) {
    return b.sums()[i] / n + scale * std::sqrt(two_log_t / n);
  });
  info_.explored = best != empirical_best(b);
  return best;
}

Choice KlUcb::select(Domain& domain, std::int64_t t, std::int64_t, core::Rng&) {
  info_ = {};
  const IndependentBelief& b = independent_arms(domain, "kl-ucb");
  if (!all_pulled_) {  // counts only grow: once every arm is pulled, they stay so
    if (const Eigen::Index u = unpulled(b); u >= 0) {
      info_.explored = true;
      return u;
    }
    all_pulled_ = true;
  }
  const double lt = std::log(static_cast<double>(t));
  const double c = options_.c;
  const double bound = lt + (c > 0 && lt > 1 ? c * std::log(lt) : 0.0);
  Eigen::Index best = 0;
  if (b.noise() == RewardNoise::gaussian) {
    // Gaussian KL gives the closed form mean + σ sqrt(2 bound / N).
    const double sd = b.noise_sd();
    best = best_by(b, [&](Eigen::Index k, double n) {
      return empirical_mean(b, k) + sd * std::sqrt(2.0 * bound / n);
    });
    info_.explored = best != empirical_best(b);
  } else {
    best = indices_.select(b.counts(), b.sums(), bound);
    info_.explored = best != indices_.best_mean();
  }
  return best;
}

Choice BoltzmannGumbel::select(Domain& domain, std::int64_t, std::int64_t, core::Rng& rng) {
  info_ = {};
  const IndependentBelief& b = independent_arms(domain, "boltzmann-gumbel");
  if (const Eigen::Index u = unpulled(b); u >= 0) {
    info_.explored = true;
    return u;
  }
  // One Gumbel(0, 1) draw per arm, −log(−log u) as core::standard_gumbel computes it, drawn in
  // arm order; the logarithms as two vectorised passes.
  const Eigen::Index K = b.num_arms();
  gumbel_.resize(K);
  for (Eigen::Index k = 0; k < K; ++k) gumbel_[k] = core::open_uniform01(rng);
  gumbel_ = -(-gumbel_.log()).log();
  const double C = options_.C;
  const Eigen::Index best = best_by(b, [&](Eigen::Index k, double n) {
    return empirical_mean(b, k) + C / std::sqrt(n) * gumbel_[k];
  });
  info_.explored = best != empirical_best(b);
  return best;
}

// ------------------------------------------------------------------------ the registry entries

namespace {

const char* kEpsilonDefault = "!open {type: power, c: 1.0, alpha: 0.3333333333333333}";
const char* kTauDefault = "!open {type: power, c: 1.0, alpha: 0.5}";
const char* kEntropyDefault = "!open {type: power, c: 1.0, alpha: 0.3333333333333333}";
const char* kTunerDefault = "{initial: 1.0, learning_rate: 0.01, optimizer: adam}";

using Reader = core::OptionsReader;
using Key = std::string;

const char* kTunerAccepts = "dual-descent settings {initial, learning_rate, optimizer}";

// Boltzmann's temperature, for Boltzmann and Boltzmann-MaxInfo (O derives from BoltzmannOptions).
// Functions, not namespace-scope schemas: a policy registered from another file's static
// initialiser builds the built-in entries first, possibly before such an object is constructed.
template <class O>
void add_boltzmann_options(core::OptionSchema<O>& s) {
  s.option({.key = "tau",
            .accepts = "a schedule, or auto",
            .default_yaml = kTauDefault,
            .doc = "temperature tau_t: a schedule, or 'auto' (dual descent to entropy_target)"},
           [](const Reader& r, const Key& k, O& o) {
             o.tau = r.is(k, "auto") ? nullptr : r.schedule(k);
           })
      .option({.key = "entropy_target",
               .accepts = "a schedule",
               .default_yaml = kEntropyDefault,
               .doc = "with tau: auto, the target entropy is log(K) times this schedule"},
              [](const Reader& r, const Key& k, O& o) { o.entropy_target = r.schedule(k); })
      .option({.key = "tau_tuner",
               .accepts = kTunerAccepts,
               .default_yaml = kTunerDefault,
               .doc = "with tau: auto, the dual-descent settings for log tau"},
              [](const Reader& r, const Key& k, O& o) { o.tau_tuner = r.tuner(k); });
}

core::OptionSchema<BoltzmannOptions> boltzmann_options() {
  core::OptionSchema<BoltzmannOptions> s;
  add_boltzmann_options(s);
  return s;
}

core::OptionSchema<BoltzmannMaxInfoOptions> boltzmann_maxinfo_options() {
  using O = BoltzmannMaxInfoOptions;
  core::OptionSchema<O> s;
  add_boltzmann_options(s);
  s.option({.key = "lambda",
            .accepts = "same, auto or a schedule",
            .default_yaml = "same",
            .doc = "information weight lambda_t: 'same' (= tau_t, paper eq. 7: exp(mu/tau + I)), a "
                   "schedule, or 'auto' (dual descent on log lambda against a Polyak policy)"},
           [](const Reader& r, const Key& k, O& o) {
             if (r.is(k, "same")) {
               o.lambda_rule = LambdaRule::same;
             } else if (r.is(k, "auto")) {
               o.lambda_rule = LambdaRule::tuned;
             } else {
               o.lambda_rule = LambdaRule::schedule;
               o.lambda = r.schedule(k);
             }
           })
      .option({.key = "lambda_tuner",
               .accepts = kTunerAccepts,
               .default_yaml = kTunerDefault,
               .doc = "with lambda: auto, the dual-descent settings"},
              [](const Reader& r, const Key& k, O& o) { o.lambda_tuner = r.tuner(k); })
      .number("polyak", &O::polyak, "0.005",
              "with lambda: auto, the Polyak rate of the target logits", "a number in (0, 1]",
              [](double x) { return x > 0 && x <= 1; });
  return s;
}

core::OptionSchema<ConfidenceOptions> confidence_options() {
  using O = ConfidenceOptions;
  core::OptionSchema<O> s;
  s.option({.key = "beta",
            .accepts = "srinivas, or a number > 0",
            .default_yaml = "srinivas",
            .doc = "'srinivas' (2 log(K t^2 pi^2 / (6 delta))) or a fixed beta > 0"},
           [](const Reader& r, const Key& k, O& o) {
             if (!r.is(k, "srinivas")) o.beta = r.positive(k);
           })
      .number("delta", &O::delta, "0.1",
              "confidence level delta in (0, 1) of the Srinivas schedule", "a number in (0, 1)",
              [](double x) { return x > 0 && x < 1; });
  return s;
}

core::OptionSchema<EpsilonOptions> epsilon_options() {
  core::OptionSchema<EpsilonOptions> s;
  s.probability_schedule("epsilon", &EpsilonOptions::epsilon, kEpsilonDefault,
                         "exploration rate eps_t (a schedule)");
  return s;
}

// A noise-scaled parameter: 'auto' (NaN, resolved by the maker) or a number > 0.
template <class O>
core::OptionSchema<O> auto_or_positive(const Key& key, double O::*member, const std::string& doc) {
  core::OptionSchema<O> s;
  s.option({.key = key, .accepts = "auto, or a number > 0", .default_yaml = "auto", .doc = doc},
           [member](const Reader& r, const Key& k, O& o) {
             if (!r.is(k, "auto")) o.*member = r.positive(k);
           });
  return s;
}

core::OptionSchema<KlUcbOptions> kl_ucb_options() {
  core::OptionSchema<KlUcbOptions> s;
  s.number("c", &KlUcbOptions::c, "0.0", "coefficient of ln ln t (0 is the usual practical choice)",
           "a number >= 0", [](double x) { return x >= 0; });
  return s;
}

// Auto-tuned temperatures follow an entropy over a fixed candidate set.
void refuse_auto_on_box(const core::OptionsReader& r, const PolicyContext& c, const char* key) {
  if (c.continuous && r.is(key, "auto")) {
    usage_fail("config key '" + r.dotted(key) +
               "' = auto: auto-tuned temperatures need a fixed arm set; in the continuous mode "
               "give a schedule");
  }
}

NoOptions parse_nothing(const core::OptionsReader&, const PolicyContext&) {
  return {};
}

// The noise scale the 'auto' parameters of index policies take.
double noise_scale(const BanditInstance& instance) {
  return instance.noise == RewardNoise::bernoulli ? 0.5 : instance.noise_sd;
}

template <class P>
auto plain_maker() {
  return [](const NoOptions&, const BanditInstance&) { return std::make_unique<P>(); };
}

std::vector<PolicyEntry> builtin_policies() {
  std::vector<PolicyEntry> e;
  e.push_back(policy_entry<NoOptions>({.name = "greedy",
                                       .rule = "argmax mu_{t-1}(x)",
                                       .kernel_problems = true,
                                       .independent_problems = true,
                                       .continuous = true},
                                      parse_nothing, plain_maker<Greedy>()));
  e.push_back(policy_entry<EpsilonOptions>(
      {
          .name = "eps-greedy",
          .rule = "with prob. eps_t a uniform random arm, else greedy",
          .citation = "Auer et al. 2002",
          .kernel_problems = true,
          .independent_problems = true,
          .continuous = true,
      },
      epsilon_options(), [](const EpsilonOptions& o, const BanditInstance&) {
        return std::make_unique<EpsGreedy>(o);
      }));
  e.push_back(policy_entry<EpsilonOptions>(
      {
          .name = "eps-maxinfo",
          .rule = "with prob. eps_t argmax_x I(y_x; f | D) (= max variance), else greedy",
          .citation = "Sukhija et al. 2025 (MaxInfoRL)",
          .kernel_problems = true,
          .independent_problems = true,
          .continuous = true,
      },
      epsilon_options(), [](const EpsilonOptions& o, const BanditInstance&) {
        return std::make_unique<EpsMaxInfo>(o);
      }));
  e.push_back(policy_entry<BoltzmannOptions>(
      {
          .name = "boltzmann",
          .rule = "sample x with prob. proportional to exp(mu(x) / tau_t)",
          .citation = "Cesa-Bianchi et al. 2017",
          .kernel_problems = true,
          .independent_problems = true,
          .continuous = true,
      },
      boltzmann_options(),
      [](const BoltzmannOptions& o, const BanditInstance&) {
        return std::make_unique<Boltzmann>(o);
      },
      [](const Reader& r, const PolicyContext& c) { refuse_auto_on_box(r, c, "tau"); }));
  e.push_back(policy_entry<BoltzmannMaxInfoOptions>(
      {
          .name = "boltzmann-maxinfo",
          .rule = "sample x with prob. proportional to exp((mu(x) + lambda_t I(x)) / tau_t)",
          .citation = "Sukhija et al. 2025 (MaxInfoRL), eq. 7",
          .kernel_problems = true,
          .independent_problems = true,
          .continuous = true,
      },
      boltzmann_maxinfo_options(),
      [](const BoltzmannMaxInfoOptions& o, const BanditInstance&) {
        return std::make_unique<Boltzmann>(o);
      },
      [](const Reader& r, const PolicyContext& c) {
        refuse_auto_on_box(r, c, "tau");
        refuse_auto_on_box(r, c, "lambda");
      }));
  e.push_back(policy_entry<ConfidenceOptions>(
      {
          .name = "gp-ucb",
          .rule = "argmax mu + sqrt(beta_t) sigma",
          .citation = "Srinivas et al. 2010, Thm 1",
          .kernel_problems = true,
          .independent_problems = false,
          .continuous = true,
      },
      confidence_options(), [](const ConfidenceOptions& o, const BanditInstance&) {
        return std::make_unique<GpUcb>(o);
      }));
  e.push_back(policy_entry<NoOptions>(
      {.name = "gp-ts",
       .rule = "argmax of one joint posterior sample (pathwise conditioning)",
       .citation = "Russo & Van Roy 2014; Wilson et al. 2020",
       .kernel_problems = true,
       .independent_problems = false,
       .continuous = true},
      parse_nothing, plain_maker<Thompson>()));
  e.push_back(
      policy_entry<NoOptions>({.name = "max-variance",
                               .rule = "argmax sigma_{t-1}(x) (pure information; linear regret)",
                               .kernel_problems = true,
                               .independent_problems = true,
                               .continuous = true},
                              parse_nothing, plain_maker<MaxVariance>()));
  e.push_back(policy_entry<ConfidenceOptions>(
      {
          .name = "ids",
          .rule = "information-directed sampling: the distribution on two arms minimising "
                  "(expected gap)^2 / (expected gain), gaps from the UCB/LCB bounds",
          .citation = "Russo & Van Roy 2014; Kirschner & Krause 2018",
          .kernel_problems = true,
          .independent_problems = true,
          .continuous = false,
      },
      confidence_options(), [](const ConfidenceOptions& o, const BanditInstance&) {
        return std::make_unique<InformationDirected>(o);
      }));
  e.push_back(policy_entry<Ucb1Options>(
      {.name = "ucb1",
       .rule = "pull each arm once, then argmax mean_i + scale sqrt(2 ln t / N_i)",
       .citation = "Auer et al. 2002",
       .kernel_problems = false,
       .independent_problems = true,
       .continuous = false},
      auto_or_positive<Ucb1Options>(
          "scale", &Ucb1Options::scale,
          "'auto' = 1 for Bernoulli arms, the noise sd for Gaussian arms"),
      [](Ucb1Options o, const BanditInstance& instance) {
        if (std::isnan(o.scale))
          o.scale = instance.noise == RewardNoise::bernoulli ? 1.0 : noise_scale(instance);
        return std::make_unique<Ucb1>(o);
      }));
  e.push_back(policy_entry<KlUcbOptions>(
      {.name = "kl-ucb",
       .rule = "argmax max{q : N_i kl(mean_i, q) <= ln t + c ln ln t}",
       .citation = "Garivier & Cappe 2011",
       .kernel_problems = false,
       .independent_problems = true,
       .continuous = false},
      kl_ucb_options(),
      [](const KlUcbOptions& o, const BanditInstance&) { return std::make_unique<KlUcb>(o); }));
  e.push_back(policy_entry<NoOptions>(
      {.name = "ts",
       .rule = "argmax of a posterior draw (Beta(1,1) or Gaussian prior per arm)",
       .citation = "Thompson 1933; Agrawal & Goyal 2012",
       .kernel_problems = false,
       .independent_problems = true,
       .continuous = false},
      parse_nothing, plain_maker<Thompson>()));
  e.push_back(policy_entry<BoltzmannGumbelOptions>(
      {.name = "boltzmann-gumbel",
       .rule = "argmax mean_i + C / sqrt(N_i) Z_i, Z_i ~ Gumbel(0, 1)",
       .citation = "Cesa-Bianchi et al. 2017",
       .kernel_problems = false,
       .independent_problems = true,
       .continuous = false},
      auto_or_positive<BoltzmannGumbelOptions>(
          "C", &BoltzmannGumbelOptions::C,
          "'auto' = the noise sd (0.5 for Bernoulli arms), or a positive number"),
      [](BoltzmannGumbelOptions o, const BanditInstance& instance) {
        if (std::isnan(o.C)) o.C = noise_scale(instance);
        return std::make_unique<BoltzmannGumbel>(o);
      }));
  return e;
}

// Built in on first use (a function-local static), so a policy registered from another file's
// static initialiser finds the built-in entries in place whatever the initialisation order. A
// Registry keeps its entries in a deque: PolicySpec keeps pointers to them across later
// registrations.
core::Registry<PolicyEntry>& registry() {
  static core::Registry<PolicyEntry> entries(
      "policy", [](const PolicyEntry& e) -> const std::string& { return e.info.name; },
      builtin_policies());
  return entries;
}

bool applies(const PolicyInfo& p, ProblemKind kind, bool continuous) {
  if (continuous && !p.continuous) return false;
  return kind == ProblemKind::kernel ? p.kernel_problems : p.independent_problems;
}

// The policies that run on this problem, for the refusals of one that does not.
std::string applicable_policies(ProblemKind kind, bool continuous) {
  std::string s;
  for (const PolicyEntry& e : registry().entries())
    if (applies(e.info, kind, continuous)) s += (s.empty() ? "" : ", ") + e.info.name;
  return s;
}

}  // namespace

bool register_policy(PolicyEntry entry) {
  if (!entry.parse || !entry.make)
    fail("registering a policy: '" + entry.info.name + "' needs a parse and a make function");
  registry().add(std::move(entry));
  return true;
}

const std::deque<PolicyEntry>& policy_entries() {
  return registry().entries();
}

const PolicyEntry* find_policy(const std::string& name) {
  return registry().find(name);
}

std::vector<PolicyInfo> policy_registry() {
  std::vector<PolicyInfo> out;
  for (const PolicyEntry& e : registry().entries()) out.push_back(e.info);
  return out;
}

core::OptionDoc policies_key() {
  return {.key = "policies",
          .accepts =
              "default, or a non-empty list of NAME or {name: NAME, label: LABEL, PARAM: "
              "VALUE...}",
          .default_yaml = "!open default",
          .doc = "the policies to run: `default` (per problem kind, below) or a list (below)"};
}

YAML::Node policy_defaults() {
  std::string text = "policies: " + policies_key().default_yaml + "\npolicy:\n";
  for (const PolicyEntry& e : registry().entries()) {
    const PolicyInfo& p = e.info;
    if (p.params.empty()) {
      text += "  " + p.name + ": {}\n";
      continue;
    }
    text += "  " + p.name + ":\n";
    for (const core::OptionDoc& q : p.params) text += "    " + q.key + ": " + q.default_yaml + "\n";
  }
  return YAML::Load(text);
}

std::vector<std::string> default_policies(ProblemKind kind) {
  if (kind == ProblemKind::kernel) {
    return {"eps-maxinfo", "boltzmann-maxinfo", "gp-ucb", "gp-ts",
            "eps-greedy",  "boltzmann",         "greedy"};
  }
  return {"eps-maxinfo",      "boltzmann-maxinfo", "ucb1",      "kl-ucb", "ts",
          "boltzmann-gumbel", "eps-greedy",        "boltzmann", "greedy"};
}

std::vector<PolicySpec> parse_policies(const core::Config& cfg, ProblemKind kind, bool continuous) {
  YAML::Node list = cfg.node("policies");
  if (list.IsScalar() && list.Scalar() == "default") {
    list = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& name : default_policies(kind)) list.push_back(name);
  }
  if (!list.IsSequence() || list.size() == 0) {
    usage_fail(
        "config key 'policies': expected 'default' or a non-empty list of policy names, got " +
        core::describe_yaml(list) +
        "; the policies for this problem: " + applicable_policies(kind, continuous));
  }
  const PolicyContext context{kind, continuous};
  std::vector<PolicySpec> specs;
  std::set<std::string> labels;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry = list[i];
    PolicySpec spec;
    YAML::Node overrides;
    if (entry.IsScalar()) {
      spec.name = entry.Scalar();
    } else if (entry.IsMap() && entry["name"] && entry["name"].IsScalar()) {
      spec.name = entry["name"].Scalar();
      overrides = entry;
    } else {
      usage_fail("config key 'policies[" + std::to_string(i) +
                 "]': expected a policy name or a "
                 "map {name: NAME, label: LABEL, PARAM: VALUE...}, got " +
                 core::describe_yaml(entry));
    }
    const std::string key = "config key 'policies[" + std::to_string(i) + "]'";
    spec.entry = &registry().get(spec.name, key + ": ");
    const PolicyInfo& info = spec.entry->info;
    if (!applies(info, kind, false)) {
      usage_fail(key + ": policy '" + spec.name + "' does not apply to " +
                 (kind == ProblemKind::kernel ? "kernel problems (it needs independent arms)"
                                              : "independent arms (it needs a kernel problem)") +
                 "; the policies for this problem: " + applicable_policies(kind, continuous));
    }
    if (continuous && !info.continuous) {
      usage_fail(key + ": policy '" + spec.name +
                 "' has no continuous mode (it needs a fixed arm set); the policies for this "
                 "problem: " +
                 applicable_policies(kind, continuous));
    }
    spec.label = spec.name;
    spec.params = YAML::Clone(cfg.node("policy." + spec.name));
    if (overrides) {
      for (auto kv : overrides) {
        const std::string k = kv.first.Scalar();
        if (k == "name") continue;
        if (k == "label") {
          spec.label = kv.second.Scalar();
          continue;
        }
        if (!spec.params[k]) {
          std::vector<std::string> known = {"name", "label"};
          for (const core::OptionDoc& p : info.params) known.push_back(p.key);
          usage_fail("config key 'policies[" + std::to_string(i) + "]." + k +
                     "': " + core::unknown_name_message(spec.name + " parameter", k, known));
        }
        spec.params[k] = YAML::Clone(kv.second);
      }
    }
    if (spec.label.empty() || spec.label.find_first_of(",\"\n/") != std::string::npos) {
      usage_fail("policy label '" + spec.label + "': must be non-empty without , \" / or newlines");
    }
    if (!labels.insert(spec.label).second) {
      usage_fail("config key 'policies': the label '" + spec.label +
                 "' appears twice; give "
                 "repeated policies a distinct label: {name: " +
                 spec.name + ", label: ...}");
    }
    spec.options =
        spec.entry->parse(core::OptionsReader(spec.params, "policy." + spec.name), context);
    specs.push_back(std::move(spec));
  }
  return specs;
}

std::unique_ptr<Policy> make_policy(const PolicySpec& spec, const BanditInstance& instance) {
  if (spec.entry == nullptr || !spec.options)
    fail("make_policy: the spec of '" + spec.name + "' was not made by parse_policies");
  return spec.entry->make(*spec.options, instance);
}

}  // namespace maxinfo::bandits
