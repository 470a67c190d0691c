// Soft value iteration with an information bonus on an MDP built in code, then the six
// Theorem 3.1 checks of `maxinfo tabular check` on it (docs/theory.md §4).
#include <cstdio>

#include <maxinfo/tabular/checks.hpp>
#include <maxinfo/tabular/mdp.hpp>
#include <maxinfo/tabular/soft_bellman.hpp>

int main() {
  namespace mt = maxinfo::tabular;
  // A 5-state chain: action 1 moves right with probability 0.7, action 0 moves left; the last
  // state pays 1, the first 0.05 (a RiverSwim in miniature).
  const mt::Index S = 5;
  mt::MdpBuilder builder(S, 2, 0.9, "example chain");
  for (mt::Index s = 0; s < S; ++s) {
    builder.add_transition(s, 0, s > 0 ? s - 1 : 0, 1.0);
    builder.add_transition(s, 1, s + 1 < S ? s + 1 : s, 0.7);
    builder.add_transition(s, 1, s, 0.3);
  }
  builder.set_reward(0, 0, 0.05);
  builder.set_reward(S - 1, 1, 1.0);
  const mt::SparseMdp mdp = builder.build();

  // The bonus: the Dirichlet information gain after 10 draws per (s, a).
  const auto posterior = mt::sampled_posterior(mdp, 10, 1.0, 3);
  const mt::SoftParams params{0.1, 0.5};  // α (entropy), β (information weight)
  const auto vi = mt::soft_value_iteration(mdp, posterior.information_gain, params, {});
  const auto pi = mt::soft_improvement(vi.q, posterior.information_gain, params);
  std::printf("soft VI: %lld iterations; π(right | s) =", static_cast<long long>(vi.iterations));
  for (mt::Index s = 0; s < S; ++s) std::printf(" %.3f", pi(s, 1));
  std::printf("\n");

  mt::CheckOptions options;
  options.params = params;
  const mt::CheckReport report = mt::run_theory_checks(mdp, options);
  for (const auto& row : report.rows) {
    std::printf("%-28s %-40s measured %-12.4g bound %-12.4g %s\n", row.check.c_str(),
                row.quantity.c_str(), row.measured, row.bound, row.pass ? "pass" : "FAIL");
  }
  return vi.converged && report.all_pass ? 0 : 1;
}
