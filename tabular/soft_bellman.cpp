#include "maxinfo/tabular/soft_bellman.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::tabular {
namespace {

// x(s, a) = Q(s, a) + β I(s, a), the quantity every soft operator exponentiates.
inline double shifted(const QTable& q, const QTable& bonus, double beta, Index s, Index a) {
  return bonus.size() == 0 || beta == 0.0 ? q(s, a) : q(s, a) + beta * bonus(s, a);
}

}  // namespace

SoftValueBound soft_value_bound(const SparseMdp& mdp, double max_bonus, SoftParams p) {
  SoftValueBound b;
  b.max_reward = mdp.reward.size() == 0 ? 0.0 : mdp.reward.cwiseAbs().maxCoeff();
  b.bonus_term = p.beta == 0.0 || max_bonus == 0.0 ? 0.0 : p.beta * max_bonus;
  b.entropy_term = p.alpha == 0.0 ? 0.0 : p.alpha * std::log(static_cast<double>(mdp.num_actions));
  b.bound = (b.max_reward + b.bonus_term + b.entropy_term) / (1.0 - mdp.gamma);
  return b;
}

std::string soft_value_overflow(const SparseMdp& mdp, double max_bonus, SoftParams p) {
  const SoftValueBound b = soft_value_bound(mdp, max_bonus, p);
  if (b.bound <= kMaxSoftValueBound) return "";  // NaN is refused too
  using core::format_double;
  return "the soft values overflow a double: |Q*| <= (max|r| + beta max I + alpha log A) / "
         "(1 - gamma) = (" +
         format_double(b.max_reward) + " + " + format_double(b.bonus_term) + " + " +
         format_double(b.entropy_term) + ") / (1 - " + format_double(mdp.gamma) +
         ") = " + format_double(b.bound) + ", above the " + format_double(kMaxSoftValueBound) +
         " the operators keep finite (alpha = " + format_double(p.alpha) +
         ", beta = " + format_double(p.beta) + ", max I = " + format_double(max_bonus) +
         "); rescale the rewards or lower alpha or beta";
}

void validate_soft(const SparseMdp& mdp, const QTable& bonus, SoftParams p) {
  if (!(p.alpha >= 0.0) || !std::isfinite(p.alpha))
    usage_fail("alpha must be finite and >= 0 (0 = hard max), got " + core::format_double(p.alpha));
  if (!(p.beta >= 0.0) || !std::isfinite(p.beta))
    usage_fail("beta must be finite and >= 0, got " + core::format_double(p.beta));
  if (bonus.size() != 0) {
    if (bonus.rows() != mdp.num_states || bonus.cols() != mdp.num_actions)
      usage_fail("the information bonus must be " + std::to_string(mdp.num_states) + "x" +
                 std::to_string(mdp.num_actions) + ", got " + std::to_string(bonus.rows()) + "x" +
                 std::to_string(bonus.cols()));
    if (!(bonus.array() >= 0.0).all() || !bonus.allFinite())
      usage_fail("the information bonus must be finite and >= 0 everywhere");
  }
  const std::string overflow =
      soft_value_overflow(mdp, bonus.size() == 0 ? 0.0 : bonus.maxCoeff(), p);
  if (!overflow.empty()) usage_fail(overflow);
}

