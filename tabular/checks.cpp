#include "maxinfo/tabular/checks.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/tabular/dirichlet.hpp"

namespace maxinfo::tabular {

ContractionMeasurement measure_contraction(const QOperator& op, Index S, Index A, int pairs,
                                           double scale, core::Rng& rng) {
  if (pairs < 1) usage_fail("check pairs must be >= 1, got " + std::to_string(pairs));
  ContractionMeasurement m;
  auto random_table = [&](double lo, double hi) {
    QTable q(S, A);
    for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = lo + (hi - lo) * core::uniform01(rng);
    return q;
  };
  for (int i = 0; i < pairs; ++i) {
    // alternate wide and narrow differences: a contraction must hold at every scale
    const double spread = (i % 2 == 0) ? scale : scale * 1e-3;
    const QTable q1 = random_table(-scale, scale);
    // every third pair differs by a constant, where the soft operators attain their modulus γ
    const QTable q2 = i % 3 == 2 ? QTable(q1.array() + spread * (0.5 + 0.5 * core::uniform01(rng)))
                                 : QTable(q1 + random_table(-spread, spread));
    const double d = sup_distance(q1, q2);
    if (d > 0.0) m.modulus = std::max(m.modulus, sup_distance(op(q1), op(q2)) / d);
    const QTable q3 = q1 + random_table(0.0, spread);  // q3 ≥ q1 elementwise
    const QTable t1 = op(q1), t3 = op(q3);
    m.monotonicity_violation = std::max(m.monotonicity_violation, (t1 - t3).maxCoeff());
  }
  m.monotonicity_violation = std::max(0.0, m.monotonicity_violation);
  return m;
}

double improvement_violation(const std::vector<QTable>& qs) {
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < qs.size(); ++k)
    worst = std::max(worst, (qs[k] - qs[k + 1]).maxCoeff());
  return worst;
}

RateFit fit_geometric_rate(const std::vector<double>& e, double floor) {
  RateFit f;
  std::size_t first = 0;
  while (first < e.size() && !(e[first] > floor)) ++first;
  std::size_t last = first;
  for (std::size_t k = first; k < e.size() && e[k] > floor; ++k) {
    last = k;
    if (k > first) f.worst_ratio = std::max(f.worst_ratio, e[k] / e[k - 1]);
  }
  f.points = static_cast<std::int64_t>(last - first + 1);
  if (first >= e.size() || last == first) return f;
  f.fitted_rate = std::pow(e[last] / e[first], 1.0 / static_cast<double>(last - first));
  return f;
}

SampledPosterior sampled_posterior(const SparseMdp& mdp, std::int64_t n, double prior,
                                   std::uint64_t seed) {
  if (n < 0) usage_fail("posterior samples per pair must be >= 0, got " + std::to_string(n));
  const Index S = mdp.num_states, A = mdp.num_actions;
  if (static_cast<double>(S) * S * A > 5e7)
    usage_fail("the sampled posterior is dense (S*S*A entries); S = " + std::to_string(S) +
               " is too large for it");
  core::Rng rng = core::make_rng(seed, {core::stream_id(core::StreamPurpose::noise)});
  SampledPosterior out;
  out.information_gain = QTable::Zero(S, A);
  MdpBuilder b(S, A, mdp.gamma, "posterior mean model");
  std::vector<double> counts(static_cast<std::size_t>(S));
  std::vector<double> observed;
  for (Index s = 0; s < S; ++s)
    for (Index a = 0; a < A; ++a) {
      std::fill(counts.begin(), counts.end(), 0.0);
      for (std::int64_t i = 0; i < n; ++i)
        counts[static_cast<std::size_t>(sample_next_state(mdp, s, a, rng))] += 1.0;
      observed.clear();
      const double total = static_cast<double>(n) + prior * S;
      for (Index t = 0; t < S; ++t) {
        const double c = counts[static_cast<std::size_t>(t)];
        if (c > 0) observed.push_back(c);
        b.add_transition(s, a, t, (c + prior) / total);
      }
      out.information_gain(s, a) = dirichlet_information_gain_sparse(observed, prior, S);
      b.set_reward(s, a, mdp.reward(s, a));
    }
  b.set_initial(mdp.initial);
  out.mean_model = b.build();
  return out;
}

double policy_tv_distance(const Policy& p1, const Policy& p2) {
  return 0.5 * (p1 - p2).cwiseAbs().rowwise().sum().maxCoeff();
}

namespace {

CheckRow row(std::string check, std::string quantity, double measured, double bound,
             std::string note = "") {
  CheckRow r{std::move(check),  std::move(quantity), measured, bound,
             measured <= bound, std::move(note)};
  return r;
}

}  // namespace

