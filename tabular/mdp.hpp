// A finite discounted MDP with sparse transitions: the read-only model every tabular routine takes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "maxinfo/core/rng.hpp"

namespace maxinfo::tabular {

/// A state or action index.
using Index = std::int32_t;
/// A table over (state, action), row-major so that row s*A + a of the transition list matches.
using QTable = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// A stochastic policy π(a|s) as an S×A table whose rows sum to 1.
using Policy = QTable;

/// (S, A, P, r, γ, ρ0) with P in compressed rows: the successors of (s, a) are
/// next_state[row_start[k] .. row_start[k+1]) with k = s*A + a.
struct SparseMdp {
  /// S ≥ 1.
  Index num_states = 0;
  /// A ≥ 1.
  Index num_actions = 0;
  /// The discount γ ∈ [0, 1).
  double gamma = 0.9;
  std::vector<std::int64_t> row_start;  // S*A + 1 offsets
  std::vector<Index> next_state;        // sorted and distinct within each row
  std::vector<double> probability;      // P(s'|s, a), each row sums to 1
  QTable reward;                        // r(s, a), the expected reward
  Eigen::VectorXd initial;              // ρ0(s)

  /// The row index of (s, a) in the transition lists.
  std::int64_t row(Index s, Index a) const {
    return static_cast<std::int64_t>(s) * num_actions + a;
  }
  /// The number of stored (s, a, s') entries.
  std::int64_t num_transitions() const { return static_cast<std::int64_t>(next_state.size()); }
};

/// Throws UsageError naming `source` and the first violation: sizes, γ ∉ [0, 1), a probability
/// outside [0, 1], a row not summing to 1 within 1e-9, a successor out of range, a non-finite
/// reward or an initial distribution that is not one.
void validate(const SparseMdp& mdp, const std::string& source = "MDP");

/// The most memory an MDP's per-(state, action) tables may take before it is refused.
inline constexpr double kMaxMdpTableBytes = 8.0 * 1024 * 1024 * 1024;

/// The bytes the per-(s, a) tables of an S × A MDP and its solvers take (rewards, Q, V, π
/// and their work copies: about ten doubles per pair).
inline double mdp_table_bytes(double S, double A) {
  return S * A * 80.0 + S * 16.0;
}

/// Collects transitions (duplicates of one (s, a, s') add up) and builds a validated SparseMdp.
class MdpBuilder {
 public:
  /// S ≥ 1, A ≥ 1, γ ∈ [0, 1) and mdp_table_bytes(S, A) ≤ kMaxMdpTableBytes, else UsageError;
  /// rewards start at 0, ρ0 at state 0.
  MdpBuilder(Index num_states, Index num_actions, double gamma, std::string source = "MDP");
  /// Adds probability p to the transition (s, a) → s'; indices are checked here.
  void add_transition(Index s, Index a, Index next, double p);
  /// Sets r(s, a).
  void set_reward(Index s, Index a, double r);
  /// Sets the whole initial distribution (size S).
  void set_initial(const Eigen::VectorXd& initial);
  /// Sorts, merges and validates; throws UsageError naming the source on any violation.
  SparseMdp build() const;

 private:
  struct Entry {
    Index s, a, next;
    double p;
  };
  void check_state(Index s, const char* what) const;
  void check_action(Index a) const;

  Index num_states_, num_actions_;
  double gamma_;
  std::string source_;
  std::vector<Entry> entries_;
  QTable reward_;
  Eigen::VectorXd initial_;
};

/// Reads an MDP from the YAML format of docs/tabular.md (transitions inline or in a CSV of
/// state,action,next_state,probability named relative to the file); errors name file and key.
SparseMdp load_mdp_file(const std::filesystem::path& path);

/// The MDP in the YAML format load_mdp_file reads (inline transitions, shortest round-trip
/// numbers).
std::string mdp_to_yaml(const SparseMdp& mdp);

/// A successor of (s, a) drawn from P(·|s, a).
Index sample_next_state(const SparseMdp& mdp, Index s, Index a, core::Rng& rng);

/// A state drawn from ρ0.
Index sample_initial_state(const SparseMdp& mdp, core::Rng& rng);

/// A copy of the MDP with another γ (validated); used to build broken operators in checks.
SparseMdp with_gamma(const SparseMdp& mdp, double gamma);

}  // namespace maxinfo::tabular