void soft_state_value_into(const QTable& q, const QTable& bonus, SoftParams p, Eigen::VectorXd& v,
                           SoftValueScratch& scratch) {
  // Flat arrays of exponents, so Eigen's vectorised exp and log run over all entries at once (a
  // scalar std::exp per (s, a) made the sweep compute-bound: docs/performance.md, Tabular).
  const bool plain = bonus.size() == 0 || p.beta == 0.0;
  const auto S = static_cast<Eigen::Index>(q.rows());
  const auto A = static_cast<Eigen::Index>(q.cols());
  v.resize(S);
  const double* qp = q.data();
  const double* bp = plain ? nullptr : bonus.data();
  const double beta = p.beta;
  Eigen::ArrayXd& z = scratch.exponents;
  if (A == 2) {
    // Two actions: V = max + α log(1 + exp(−|x₀ − x₁| / α)), one exp and one log per state.
    if (p.alpha == 0.0) {
      for (Eigen::Index s = 0; s < S; ++s) {
        const double x0 = plain ? qp[2 * s] : qp[2 * s] + beta * bp[2 * s];
        const double x1 = plain ? qp[2 * s + 1] : qp[2 * s + 1] + beta * bp[2 * s + 1];
        v[s] = std::max(x0, x1);
      }
      return;
    }
    const double neg_inv_alpha = -1.0 / p.alpha;
    // below α ≈ 5.6e-309 the inverse overflows (0 · inf would be NaN at a tie): divide instead
    const bool divide = !std::isfinite(neg_inv_alpha);
    z.resize(S);
    for (Eigen::Index s = 0; s < S; ++s) {
      const double x0 = plain ? qp[2 * s] : qp[2 * s] + beta * bp[2 * s];
      const double x1 = plain ? qp[2 * s + 1] : qp[2 * s + 1] + beta * bp[2 * s + 1];
      v[s] = std::max(x0, x1);
      // ≤ 0: nothing overflows however small α is
      z[s] = divide ? -std::abs(x0 - x1) / p.alpha : std::abs(x0 - x1) * neg_inv_alpha;
    }
    // two passes: exp and log fused in one loop spill their polynomial constants (measured slower)
    z = z.exp();
    v.array() += p.alpha * (1.0 + z).log();
    return;
  }
  z.resize(S * A);
  for (Eigen::Index s = 0; s < S; ++s) {
    double top = -std::numeric_limits<double>::infinity();
    for (Eigen::Index a = 0; a < A; ++a) {
      const Eigen::Index k = s * A + a;
      const double x = plain ? qp[k] : qp[k] + beta * bp[k];
      z[k] = x;
      top = std::max(top, x);
    }
    v[s] = top;
  }
  if (p.alpha == 0.0) return;
  // max-shifted: every exponent is ≤ 0, so nothing overflows however small α is
  const double inv_alpha = 1.0 / p.alpha;
  if (std::isfinite(inv_alpha)) {
    for (Eigen::Index s = 0; s < S; ++s)
      z.segment(s * A, A) = (z.segment(s * A, A) - v[s]) * inv_alpha;
  } else {
    // α below ≈ 5.6e-309: its inverse overflows (0 · inf would be NaN at the max), so divide
    for (Eigen::Index s = 0; s < S; ++s)
      z.segment(s * A, A) = (z.segment(s * A, A) - v[s]) / p.alpha;
  }
  z = z.exp();
  Eigen::ArrayXd& sums = scratch.sums;
  sums.resize(S);
  for (Eigen::Index s = 0; s < S; ++s) sums[s] = z.segment(s * A, A).sum();
  v.array() += p.alpha * sums.log();  // vectorised log too
}

Eigen::VectorXd soft_state_value(const QTable& q, const QTable& bonus, SoftParams p) {
  Eigen::VectorXd v;
  SoftValueScratch scratch;
  soft_state_value_into(q, bonus, p, v, scratch);
  return v;
}

Policy soft_improvement(const QTable& q, const QTable& bonus, SoftParams p) {
  const auto S = static_cast<Index>(q.rows());
  const auto A = static_cast<Index>(q.cols());
  Policy pi(S, A);
  for (Index s = 0; s < S; ++s) {
    double m = -std::numeric_limits<double>::infinity();
    for (Index a = 0; a < A; ++a) m = std::max(m, shifted(q, bonus, p.beta, s, a));
    double sum = 0.0;
    for (Index a = 0; a < A; ++a) {
      const double x = shifted(q, bonus, p.beta, s, a);
      pi(s, a) = p.alpha == 0.0 ? (x == m ? 1.0 : 0.0) : std::exp((x - m) / p.alpha);
      sum += pi(s, a);
    }
    pi.row(s) /= sum;
  }
  return pi;
}