CheckReport run_theory_checks(const SparseMdp& mdp, const CheckOptions& o) {
  validate(mdp, "check");
  const SoftParams p = o.params;
  if (!(p.alpha > 0.0))
    usage_fail("tabular check needs alpha > 0 (the soft operators), got " +
               std::to_string(p.alpha));
  validate_soft(mdp, QTable(), p);
  const Index S = mdp.num_states, A = mdp.num_actions;
  const double g = mdp.gamma;
  const QTable bonus = sampled_posterior(mdp, o.bonus_samples, o.prior, o.seed).information_gain;
  const double max_bonus = bonus.maxCoeff();
  const double vmax = std::max(
      1.0,
      (mdp.reward.cwiseAbs().maxCoeff() + p.beta * max_bonus + p.alpha * std::log(A)) / (1.0 - g));
  const double tol = 1e-9 * vmax;  // rounding allowance of every ≤ comparison
  core::Rng rng = core::make_rng(o.seed, {core::stream_id(core::StreamPurpose::init)});
  CheckReport rep;

  // 1. contraction and monotonicity of T* and of T^π for a random policy
  const auto c_opt =
      measure_contraction([&](const QTable& q) { return apply_soft_optimality(mdp, q, bonus, p); },
                          S, A, o.pairs, vmax, rng);
  Policy pi(S, A);
  for (Eigen::Index i = 0; i < pi.size(); ++i) pi.data()[i] = 0.05 + core::uniform01(rng);
  for (Index s = 0; s < S; ++s) pi.row(s) /= pi.row(s).sum();
  const auto c_pi = measure_contraction(
      [&](const QTable& q) { return apply_soft_evaluation(mdp, q, pi, bonus, p); }, S, A, o.pairs,
      vmax, rng);
  rep.rows.push_back(
      row("1 contraction T*", "max ||TQ1-TQ2||/||Q1-Q2|| (<= gamma)", c_opt.modulus, g + 1e-9));
  rep.rows.push_back(
      row("1 monotone T*", "max (TQ1-TQ2)+ for Q2 >= Q1", c_opt.monotonicity_violation, tol));
  rep.rows.push_back(
      row("1 contraction T^pi", "max ||TQ1-TQ2||/||Q1-Q2|| (<= gamma)", c_pi.modulus, g + 1e-9));
  rep.rows.push_back(
      row("1 monotone T^pi", "max (TQ1-TQ2)+ for Q2 >= Q1", c_pi.monotonicity_violation, tol));

  // 2. iterative evaluation reaches the exact (sparse LU) fixed point
  IterationOptions tight;
  tight.tolerance = 1e-11 * vmax;
  const QTable q_exact = soft_policy_evaluation_exact(mdp, pi, bonus, p);
  const IterationResult q_iter = soft_policy_evaluation_iterative(mdp, pi, bonus, p, tight);
  rep.rows.push_back(row("2 evaluation fixed point", "||Q_iterative - Q_exact||",
                         sup_distance(q_iter.q, q_exact), 1e-8 * vmax,
                         std::to_string(q_iter.iterations) + " sweeps"));
  rep.rows.push_back(row("2 exact is a fixed point", "||T^pi Q_exact - Q_exact||",
                         sup_distance(apply_soft_evaluation(mdp, q_exact, pi, bonus, p), q_exact),
                         1e-9 * vmax));

  // 3. soft policy improvement is monotone at every iteration
  const PolicyIterationResult pir = soft_policy_iteration(mdp, bonus, p, tight);
  rep.rows.push_back(row("3 monotone improvement", "max_k (Q^pi_k - Q^pi_k+1)+",
                         improvement_violation(pir.q_history), tol,
                         std::to_string(pir.iterations) + " iterations"));

  // 4. soft policy iteration reaches T*'s fixed point; value iteration converges at rate ≤ γ
  const IterationResult vi = soft_value_iteration(mdp, bonus, p, tight);
  rep.rows.push_back(
      row("4 PI -> fixed point of T*", "||Q_PI - Q_VI||", sup_distance(pir.q, vi.q), 1e-8 * vmax));
  rep.rows.push_back(row("4 PI fixed point", "||T* Q_PI - Q_PI||",
                         sup_distance(apply_soft_optimality(mdp, pir.q, bonus, p), pir.q),
                         1e-9 * vmax));
  {
    QTable q = QTable::Zero(S, A);
    // Q_PI stands in for Q*; it is off by at most ref_err = ‖T*Q_PI − Q_PI‖ / (1 − γ).
    const double ref_err =
        sup_distance(apply_soft_optimality(mdp, pir.q, bonus, p), pir.q) / (1.0 - g);
    // 1e-10, unless doubles cannot resolve it at this value scale (α = 1e300 puts Q near 1e301)
    // or the reference is coarser: then the trace stops where rounding does, not at the cap.
    rep.vi_tolerance =
        std::max({1e-10, 64.0 * std::numeric_limits<double>::epsilon() * vmax, 2.0 * ref_err});
    rep.vi_errors.push_back(sup_distance(q, pir.q));
    std::int64_t k = 0;
    while (rep.vi_errors.back() > rep.vi_tolerance && k < kMaxTraceIterations) {
      q = apply_soft_optimality(mdp, q, bonus, p);
      ++k;
      rep.vi_errors.push_back(sup_distance(q, pir.q));
    }
    rep.vi_iterations = k;
    // ‖Q_k − Q_PI‖ ≤ γ^k ‖Q0 − Q*‖ + ref_err with ‖Q0 − Q*‖ ≤ e0 + ref_err, so at most
    // log((tol − ref_err) / (e0 + ref_err)) / log γ steps
    const double e0 = rep.vi_errors.front();
    const double vt = rep.vi_tolerance;
    const double bound =
        e0 <= vt ? 0.0 : std::ceil(std::log((vt - ref_err) / (e0 + ref_err)) / std::log(g)) + 1.0;
    std::ostringstream tol_note;
    tol_note << "tol " << std::setprecision(3) << vt;
    rep.rows.push_back(row("4 VI iterations to tol",
                           "k with ||Q_k - Q_PI|| <= tol (<= log((tol-ref)/(e0+ref))/log gamma)",
                           static_cast<double>(k), bound, tol_note.str()));
    const RateFit fit = fit_geometric_rate(rep.vi_errors, 1e-8 * vmax);
    rep.rows.push_back(row("4 fitted rate", "(e_K/e_0)^(1/K) against gamma", fit.fitted_rate,
                           g + 1e-6, "worst step ratio " + std::to_string(fit.worst_ratio)));
    rep.rows.push_back(
        row("4 every step contracts", "max e_k+1/e_k (<= gamma)", fit.worst_ratio, g + 1e-6));
  }

  // 5. limits and the sandwich bound
  const IterationResult sac = soft_value_iteration(mdp, QTable(), {p.alpha, 0.0}, tight);
  {
    const IterationResult with_zero_beta = soft_value_iteration(mdp, bonus, {p.alpha, 0.0}, tight);
    rep.rows.push_back(row("5 beta = 0 is SAC", "||Q(beta=0, I) - Q_SAC||",
                           sup_distance(with_zero_beta.q, sac.q), tol));
    const IterationResult hard_bonus = soft_value_iteration(mdp, bonus, {0.0, p.beta}, tight);
    const Eigen::VectorXd v_hard_bonus = soft_state_value(hard_bonus.q, bonus, {0.0, p.beta});
    double worst_excess = -std::numeric_limits<double>::infinity(), last_gap = 0.0;
    bool decreasing = true;
    double prev = std::numeric_limits<double>::infinity();
    for (double a : {1.0, 0.1, 0.01, 0.001}) {
      const IterationResult r = soft_value_iteration(mdp, bonus, {a, p.beta}, tight);
      const double gap =
          (soft_state_value(r.q, bonus, {a, p.beta}) - v_hard_bonus).cwiseAbs().maxCoeff();
      worst_excess = std::max(worst_excess, gap - a * std::log(A) / (1.0 - g));
      decreasing = decreasing && gap <= prev + tol;
      prev = gap;
      last_gap = gap;
    }
    rep.rows.push_back(row("5 alpha -> 0", "max_alpha ||V_alpha - V_0|| - alpha log|A|/(1-gamma)",
                           worst_excess, tol,
                           "gap at alpha=1e-3: " + std::to_string(last_gap) +
                               (decreasing ? ", decreasing" : ", NOT decreasing")));
    if (!decreasing) rep.rows.back().pass = false;
    const IterationResult hard = soft_value_iteration(mdp, QTable(), {0.0, 0.0}, tight);
    const Eigen::VectorXd v_star = soft_state_value(hard.q, QTable(), {0.0, 0.0});
    const Eigen::VectorXd v_soft = soft_state_value(vi.q, bonus, p);
    const double width = (p.alpha * std::log(A) + p.beta * max_bonus) / (1.0 - g);
    rep.rows.push_back(row("5 sandwich lower", "max (V* - V*_soft)+",
                           std::max(0.0, (v_star - v_soft).maxCoeff()), tol));
    rep.rows.push_back(row("5 sandwich upper", "max (V*_soft - V* - (a log|A| + b max I)/(1-g))+",
                           std::max(0.0, (v_soft - v_star).maxCoeff() - width), tol));
  }

  // 6. as the Bayesian bonus vanishes the MaxInfo policy approaches the extrinsic soft-optimal one
  if (static_cast<double>(S) * S * A <= 5e7) {
    const Policy target = soft_improvement(sac.q, QTable(), {p.alpha, 0.0});
    double first = 0.0, last = 0.0;
    for (std::int64_t n : {10, 100, 1000, 10000}) {
      const SampledPosterior post = sampled_posterior(mdp, n, o.prior, o.seed + 1);
      const IterationResult r =
          soft_value_iteration(post.mean_model, post.information_gain, p, tight);
      const double tv = policy_tv_distance(soft_improvement(r.q, post.information_gain, p), target);
      if (n == 10) first = tv;
      last = tv;
    }
    rep.rows.push_back(row("6 MaxInfo -> extrinsic",
                           "TV(pi_MaxInfo(n=1e4), pi*_soft) (<= 0.2 TV at n=10)", last,
                           std::max(0.2 * first, 1e-6), "TV at n=10: " + std::to_string(first)));
  }
  rep.all_pass =
      std::all_of(rep.rows.begin(), rep.rows.end(), [](const CheckRow& r) { return r.pass; });
  return rep;
}

}  // namespace maxinfo::tabular
