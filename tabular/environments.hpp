// Built-in environments as SparseMdps with an episode length: RiverSwim (two variants), bsuite's
// DeepSea, rlberry's Chain, random Garnet MDPs and a sparse-goal gridworld (docs/tabular.md).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/tabular/mdp.hpp"

namespace maxinfo::tabular {

/// Parameters of a built-in environment; 0 (or a negative probability) means the env's default.
struct EnvParams {
  /// The registry name (see list_environments).
  std::string name = "deepsea";
  std::int64_t size = 0;            // chain length, DeepSea N, Garnet S, gridworld side
  std::int64_t actions = 0;         // Garnet A (default 4)
  std::int64_t branching = 0;       // Garnet successors per (s, a) (default 3)
  double fail_prob = -1.0;          // Chain: the move goes the other way (default 0.1)
  double slip = -1.0;               // gridworld: a uniformly random move instead (default 0)
  std::uint64_t mapping_seed = 42;  // DeepSea action mapping (bsuite's sweep uses 42)
  bool randomize_actions = true;    // DeepSea: false = action 1 is right everywhere (debug)
  std::uint64_t seed = 0;           // Garnet draw
  std::int64_t horizon = 0;         // episode length (default per env)
  double gamma = 0.99;              // the MDP's discount, for planning and the checks
};

/// The env.* keys of a config (every environment shares them), declared once: name, then each
/// parameter with its default (~ for the env's own), what it accepts and its doc. parse(env
/// block, "env") reads them into EnvParams (gamma, a top-level key, is left as it is); a ~ size,
/// actions, branching or horizon reads as 0, the env's default, and a 0 is refused like any
/// value below 1. `maxinfo list keys tabular-run` and Python's env keys come from it.
const core::OptionSchema<EnvParams>& env_options();

/// The memory a tabular run may plan for (8 GiB): make_environment refuses an env whose
/// estimated_run_bytes exceed it before allocating anything.
inline constexpr double kMaxRunBytes = 8.0 * 1024 * 1024 * 1024;

/// An estimate of the bytes a run on an MDP with S states, A actions and `transitions` stored
/// (s, a, s') entries needs: per (s, a) the MDP's row offset and reward and about eight tables of
/// doubles (Q, V, policies, counts of the solvers and agents); per transition an index and a
/// probability, twice (the builder's copy and the MDP's).
double estimated_run_bytes(double S, double A, double transitions);

/// An environment: the true MDP, its episode length and what the experiment reports need.
struct Environment {
  std::string name;         // registry name
  std::string description;  // with its parameters, e.g. "deepsea N=10 mapping_seed=42"
  /// The true MDP, with γ = params.gamma.
  SparseMdp mdp;
  /// The episode length H in steps.
  std::int64_t horizon = 0;
  std::vector<std::uint8_t> terminal;  // per state: entering it ends the episode (absorbing, r = 0)
  std::vector<std::uint8_t>
      bad_action;  // per (s, a): bsuite's "bad episode" (DeepSea: left on the diagonal)
  double optimal_return = 0.0;  // max expected return of one episode from ρ0
};

/// What --help and `maxinfo list envs` say of an environment.
struct EnvInfo {
  /// The registry name and a one-line description.
  std::string name, description;
  std::vector<std::pair<std::string, std::string>> params;  // key, default
};

/// One registry entry: what the environment is, and its builder. build(params, e) fills e.mdp
/// (γ = params.gamma), e.horizon (params.horizon, or the env's default when 0), e.description
/// and, where the env has them, e.terminal and e.bad_action, from the shared env.* keys of
/// params; a bad one throws UsageError naming it. make_environment does the rest.
struct EnvironmentEntry {
  EnvInfo info;
  std::function<void(const EnvParams& params, Environment& e)> build;
};

/// Every environment's entry, the built-in six first, then the registered ones in order.
const core::Registry<EnvironmentEntry>& environment_registry();

/// Adds an environment (call it from a static initialiser of its file); an empty or taken name,
/// or no build, throws Error. Returns true, so `const bool registered = register_environment(...)`
/// reads well.
bool register_environment(EnvironmentEntry entry);

/// Every registered environment with its parameters: the built-in six first.
std::vector<EnvInfo> list_environments();

/// Builds a registered environment, then checks its horizon and fills the default terminal and
/// bad-action flags and the optimal return; an unknown name throws the registry's UsageError
/// ("config key 'env.name': unknown environment 'X'; did you mean 'Y'? known: ..."), a bad
/// parameter one naming the config key (env.KEY), the value and what is allowed.
Environment make_environment(const EnvParams& params);

/// bsuite's DeepSea action mapping: numpy RandomState(seed).binomial(1, 0.5, [N, N]) row-major,
/// reproduced as MT19937 with 53-bit doubles and binomial inversion (1 iff u > 0.5).
std::vector<std::uint8_t> deepsea_action_mapping(std::int64_t size, std::uint64_t seed);

/// DeepSea's state index of cell (row, column), column ≤ row; the terminal is N(N+1)/2.
/// row == size gives the terminal whatever the column; nothing is range-checked.
Index deepsea_state(std::int64_t size, std::int64_t row, std::int64_t column);

/// The two-state MDP of pymdptoolbox's small() example (γ = 0.9), with golden soft values.
SparseMdp two_state_example(double gamma = 0.9);

}  // namespace maxinfo::tabular