Eigen::VectorXd policy_state_value(const QTable& q, const Policy& pi, const QTable& bonus,
                                   SoftParams p) {
  const auto S = static_cast<Index>(q.rows());
  const auto A = static_cast<Index>(q.cols());
  Eigen::VectorXd v(S);
  for (Index s = 0; s < S; ++s) {
    double sum = 0.0;
    for (Index a = 0; a < A; ++a) {
      const double w = pi(s, a);
      if (w <= 0.0) continue;  // 0 log 0 = 0
      sum += w * (shifted(q, bonus, p.beta, s, a) - p.alpha * std::log(w));
    }
    v[s] = sum;
  }
  return v;
}

namespace {

// The one-successor backup as a separate loop over restrict pointers, so the compiler may gather
// V with vector instructions.
void backup_one_successor(std::int64_t rows, const Index* __restrict next,
                          const double* __restrict prob, const double* __restrict r,
                          const double* __restrict v, double g, double* __restrict o) {
  for (std::int64_t k = 0; k < rows; ++k) o[k] = r[k] + g * prob[k] * v[next[k]];
}

}  // namespace

void bellman_backup_into(const SparseMdp& m, const Eigen::VectorXd& v, QTable& out) {
  if (out.rows() != m.num_states || out.cols() != m.num_actions)
    out.resize(m.num_states, m.num_actions);
  const std::int64_t rows = static_cast<std::int64_t>(m.num_states) * m.num_actions;
  const std::int64_t* start = m.row_start.data();
  const Index* next = m.next_state.data();
  const double* prob = m.probability.data();
  const double* r = m.reward.data();
  const double* vp = v.data();
  double* o = out.data();
  const double g = m.gamma;
  if (m.num_transitions() == rows) {
    // Deterministic MDPs (DeepSea, chains): every row has exactly one successor, no inner loop.
    backup_one_successor(rows, next, prob, r, vp, g, o);
    return;
  }
  for (std::int64_t k = 0; k < rows; ++k) {
    double acc = 0.0;
    for (std::int64_t j = start[k]; j < start[k + 1]; ++j) acc += prob[j] * vp[next[j]];
    o[k] = r[k] + g * acc;
  }
}

QTable bellman_backup(const SparseMdp& m, const Eigen::VectorXd& v) {
  QTable out(m.num_states, m.num_actions);
  bellman_backup_into(m, v, out);
  return out;
}

QTable apply_soft_optimality(const SparseMdp& m, const QTable& q, const QTable& bonus,
                             SoftParams p) {
  return bellman_backup(m, soft_state_value(q, bonus, p));
}

QTable apply_soft_evaluation(const SparseMdp& m, const QTable& q, const Policy& pi,
                             const QTable& bonus, SoftParams p) {
  return bellman_backup(m, policy_state_value(q, pi, bonus, p));
}

double sup_distance(const QTable& x, const QTable& y) {
  if (x.rows() != y.rows() || x.cols() != y.cols()) fail("sup_distance: shapes differ");
  return x.size() == 0 ? 0.0 : (x - y).cwiseAbs().maxCoeff();
}

namespace {

// The solvers' guard for what validate_soft's bound did not foresee: a Q that left the doubles.
[[noreturn]] void overflowed(std::int64_t sweeps) {
  fail("soft value iteration overflowed: Q is not finite after " + std::to_string(sweeps) +
       " sweeps although every input is (the soft values leave a double's range)");
}

template <class Step>
IterationResult iterate(const SparseMdp& m, const IterationOptions& o, QTable q, Step&& step) {
  if (!(o.tolerance > 0.0))
    usage_fail("tolerance must be > 0, got " + core::format_double(o.tolerance));
  if (o.max_iterations < 1)
    usage_fail("max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  IterationResult res;
  if (o.keep_history) res.history.push_back(q);
  QTable next(m.num_states, m.num_actions);
  // a step δ bounds the error of the new iterate by γ/(1−γ)·δ
  const double factor = m.gamma / (1.0 - m.gamma);
  while (res.iterations < o.max_iterations) {
    if (o.should_stop && o.should_stop()) throw Interrupted("soft value iteration: interrupted");
    step(q, next);
    const double d = sup_distance(next, q);
    if (!std::isfinite(d)) overflowed(res.iterations + 1);
    q.swap(next);
    ++res.iterations;
    res.steps.push_back(d);
    if (o.keep_history) res.history.push_back(q);
    if (factor * d <= o.tolerance) {
      res.converged = true;
      break;
    }
  }
  if (!q.allFinite()) overflowed(res.iterations);
  res.q = std::move(q);
  return res;
}

}  // namespace

IterationResult soft_value_iteration(const SparseMdp& m, const QTable& bonus, SoftParams p,
                                     const IterationOptions& o, const QTable& initial) {
  validate_soft(m, bonus, p);
  QTable q0 = initial.size() == 0 ? QTable::Zero(m.num_states, m.num_actions) : initial;
  if (q0.rows() != m.num_states || q0.cols() != m.num_actions)
    usage_fail("soft_value_iteration: the initial Q must be S x A");
  Eigen::VectorXd v(m.num_states);
  SoftValueScratch scratch;
  return iterate(m, o, std::move(q0), [&](const QTable& q, QTable& out) {
    soft_state_value_into(q, bonus, p, v, scratch);
    bellman_backup_into(m, v, out);
  });
}

void validate_policy(const SparseMdp& m, const Policy& pi) {
  if (pi.rows() != m.num_states || pi.cols() != m.num_actions)
    usage_fail("the policy must be " + std::to_string(m.num_states) + "x" +
               std::to_string(m.num_actions));
  for (Index s = 0; s < m.num_states; ++s) {
    if (!(pi.row(s).array() >= 0.0).all() || !(pi.row(s).array() <= 1.0).all())
      usage_fail("policy row " + std::to_string(s) + " has a probability outside [0, 1]");
    const double sum = pi.row(s).sum();
    if (std::abs(sum - 1.0) > 1e-9)
      usage_fail("policy row " + std::to_string(s) + " sums to " + core::format_double(sum) +
                 ", must sum to 1");
  }
}

IterationResult soft_policy_evaluation_iterative(const SparseMdp& m, const Policy& pi,
                                                 const QTable& bonus, SoftParams p,
                                                 const IterationOptions& o) {
  validate_soft(m, bonus, p);
  validate_policy(m, pi);
  Eigen::VectorXd v(m.num_states);
  return iterate(m, o, QTable::Zero(m.num_states, m.num_actions),
                 [&](const QTable& q, QTable& out) {
                   v = policy_state_value(q, pi, bonus, p);
                   bellman_backup_into(m, v, out);
                 });
}

QTable soft_policy_evaluation_exact(const SparseMdp& m, const Policy& pi, const QTable& bonus,
                                    SoftParams p) {
  validate_soft(m, bonus, p);
  validate_policy(m, pi);
  const Index S = m.num_states, A = m.num_actions;
  // V = c + γ P_π V with c(s) = Σ_a π(a|s) [r − α log π + β I]
  Eigen::VectorXd c = Eigen::VectorXd::Zero(S);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(S + m.num_transitions()));
  for (Index s = 0; s < S; ++s) {
    t.emplace_back(s, s, 1.0);
    for (Index a = 0; a < A; ++a) {
      const double w = pi(s, a);
      if (w <= 0.0) continue;
      const double bonus_sa = bonus.size() == 0 ? 0.0 : p.beta * bonus(s, a);
      c[s] += w * (m.reward(s, a) - p.alpha * std::log(w) + bonus_sa);
      const std::int64_t k = m.row(s, a);
      for (std::int64_t j = m.row_start[k]; j < m.row_start[k + 1]; ++j)
        t.emplace_back(s, m.next_state[j], -m.gamma * w * m.probability[j]);
    }
  }
  Eigen::SparseMatrix<double> M(S, S);
  M.setFromTriplets(t.begin(), t.end());  // duplicates are summed
  M.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(M);
  if (lu.info() != Eigen::Success) fail("exact soft policy evaluation: sparse LU failed");
  const Eigen::VectorXd v = lu.solve(c);
  if (lu.info() != Eigen::Success || !v.allFinite())
    fail("exact soft policy evaluation: the linear solve failed");
  // Q(s,a) = r + γ P V; the entropy and bonus of state s are in V(s), not in Q(s, ·)
  return bellman_backup(m, v);
}

PolicyIterationResult soft_policy_iteration(const SparseMdp& m, const QTable& bonus, SoftParams p,
                                            const IterationOptions& o, const Policy& initial) {
  validate_soft(m, bonus, p);
  if (o.max_iterations < 1)
    usage_fail("max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  PolicyIterationResult res;
  res.policy = initial.size() == 0
                   ? Policy::Constant(m.num_states, m.num_actions, 1.0 / m.num_actions)
                   : initial;
  validate_policy(m, res.policy);
  res.q = soft_policy_evaluation_exact(m, res.policy, bonus, p);
  res.q_history.push_back(res.q);
  while (res.iterations < o.max_iterations) {
    if (o.should_stop && o.should_stop()) throw Interrupted("soft policy iteration: interrupted");
    Policy next = soft_improvement(res.q, bonus, p);
    QTable q = soft_policy_evaluation_exact(m, next, bonus, p);
    ++res.iterations;
    const double d = sup_distance(q, res.q);
    const bool same_policy = (next - res.policy).cwiseAbs().maxCoeff() == 0.0;
    res.policy = std::move(next);
    res.q = std::move(q);
    res.q_history.push_back(res.q);
    if (d <= o.tolerance || same_policy) {
      res.converged = true;
      break;
    }
  }
  return res;
}

Eigen::VectorXd finite_horizon_optimal_values(const SparseMdp& m, std::int64_t horizon) {
  if (horizon < 0) usage_fail("horizon must be >= 0, got " + std::to_string(horizon));
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.num_states);
  for (std::int64_t h = 0; h < horizon; ++h) {
    Eigen::VectorXd next(m.num_states);
    for (Index s = 0; s < m.num_states; ++s) {
      double best = -std::numeric_limits<double>::infinity();
      for (Index a = 0; a < m.num_actions; ++a) {
        const std::int64_t k = m.row(s, a);
        double acc = m.reward(s, a);
        for (std::int64_t j = m.row_start[k]; j < m.row_start[k + 1]; ++j)
          acc += m.probability[j] * v[m.next_state[j]];
        best = std::max(best, acc);
      }
      next[s] = best;
    }
    v.swap(next);
  }
  return v;
}

QTable load_bonus_csv(const std::filesystem::path& path, Index num_states, Index num_actions) {
  const core::CsvTable t = core::read_csv(path);
  const std::size_t cs = t.column("state"), ca = t.column("action"), cb = t.column("bonus");
  QTable bonus = QTable::Zero(num_states, num_actions);
  std::vector<char> seen(static_cast<std::size_t>(num_states * num_actions), 0);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string where = path.string() + ":" + std::to_string(t.lines[r]);
    auto index = [&](std::size_t col, Index n, const char* name) {
      const auto v = core::parse_int64(t.rows[r][col]);
      if (!v || *v < 0 || *v >= n) {
        usage_fail(where + ": " + name + " '" + t.rows[r][col] + "' must be an integer in [0, " +
                   std::to_string(n - 1) + "]");
      }
      return static_cast<Index>(*v);
    };
    const Index s = index(cs, num_states, "state"), a = index(ca, num_actions, "action");
    const double b = core::parse_double_field(t, r, cb, path.string());
    if (!(b >= 0.0)) {
      usage_fail(where + ": bonus " + core::format_double(b) +
                 " must be >= 0 (an information gain)");
    }
    char& mark = seen[static_cast<std::size_t>(s * num_actions + a)];
    if (mark != 0) {
      usage_fail(where + ": (state " + std::to_string(s) + ", action " + std::to_string(a) +
                 ") is listed twice");
    }
    mark = 1;
    bonus(s, a) = b;
  }
  return bonus;
}

}  // namespace maxinfo::tabular
