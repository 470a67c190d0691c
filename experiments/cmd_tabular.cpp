// `maxinfo tabular check|run|sweep`: Theorem 3.1's checks on an MDP, exploration runs with regret
// and coverage, and bsuite's DeepSea sweep (docs/tabular.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/key_tables.hpp"
#include "experiments/plot.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/progress.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/tabular/checks.hpp"
#include "maxinfo/tabular/experiment.hpp"

namespace maxinfo::experiments {
namespace {

namespace tab = maxinfo::tabular;

// ---------- the keys, each declared once ----------

// The keys `maxinfo tabular run` and `sweep` (and compare's "tabular" experiment) read beside
// sweep.sizes, env.* and agent.*.
struct RunSettings {
  std::string experiment = "tabular";
  std::uint64_t seed = 0;
  double gamma = 0.99;
  std::int64_t episodes = 500, replicates = 5;
  std::vector<std::string> agents = {"q-learning",  "soft-q", "maxinfo-soft",
                                     "eps-maxinfo", "psrl",   "ucbvi"};
};

// A list of strings, refused in core::Config's words.
std::vector<std::string> string_list(const core::OptionsReader& r, const std::string& key) {
  const YAML::Node n = r.node(key);
  if (!n.IsSequence()) r.refuse(key, "a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      usage_fail("config key '" + r.dotted(key) + "[" + std::to_string(i) +
                 "]': expected a string, got " + core::describe_yaml(n[i]));
    out.push_back(n[i].Scalar());
  }
  return out;
}

// `agents`: at least one, each once, each a registered agent.
void read_agents(const core::OptionsReader& r, const std::string& key, RunSettings& s) {
  s.agents = string_list(r, key);
  if (s.agents.empty()) throw UsageError("config key 'agents': give at least one agent");
  std::set<std::string> seen;
  const YAML::Node blocks = r.node("agent");  // const: lookups must not add keys
  for (const std::string& n : s.agents) {
    if (!seen.insert(n).second)
      throw UsageError("config key 'agents': '" + n + "' is listed twice");
    if (!blocks[n].IsDefined()) tab::parse_agent(n, YAML::Node());  // the unknown-agent message
  }
}

// A discount, 0 <= gamma < 1.
bool is_discount(double g) {
  return g >= 0 && g < 1;
}

const core::OptionSchema<RunSettings>& run_options() {
  static const core::OptionSchema<RunSettings> schema = [] {
    using S = RunSettings;
    core::OptionSchema<S> s;
    s.text("experiment", &S::experiment, "tabular",
           "which experiment a config is for (maxinfo compare reads it)", "tabular")
        .seed("seed", &S::seed, "0", "master seed of every replicate's env and agent streams")
        .number("gamma", &S::gamma, "0.99",
                "the agents' planning / TD discount and the env's gamma", "0 <= gamma < 1",
                is_discount)
        .integer("episodes", &S::episodes, "500", "episodes per replicate", 1)
        .integer("replicates", &S::replicates, "5", "independent replicates per agent", 1)
        .option({.key = "agents",
                 .accepts = "a non-empty list of agents (maxinfo list tabular-agents), each once",
                 .default_yaml = "[q-learning, soft-q, maxinfo-soft, eps-maxinfo, psrl, ucbvi]",
                 .doc = "the agents run, in this order"},
                read_agents);
    return s;
  }();
  return schema;
}

// The key only `tabular sweep` reads.
struct SweepSettings {
  std::vector<std::int64_t> sizes = {4, 6, 8, 10, 12};
};

// sweep.sizes: the DeepSea sizes N, integers in [1, 2000], at least one.
void read_sweep_sizes(const core::OptionsReader& r, const std::string& key, SweepSettings& s) {
  const YAML::Node n = r.node(key);
  if (!n.IsSequence()) r.refuse(key, "a list of numbers");
  s.sizes.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto d = n[i].IsScalar() ? core::parse_double(n[i].Scalar()) : std::nullopt;
    if (!d)
      usage_fail("config key '" + r.dotted(key) + "[" + std::to_string(i) +
                 "]': expected a number, got " + core::describe_yaml(n[i]));
    if (*d != std::floor(*d) || *d < 1 || *d > 2000)
      r.refuse(key, "a list of integers in [1, 2000] (" + core::format_double(*d) + " is not one)");
    s.sizes.push_back(static_cast<std::int64_t>(*d));
  }
  if (s.sizes.empty()) r.refuse(key, "a non-empty list of sizes");
}

const core::OptionSchema<SweepSettings>& sweep_options() {
  static const core::OptionSchema<SweepSettings> schema = [] {
    core::OptionSchema<SweepSettings> s;
    s.option({.key = "sweep.sizes",
              .accepts = "a non-empty list of integers in [1, 2000]",
              .default_yaml = "[4, 6, 8, 10, 12]",
              .doc = "DeepSea N of `tabular sweep`; each runs min(episodes, 2^N + 100) episodes"},
             read_sweep_sizes);
    return s;
  }();
  return schema;
}

// The discount `check` and `solve` give a built-in env when gamma is ~.
constexpr double kCheckGamma = 0.9;

// check's and solve's gamma: ~ (nullopt) or a discount.
template <class T>
void optional_gamma(core::OptionSchema<T>& s, std::optional<double> T::*member) {
  s.option({.key = "gamma",
            .accepts = "~ or 0 <= gamma < 1",
            .default_yaml = "~",
            .doc = "the env's discount; ~ = 0.9 (an MDP file gives its own: a gamma set here must "
                   "equal it)"},
           [member](const core::OptionsReader& r, const std::string& k, T& o) {
             o.*member = r.has(k) ? std::optional(r.number(k, is_discount, "0 <= gamma < 1"))
                                  : std::nullopt;
           });
}

// The keys `maxinfo tabular check` reads beside env.*.
struct CheckSettings {
  std::uint64_t seed = 0;
  std::string mdp;
  std::optional<double> gamma;
  double alpha = 0.1, beta = 0.5;
  std::int64_t bonus_samples = 10;
  double prior = 1.0;
  std::int64_t pairs = 50;
};

// `mdp`: check's and solve's MDP file.
template <class T>
void mdp_file(core::OptionSchema<T>& s) {
  s.text("mdp", &T::mdp, "\"\"", "an MDP file (docs/tabular.md); \"\" = the built-in env below",
         "a file path, or empty");
}

const core::OptionSchema<CheckSettings>& check_options() {
  static const core::OptionSchema<CheckSettings> schema = [] {
    using S = CheckSettings;
    core::OptionSchema<S> s;
    s.seed("seed", &S::seed, "0", "the seed of the bonus draws and the random Q pairs");
    mdp_file(s);
    optional_gamma(s, &S::gamma);
    s.positive("alpha", &S::alpha, "0.1", "entropy temperature")
        .number("beta", &S::beta, "0.5", "information weight", "a number >= 0",
                [](double b) { return b >= 0; })
        .integer("bonus_samples", &S::bonus_samples, "10",
                 "I(s,a) = the Dirichlet gain after this many seeded draws per (s, a)", 0)
        .positive("prior", &S::prior, "1", "that posterior's Dirichlet prior per successor")
        .option({.key = "pairs",
                 .accepts = "a positive integer below 2^31",
                 .default_yaml = "50",
                 .doc = "random Q pairs for the contraction check"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  o.pairs = r.integer(k, 1);
                  if (o.pairs > std::numeric_limits<int>::max())
                    r.refuse(k, "a positive integer below 2^31");
                });
    return s;
  }();
  return schema;
}

// The keys `maxinfo tabular solve` reads beside env.*.
struct SolveSettings {
  std::string mdp;
  std::optional<double> gamma;
  double alpha = 0.1, beta = 1.0;
  std::string bonus;
  double tolerance = 1e-10;
};

const core::OptionSchema<SolveSettings>& solve_options() {
  static const core::OptionSchema<SolveSettings> schema = [] {
    using S = SolveSettings;
    core::OptionSchema<S> s;
    mdp_file(s);
    optional_gamma(s, &S::gamma);
    s.number("alpha", &S::alpha, "0.1",
             "entropy temperature (0 = the hard-optimal Q, V and greedy pi)",
             "a number >= 0 (0 = hard-optimal)", [](double a) { return a >= 0; })
        .number("beta", &S::beta, "1.0", "information weight on the bonus", "a number >= 0",
                [](double b) { return b >= 0; })
        .text("bonus", &S::bonus, "\"\"",
              "a CSV state,action,bonus of I(s, a) >= 0 (unlisted pairs 0); \"\" = I = 0",
              "a file path, or empty")
        .positive("tolerance", &S::tolerance, "1e-10",
                  "value iteration stops once the bound on ||Q_k - Q*|| is below this");
    return s;
  }();
  return schema;
}

// rows with prefix in front of each key ("env." + "size").
std::vector<core::OptionDoc> prefixed(std::vector<core::OptionDoc> rows,
                                      const std::string& prefix) {
  for (core::OptionDoc& d : rows) d.key = prefix + d.key;
  return rows;
}

// first's rows, then the env.* keys: a command's keys.
template <class... Parts>
std::vector<core::OptionDoc> with_env(std::vector<core::OptionDoc> first, const Parts&... more) {
  (first.insert(first.end(), more.begin(), more.end()), ...);
  const std::vector<core::OptionDoc> env = prefixed(tab::env_options().docs(), "env.");
  first.insert(first.end(), env.begin(), env.end());
  return first;
}

// Every key of `maxinfo tabular run` and `sweep`, in the order of its defaults (config.yaml's).
std::vector<core::OptionDoc> run_keys() {
  std::vector<core::OptionDoc> keys = with_env(run_options().docs(), sweep_options().docs());
  for (const tab::AgentInfo& a : tab::list_agents())
    for (const core::OptionDoc& d : prefixed(a.options, "agent." + a.name + ".")) keys.push_back(d);
  return keys;
}

std::vector<core::OptionDoc> check_keys() {
  return with_env(check_options().docs());
}

std::vector<core::OptionDoc> solve_keys() {
  return with_env(solve_options().docs());
}

const bool key_tables_registered =
    register_key_table({.name = "tabular-run",
                        .description = "maxinfo tabular run and sweep: the run's keys, "
                                       "sweep.sizes, env.* and every agent's agent.NAME.* keys",
                        .keys = run_keys}) &&
    register_key_table({.name = "tabular-check",
                        .description = "maxinfo tabular check: the checks' keys and env.*",
                        .keys = check_keys}) &&
    register_key_table({.name = "tabular-solve",
                        .description = "maxinfo tabular solve: the solver's keys and env.*",
                        .keys = solve_keys});

// Every key `maxinfo tabular run` (and compare's "tabular") accepts, with its default.
YAML::Node run_defaults() {
  return core::defaults_of(run_keys(), core::NestedStyle::block);
}

YAML::Node check_defaults() {
  return core::defaults_of(check_keys(), core::NestedStyle::block);
}

YAML::Node solve_defaults() {
  return core::defaults_of(solve_keys(), core::NestedStyle::block);
}

// The env.* keys of cfg with the discount gamma.
tab::EnvParams env_params(const core::Config& cfg, double gamma) {
  tab::EnvParams p = tab::env_options().parse(cfg.node("env"), "env");
  p.gamma = gamma;
  return p;
}

// The agents of `agents`, each parsed once from its agent.NAME block.
std::vector<tab::AgentSpec> agent_specs(const core::Config& cfg, const RunSettings& s) {
  std::vector<tab::AgentSpec> specs;
  const YAML::Node blocks = cfg.node("agent");
  for (const std::string& a : s.agents) specs.push_back(tab::parse_agent(a, blocks[a]));
  return specs;
}

// The resolved config with every ~ schedule replaced by the one that ran.
std::string resolved_yaml(const core::Config& cfg, const std::vector<tab::AgentSpec>& agents) {
  YAML::Node root = YAML::Clone(cfg.root());
  for (const tab::AgentSpec& a : agents) root["agent"][a.name] = a.resolved;
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::string env_help() {
  std::ostringstream o;
  o << "Environments (--env NAME or env.name; parameters env.KEY, default in brackets):\n";
  for (const tab::EnvInfo& e : tab::list_environments()) {
    o << "  " << std::left << std::setw(13) << e.name << e.description << "\n"
      << std::string(15, ' ');
    for (const auto& [k, v] : e.params) o << k << " [" << v << "]  ";
    o << "\n";
  }
  return o.str();
}

std::string agent_help() {
  std::ostringstream o;
  o << "Agents (--agents a,b; parameters agent.NAME.KEY, defaults shown):\n";
  for (const tab::AgentInfo& a : tab::list_agents()) {
    o << "  " << a.name << ": " << a.description << "\n";
    for (const core::OptionDoc& d : a.options) {
      const std::string setting = d.key + ": " + d.default_yaml;
      o << "      " << std::left << std::setw(20) << setting << " # " << d.doc << "\n";
    }
  }
  return o.str();
}

// ---------- run ----------

std::string curve_plot(const std::vector<std::string>& agents, int value_col, int se_col,
                       const std::string& ylabel, const std::string& title, bool log_y) {
  std::ostringstream s;
  s << "set key top left box opaque\nset grid\nset xlabel 'episode'\nset ylabel "
    << gnuplot_quote(ylabel) << "\n"
    << "set title " << gnuplot_quote(title) << " noenhanced\n"
    << (log_y ? "set logscale y\n" : "");
  BandStyle style;
  style.data = "curves.dat";
  style.mean_col = value_col;
  style.se_col = se_col;
  style.noenhanced_titles = true;
  s << mean_se_bands(style, agents);
  return s.str();
}

// A config written for another experiment (`maxinfo compare` reads `experiment`) is refused.
void require_tabular_experiment(const RunSettings& s) {
  if (const std::string& e = s.experiment; e != "tabular") {
    usage_fail("config key 'experiment' = '" + e + "': this config is for `maxinfo " + e +
               "`, not `maxinfo tabular run`");
  }
}

// Every agent over every replicate (tabular::run_experiment's streams), with a progress bar;
// logs[agent][replicate].
std::vector<std::vector<tab::EpisodeLog>> run_cells(const tab::Environment& env,
                                                    const std::vector<tab::AgentSpec>& specs,
                                                    const tab::ExperimentOptions& options,
                                                    const RunContext& ctx) {
  core::Progress progress(ctx.label.empty() ? "tabular run" : ctx.label,
                          static_cast<std::int64_t>(specs.size()) * options.replicates, ctx.quiet);
  tab::ExperimentOptions with_progress = options;
  with_progress.cell_done = [&progress] { progress.advance(); };
  auto logs = tab::run_experiment(env, specs, with_progress);
  progress.finish();
  return logs;
}

// episodes.csv: the tidy table, one row per agent × replicate × episode.
void write_episodes_csv(const core::RunFolder& folder, const std::vector<std::string>& agents,
                        const std::vector<std::vector<tab::EpisodeLog>>& logs) {
  core::AtomicFile f(folder.path() / "episodes.csv");
  core::CsvWriter csv(f.stream(),
                      {"agent", "replicate", "episode", "return", "regret", "cumulative_regret",
                       "states_visited", "bad_episode", "information_weight"});
  for (std::size_t ai = 0; ai < agents.size(); ++ai)
    for (std::size_t r = 0; r < logs[ai].size(); ++r) {
      const tab::EpisodeLog& log = logs[ai][r];
      double cum = 0.0;
      for (std::size_t e = 0; e < log.returns.size(); ++e) {
        cum += log.regrets[e];
        csv.write(agents[ai], static_cast<std::int64_t>(r), static_cast<std::int64_t>(e + 1),
                  log.returns[e], log.regrets[e], cum, log.states_visited[e],
                  static_cast<int>(log.bad[e]), log.information_weight[e]);
      }
    }
  f.commit();
}

// One agent's block of curves.dat: per episode its regret and coverage, mean and se.
void write_curve_block(std::ostringstream& dat, const tab::AgentSummary& a) {
  for (std::size_t k = 0; k < a.cumulative_regret_mean.size(); ++k) {
    dat << k + 1 << ' ' << core::format_double(a.cumulative_regret_mean[k]) << ' '
        << core::format_double(a.cumulative_regret_se[k]) << ' '
        << core::format_double(a.states_visited_mean[k]) << ' '
        << core::format_double(a.states_visited_se[k]) << '\n';
  }
  dat << "\n\n";  // a gnuplot index block per agent
}

// The summaries as summary.csv and curves.dat, and as the run's output (curves and scores).
ExperimentOutput write_summaries(const core::RunFolder& folder, const tab::Environment& env,
                                 const std::vector<tab::AgentSummary>& summaries,
                                 std::int64_t replicates, std::int64_t episodes) {
  ExperimentOutput out;
  out.x_label = "episode";
  out.y_label = "cumulative regret";
  out.metric_name = "cumulative regret at the last episode";
  std::ostringstream dat;
  core::AtomicFile sf(folder.path() / "summary.csv");
  core::CsvWriter summary(
      sf.stream(), {"agent", "replicates", "episodes", "final_cumulative_regret_mean",
                    "final_cumulative_regret_se", "ci95_lower", "ci95_upper", "states_visited_mean",
                    "total_states", "first_solved_episode_mean", "solved_fraction"});
  for (const tab::AgentSummary& a : summaries) {
    MethodCurve curve{a.agent, {}, a.cumulative_regret_mean, a.cumulative_regret_se};
    for (std::int64_t e = 0; e < episodes; ++e) curve.x.push_back(static_cast<double>(e + 1));
    write_curve_block(dat, a);
    const core::MeanInterval& mi = a.final_regret_interval;
    summary.write(a.agent, replicates, episodes, mi.mean, mi.se, mi.lower, mi.upper,
                  a.states_visited_final_mean, env.mdp.num_states,
                  std::isnan(a.first_solved_mean) ? std::string("")
                                                  : core::format_double(a.first_solved_mean),
                  a.solved_fraction);
    out.curves.push_back(std::move(curve));
    out.scores.push_back({a.agent, mi.mean, mi.se, mi.lower, mi.upper, mi.n, {}});
    out.scores.back().per_replicate["final_regret"] = a.final_regret;
  }
  sf.commit();
  folder.write_text("curves.dat", dat.str());
  return out;
}

// regret.png/.svg and coverage.png/.svg from curves.dat.
void render_run_plots(const core::RunFolder& folder, const std::vector<std::string>& agents,
                      const tab::Environment& env) {
  render_plot(folder, "regret",
              curve_plot(agents, 2, 3, "cumulative regret (mean ± se)", env.description, false));
  render_plot(folder, "coverage",
              curve_plot(agents, 4, 5,
                         "distinct states visited (of " + std::to_string(env.mdp.num_states) + ")",
                         env.description, false));
}

// Runs a config whose agents are already parsed (run_command parses before a folder exists).
ExperimentOutput run_tabular_parsed(const core::Config& cfg,
                                    const std::vector<tab::AgentSpec>& specs,
                                    const core::RunFolder& folder, const RunContext& ctx) {
  std::vector<std::string> agents;
  for (const tab::AgentSpec& a : specs) agents.push_back(a.name);
  const RunSettings s = run_options().parse(cfg.root(), "");
  require_tabular_experiment(s);
  const tab::Environment env = tab::make_environment(env_params(cfg, s.gamma));
  tab::ExperimentOptions options;
  options.episodes = s.episodes;
  options.replicates = s.replicates;
  options.seed = s.seed;
  options.threads = ctx.threads;
  folder.write_text("config.yaml", resolved_yaml(cfg, specs));
  const std::vector<std::vector<tab::EpisodeLog>> logs = run_cells(env, specs, options, ctx);
  write_episodes_csv(folder, agents, logs);
  ExperimentOutput out = write_summaries(folder, env, tab::summarize(agents, logs),
                                         options.replicates, options.episodes);
  render_run_plots(folder, agents, env);
  folder.write_meta({{"command", "tabular run"},
                     {"complete", true},
                     {"seeds",
                      {{"master", options.seed},
                       {"streams", "derive_seed(master, {replicate, agent index, purpose})"}}},
                     {"environment", env.description},
                     {"optimal_return", env.optimal_return},
                     {"threads", ctx.threads == 0 ? core::default_threads() : ctx.threads}});
  return out;
}

int run_command(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg = load_config(run_defaults(), opts, flags);
  // validate before a folder exists, so bad input leaves nothing behind
  const RunSettings s = run_options().parse(cfg.root(), "");
  const tab::Environment env = tab::make_environment(env_params(cfg, s.gamma));
  const std::vector<tab::AgentSpec> agents = agent_specs(cfg, s);  // parsed once, here
  core::RunFolder folder = create_run_folder(opts, "tabular-run");
  run_in_folder(folder, [&] {
    const ExperimentOutput out =
        run_tabular_parsed(cfg, agents, folder, {opts.threads, opts.quiet, ""});
    std::cout << env.description << ", " << s.episodes << " episodes x " << s.replicates
              << " replicates (optimal return per episode " << env.optimal_return << ")\n";
    std::cout << "  " << std::left << std::setw(14) << "agent"
              << "cumulative regret (mean, 95% interval)\n";
    for (const MethodScore& m : out.scores)
      std::cout << "  " << std::setw(14) << m.method << m.mean << "  [" << m.lower << ", "
                << m.upper << "]\n";
    std::cout << "  results       " << folder.target().string() << "\n";
  });
  return 0;
}

// ---------- sweep ----------

// One DeepSea per size, the other env.* keys as the config gives them (env.name is ignored).
std::vector<tab::Environment> sweep_environments(const core::Config& cfg, double gamma,
                                                 const std::vector<std::int64_t>& sizes) {
  tab::EnvParams ep = env_params(cfg, gamma);
  ep.name = "deepsea";
  std::vector<tab::Environment> envs;
  for (std::int64_t n : sizes) {
    ep.size = n;
    envs.push_back(tab::make_environment(ep));
  }
  return envs;
}

// The sweep's grid: cell i is (size i / per_size, replicate, agent i % agents), its own streams
// derive_seed(master, {N, replicate, agent index, purpose}).
struct SweepGrid {
  std::vector<std::int64_t> sizes;
  std::vector<tab::Environment> envs;
  std::size_t agents = 0, per_size = 0;  // per_size = agents × replicates
  std::int64_t episodes = 0, replicates = 0;
  std::uint64_t seed = 0;
};

// The episodes cell (size si) runs: the criterion is decided by episode 2^N + 100, so nothing
// later can change it.
std::int64_t sweep_budget(const SweepGrid& g, std::size_t si) {
  const double cap =
      std::ldexp(1.0, static_cast<int>(std::min<std::int64_t>(g.sizes[si], 60))) + 100.0;
  return std::min<std::int64_t>(g.episodes, static_cast<std::int64_t>(std::min(cap, 9e18)));
}

// Per cell: the first solved episode (0 unless bsuite's criterion holds) and the episodes run.
struct SweepResults {
  std::vector<std::int64_t> first, ran;
};

SweepResults run_sweep_cells(const SweepGrid& g, const std::vector<tab::AgentSpec>& specs,
                             const CommonOptions& opts) {
  const std::size_t n_tasks = g.per_size * g.sizes.size();
  SweepResults res{std::vector<std::int64_t>(n_tasks, 0), std::vector<std::int64_t>(n_tasks, 0)};
  core::Progress progress("deepsea sweep", static_cast<std::int64_t>(n_tasks), opts.quiet);
  core::parallel_for(n_tasks, opts.threads, [&](std::size_t i) {
    const std::size_t si = i / g.per_size, ai = i % g.agents;
    const auto rep = static_cast<std::uint64_t>((i % g.per_size) / g.agents);
    const tab::Environment& env = g.envs[si];
    const std::int64_t budget = sweep_budget(g, si);
    const tab::AgentContext actx{env.mdp.num_states, 2, env.horizon, budget, env.mdp.gamma};
    auto agent = specs[ai].make(actx);
    const auto n = static_cast<std::uint64_t>(g.sizes[si]);
    core::Rng er =
        core::make_rng(g.seed, {n, rep, ai, core::stream_id(core::StreamPurpose::noise)});
    core::Rng ar =
        core::make_rng(g.seed, {n, rep, ai, core::stream_id(core::StreamPurpose::policy)});
    const tab::EpisodeLog log = tab::run_episodes(env, *agent, budget, er, ar);
    res.first[i] =
        tab::deepsea_solved(log.bad, g.sizes[si]) ? tab::first_solved_episode(log.bad) : 0;
    res.ran[i] = budget;
    progress.advance();
  });
  progress.finish();
  return res;
}

// sweep.csv, summary.csv (the largest N each agent solves) and curves.dat (the fraction solved
// per size), with the table on stdout. A size counts as solved when half the replicates solve it.
void write_sweep_results(const core::RunFolder& folder, const SweepGrid& g,
                         const std::vector<std::string>& agents, const SweepResults& res) {
  core::AtomicFile f(folder.path() / "sweep.csv");
  core::CsvWriter csv(
      f.stream(), {"agent", "size", "replicate", "episodes_run", "solved", "first_solved_episode"});
  std::ostringstream dat;
  core::AtomicFile sf(folder.path() / "summary.csv");
  core::CsvWriter summary(sf.stream(),
                          {"agent", "largest_size_solved", "sizes_solved", "sizes_tried", "score"});
  std::cout
      << "DeepSea sweep (bsuite criterion: bad-episode running mean < 0.9 before episode 2^N + "
         "100;\n"
         "a size counts as solved by an agent when at least half of its replicates solve it)\n";
  for (std::size_t ai = 0; ai < agents.size(); ++ai) {
    std::int64_t largest = 0, count = 0;
    for (std::size_t si = 0; si < g.sizes.size(); ++si) {
      std::int64_t ok = 0;
      for (std::int64_t r = 0; r < g.replicates; ++r) {
        const std::size_t i = si * g.per_size + static_cast<std::size_t>(r) * agents.size() + ai;
        csv.write(agents[ai], g.sizes[si], r, res.ran[i], res.first[i] > 0, res.first[i]);
        ok += res.first[i] > 0 ? 1 : 0;
      }
      const double frac = static_cast<double>(ok) / static_cast<double>(g.replicates);
      dat << g.sizes[si] << ' ' << core::format_double(frac) << '\n';
      if (2 * ok >= g.replicates) {
        largest = std::max(largest, g.sizes[si]);
        ++count;
      }
    }
    dat << "\n\n";
    summary.write(agents[ai], largest, count, static_cast<std::int64_t>(g.sizes.size()),
                  static_cast<double>(count) / static_cast<double>(g.sizes.size()));
    std::cout << "  " << std::left << std::setw(14) << agents[ai] << "largest N solved: " << largest
              << "  (" << count << " of " << g.sizes.size() << " sizes)\n";
  }
  f.commit();
  sf.commit();
  folder.write_text("curves.dat", dat.str());
}

// sweep.png/.svg: the fraction of replicates solved against N, a line per agent.
std::string sweep_plot(const std::vector<std::string>& agents) {
  std::ostringstream plot;
  plot << "set key bottom left box opaque\nset grid\nset xlabel 'DeepSea size N'\nset ylabel "
          "'fraction of replicates solved'\n"
       << "set yrange [-0.05:1.05]\nset title 'bsuite DeepSea sweep'\nplot ";
  for (std::size_t i = 0; i < agents.size(); ++i)
    plot << (i ? ", " : "") << "'curves.dat' index " << i
         << " using 1:2 with linespoints linewidth 2 title " << gnuplot_quote(agents[i])
         << " noenhanced";
  plot << "\n";
  return plot.str();
}

int sweep_command(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg = load_config(run_defaults(), opts, flags);
  const RunSettings s = run_options().parse(cfg.root(), "");
  const std::vector<tab::AgentSpec> specs = agent_specs(cfg, s);  // parsed once, here
  std::vector<std::string> agents;
  for (const tab::AgentSpec& a : specs) agents.push_back(a.name);
  SweepGrid g;
  g.episodes = s.episodes;
  g.replicates = s.replicates;
  g.seed = s.seed;
  g.sizes = sweep_options().parse(cfg.root(), "").sizes;
  g.envs = sweep_environments(cfg, s.gamma, g.sizes);
  g.agents = agents.size();
  g.per_size = agents.size() * static_cast<std::size_t>(g.replicates);
  core::RunFolder folder = create_run_folder(opts, "tabular-sweep");
  run_in_folder(folder, [&] {
    folder.write_text("config.yaml", resolved_yaml(cfg, specs));
    const SweepResults res = run_sweep_cells(g, specs, opts);
    write_sweep_results(folder, g, agents, res);
    render_plot(folder, "sweep", sweep_plot(agents));
    folder.write_meta({{"command", "tabular sweep"},
                       {"complete", true},
                       {"seeds",
                        {{"master", g.seed},
                         {"streams", "derive_seed(master, {N, replicate, agent index, purpose})"}}},
                       {"threads", opts.threads == 0 ? core::default_threads() : opts.threads}});
    std::cout << "  results       " << folder.target().string() << "\n";
  });
  return 0;
}

// ---------- check ----------

// The MDP a check or solve config names: its file, else the built-in env; `what` describes it.
// A file's discount is its own: a gamma set beside it must be that one, else it is refused.
tab::SparseMdp config_mdp(const core::Config& cfg, const std::string& file,
                          std::optional<double> gamma, std::string& what) {
  if (file.empty()) {
    const tab::Environment env =
        tab::make_environment(env_params(cfg, gamma.value_or(kCheckGamma)));
    what = env.description + " gamma=" + core::format_double(env.mdp.gamma);
    return env.mdp;
  }
  tab::SparseMdp mdp = tab::load_mdp_file(file);
  if (gamma && *gamma != mdp.gamma) {
    usage_fail("config key 'gamma' = '" + cfg.node("gamma").Scalar() + "': the MDP file '" + file +
               "' gives its own discount, gamma: " + core::format_double(mdp.gamma) +
               "; change it in the file, or leave gamma unset");
  }
  what = file + " (S=" + std::to_string(mdp.num_states) + ", A=" + std::to_string(mdp.num_actions) +
         ", gamma=" + core::format_double(mdp.gamma) + ")";
  return mdp;
}

// Refuses, before any folder exists, inputs whose soft values overflow a double, naming the key
// behind the largest term of the bound: the rewards (the MDP file or the env), beta or the bonus
// file, or alpha. `bonus_key` is false where there is no bonus file (check's bonus is computed).
void refuse_soft_overflow(const core::Config& cfg, const tab::SparseMdp& mdp, double max_bonus,
                          tab::SoftParams p, bool bonus_key, bool from_file) {
  const std::string why = tab::soft_value_overflow(mdp, max_bonus, p);
  if (why.empty()) return;
  const tab::SoftValueBound b = tab::soft_value_bound(mdp, max_bonus, p);
  std::string key = "alpha";
  if (b.max_reward >= b.bonus_term && b.max_reward >= b.entropy_term)
    key = from_file ? "mdp" : "env.name";
  else if (b.bonus_term >= b.entropy_term)
    key = bonus_key && max_bonus > p.beta ? "bonus" : "beta";
  usage_fail("config key '" + key + "' = '" + cfg.node(key).Scalar() + "': " + why);
}

// The config as it ran, for config.yaml: gamma is the discount used (the env's or the file's).
std::string ran_config_yaml(const core::Config& cfg, const tab::SparseMdp& mdp) {
  core::Config ran = cfg;
  ran.set("gamma=" + core::format_double(mdp.gamma));
  return ran.to_yaml_string();
}

// check's options from its settings (alpha > 0, beta >= 0, the bonus draws, the Q pairs).
tab::CheckOptions check_options_of(const CheckSettings& s) {
  tab::CheckOptions o;
  o.params = {s.alpha, s.beta};
  o.bonus_samples = s.bonus_samples;
  o.prior = s.prior;
  o.pairs = static_cast<int>(s.pairs);
  o.seed = s.seed;
  return o;
}

// The convergence trace runs value iteration to 1e-10 (at most kMaxTraceIterations steps):
// say up front when γ makes that long, with the work it asks for, rather than leave the user
// waiting without a figure.
void note_long_trace(const tab::SparseMdp& mdp, bool quiet) {
  const double iters = std::log(1e-10) / std::log(std::max(mdp.gamma, 1e-300));
  if (!(iters > 1e6) || quiet) return;
  const double steps = std::min(iters, static_cast<double>(tab::kMaxTraceIterations));
  std::cerr << "note: gamma = " << core::format_double(mdp.gamma) << " makes value iteration "
            << "take about " << core::format_double(std::round(steps)) << " iterations (at most "
            << tab::kMaxTraceIterations << " are run), about "
            << core::format_double(steps * static_cast<double>(mdp.num_transitions()))
            << " transition updates; convergence.csv is thinned\n";
}

// The checks' table on stdout and as checks.csv.
void report_checks(const core::RunFolder& folder, const tab::CheckReport& rep) {
  std::cout << "  " << std::left << std::setw(28) << "check" << std::setw(14) << "measured"
            << std::setw(14) << "bound"
            << "result   quantity\n";
  core::AtomicFile f(folder.path() / "checks.csv");
  core::CsvWriter csv(f.stream(), {"check", "quantity", "measured", "bound", "pass", "note"});
  for (const tab::CheckRow& r : rep.rows) {
    std::ostringstream m, b;
    m << std::setprecision(6) << r.measured;
    b << std::setprecision(6) << r.bound;
    std::cout << "  " << std::setw(28) << r.check << std::setw(14) << m.str() << std::setw(14)
              << b.str() << (r.pass ? "PASS     " : "FAIL     ") << r.quantity
              << (r.note.empty() ? "" : "  (" + r.note + ")") << "\n";
    csv.write(r.check, r.quantity, r.measured, r.bound, r.pass, r.note);
  }
  f.commit();
}

// convergence.csv: ||Q_k - Q*|| against k beside e_0 gamma^k. Thinned, not truncated: at most
// ~kMaxConvergenceRows rows at evenly spaced k, the first and the last iteration always among
// them (γ near 1 takes millions of iterations).
void write_convergence_csv(const core::RunFolder& folder, const tab::CheckReport& rep, double gamma,
                           bool quiet) {
  core::AtomicFile ef(folder.path() / "convergence.csv");
  core::CsvWriter ecsv(ef.stream(), {"k", "error", "gamma_k_reference"});
  constexpr std::size_t kMaxConvergenceRows = 5000;
  const std::size_t n_errors = rep.vi_errors.size();
  const std::size_t stride =
      std::max<std::size_t>(1, (n_errors + kMaxConvergenceRows - 1) / kMaxConvergenceRows);
  for (std::size_t k = 0; k < n_errors; ++k) {
    if (k % stride != 0 && k + 1 != n_errors) continue;
    ecsv.write(static_cast<std::int64_t>(k), rep.vi_errors[k],
               rep.vi_errors.front() * std::pow(gamma, static_cast<double>(k)));
  }
  if (stride > 1 && !quiet)
    std::cerr << "convergence.csv: every " << stride << "th of " << n_errors
              << " iterations (thinned to stay plottable)\n";
  ef.commit();
}

// convergence.png/.svg from convergence.csv, on a log axis.
std::string convergence_plot(const std::string& what) {
  std::ostringstream plot;
  plot << "set datafile separator ','\nset key top right box opaque\nset grid\nset logscale "
          "y\nset format y '10^{%T}'\n"
       << "set xlabel 'iteration k'\nset ylabel '||Q_k - Q*||_inf'\n"
       << "set title " << gnuplot_quote("soft value iteration: " + what) << " noenhanced\n"
       << "plot 'convergence.csv' skip 1 using 1:($2 > 0 ? $2 : 1/0) with lines linewidth 2 "
          "title '||Q_k - Q*||', \\\n"
       << "     '' skip 1 using 1:3 with lines dashtype 2 linewidth 2 title 'e_0 gamma^k'\n";
  return plot.str();
}

int check_command(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg = load_config(check_defaults(), opts, flags);
  const CheckSettings s = check_options().parse(cfg.root(), "");
  std::string what;
  const tab::SparseMdp mdp = config_mdp(cfg, s.mdp, s.gamma, what);
  const tab::CheckOptions o = check_options_of(s);
  // the checks' bonus is a Dirichlet gain over S successors, at most log S nats
  refuse_soft_overflow(cfg, mdp, std::log(static_cast<double>(mdp.num_states)), o.params, false,
                       !s.mdp.empty());
  note_long_trace(mdp, opts.quiet);
  core::RunFolder folder = create_run_folder(opts, "tabular-check");
  return run_in_folder(folder, [&] {
    folder.write_text("config.yaml", ran_config_yaml(cfg, mdp));
    const tab::CheckReport rep = tab::run_theory_checks(mdp, o);
    std::cout << "Theorem 3.1 checks on " << what << ", alpha=" << o.params.alpha
              << ", beta=" << o.params.beta << "\n";
    report_checks(folder, rep);
    write_convergence_csv(folder, rep, mdp.gamma, opts.quiet);
    render_plot(folder, "convergence", convergence_plot(what));
    folder.write_meta({{"command", "tabular check"},
                       {"complete", true},
                       {"seeds", {{"master", o.seed}}},
                       {"all_pass", rep.all_pass}});
    std::cout << (rep.all_pass ? "All checks PASS" : "Some checks FAIL") << "; results "
              << folder.target().string() << "\n";
    return rep.all_pass ? 0 : 1;
  });
}

// q.csv, v.csv and policy.csv of a solution.
void write_solution(const core::RunFolder& folder, const tab::SparseMdp& mdp, const tab::QTable& q,
                    const Eigen::VectorXd& v, const tab::Policy& pi) {
  {
    core::AtomicFile f(folder.path() / "q.csv");
    core::CsvWriter csv(f.stream(), {"state", "action", "q"});
    for (tab::Index st = 0; st < mdp.num_states; ++st)
      for (tab::Index a = 0; a < mdp.num_actions; ++a) csv.write(st, a, q(st, a));
    f.commit();
  }
  {
    core::AtomicFile f(folder.path() / "v.csv");
    core::CsvWriter csv(f.stream(), {"state", "v"});
    for (tab::Index st = 0; st < mdp.num_states; ++st) csv.write(st, v(st));
    f.commit();
  }
  {
    core::AtomicFile f(folder.path() / "policy.csv");
    core::CsvWriter csv(f.stream(), {"state", "action", "probability"});
    for (tab::Index st = 0; st < mdp.num_states; ++st)
      for (tab::Index a = 0; a < mdp.num_actions; ++a) csv.write(st, a, pi(st, a));
    f.commit();
  }
}

// solve's inputs from its config keys: alpha >= 0 (0 = hard-optimal), beta >= 0, the tolerance
// and the bonus file (empty = I = 0).
struct SolveInputs {
  tab::SoftParams params;
  tab::IterationOptions iteration;
  std::string bonus_file;
  tab::QTable bonus;
};

SolveInputs solve_inputs(const SolveSettings& s, const tab::SparseMdp& mdp) {
  SolveInputs in;
  in.params = {s.alpha, s.beta};
  in.iteration.tolerance = s.tolerance;
  in.bonus_file = s.bonus;
  if (!in.bonus_file.empty())
    in.bonus = tab::load_bonus_csv(in.bonus_file, mdp.num_states, mdp.num_actions);
  return in;
}

int solve_command(const CommonOptions& opts, const YAML::Node& flags) {
  const core::Config cfg = load_config(solve_defaults(), opts, flags);
  const SolveSettings s = solve_options().parse(cfg.root(), "");
  std::string what;
  const tab::SparseMdp mdp = config_mdp(cfg, s.mdp, s.gamma, what);
  const SolveInputs in = solve_inputs(s, mdp);
  const tab::SoftParams& params = in.params;
  refuse_soft_overflow(cfg, mdp, in.bonus.size() == 0 ? 0.0 : in.bonus.maxCoeff(), params, true,
                       !s.mdp.empty());
  core::RunFolder folder = create_run_folder(opts, "tabular-solve");
  return run_in_folder(folder, [&] {
    folder.write_text("config.yaml", ran_config_yaml(cfg, mdp));
    const tab::IterationResult vi = tab::soft_value_iteration(mdp, in.bonus, params, in.iteration);
    if (!vi.converged) {
      fail("soft value iteration did not reach tolerance " +
           core::format_double(in.iteration.tolerance) + " within " +
           std::to_string(in.iteration.max_iterations) + " iterations (gamma = " +
           core::format_double(mdp.gamma) + "); raise --set tolerance=...");
    }
    const Eigen::VectorXd v = tab::soft_state_value(vi.q, in.bonus, params);
    write_solution(folder, mdp, vi.q, v, tab::soft_improvement(vi.q, in.bonus, params));
    const double start_value = mdp.initial.dot(v);
    folder.write_meta({{"command", "tabular solve"},
                       {"complete", true},
                       {"iterations", vi.iterations},
                       {"initial_state_value", start_value}});
    std::cout << (params.alpha > 0.0 ? "soft-optimal" : "hard-optimal") << " solution of " << what
              << ", alpha=" << params.alpha << ", beta=" << params.beta
              << (in.bonus_file.empty() ? " (no bonus)" : ", bonus " + in.bonus_file) << "\n"
              << "  value iteration: " << vi.iterations << " iterations to "
              << core::format_double(in.iteration.tolerance) << "; initial-state value "
              << core::format_double(start_value) << "\n"
              << "results: " << folder.target().string() << " (q.csv, v.csv, policy.csv)\n";
    return 0;
  });
}

}  // namespace

Experiment tabular_experiment() {
  return {"tabular",
          "episodic tabular exploration (maxinfo tabular run): cumulative regret per agent",
          run_defaults,
          [](const core::Config& cfg, const core::RunFolder& folder, const RunContext& ctx) {
            return run_tabular_parsed(cfg, agent_specs(cfg, run_options().parse(cfg.root(), "")),
                                      folder, ctx);
          },
          {},
          {},
          [](const core::Config& cfg) {
            // 53 µs per agent-episode of the default DeepSea run (0.8 s for 6 agents x 5
            // replicates x 500 episodes, one thread, docs/performance.md), scaled by horizon.
            const RunSettings s = run_options().parse(cfg.root(), "");
            const double horizon =
                static_cast<double>(tab::make_environment(env_params(cfg, s.gamma)).horizon);
            return 5.3e-6 * horizon * static_cast<double>(s.agents.size()) *
                   static_cast<double>(s.replicates) * static_cast<double>(s.episodes);
          }};
}

namespace {

// The flags `tabular check` and `solve` share: the MDP (--env or --mdp) and --alpha, --beta. The
// numbers are kept as text and checked with their config keys, so no value is a "not given"
// sentinel.
struct MdpFlags {
  std::shared_ptr<std::string> env = std::make_shared<std::string>();
  std::shared_ptr<std::string> mdp = std::make_shared<std::string>();
  std::shared_ptr<std::string> alpha = std::make_shared<std::string>();
  std::shared_ptr<std::string> beta = std::make_shared<std::string>();
  CLI::Option* alpha_opt = nullptr;
  CLI::Option* beta_opt = nullptr;

  void add(CLI::App& cmd, const std::string& alpha_help, const std::string& beta_help) {
    cmd.add_option("--env", *env, "Built-in environment (default: deepsea)");
    cmd.add_option("--mdp", *mdp, "MDP file in the YAML format of docs/tabular.md")
        ->check(regular_file_validator("MDP file"));
    alpha_opt = cmd.add_option("--alpha", *alpha, alpha_help);
    beta_opt = cmd.add_option("--beta", *beta, beta_help);
  }
  // The flags as config overrides; --env with --mdp is a usage error.
  YAML::Node overrides() const {
    if (!env->empty() && !mdp->empty())
      throw CLI::ValidationError("--env and --mdp", "give at most one of them");
    YAML::Node flags(YAML::NodeType::Map);
    if (!env->empty()) flags["env"]["name"] = *env;
    if (!mdp->empty()) flags["mdp"] = *mdp;
    if (alpha_opt->count() > 0) flags["alpha"] = *alpha;
    if (beta_opt->count() > 0) flags["beta"] = *beta;
    return flags;
  }
};

// The help's line of a command's keys, from their declaration: "Config keys: seed mdp ... env.*".
template <class T>
std::string keys_line(const core::OptionSchema<T>& schema, const std::string& table) {
  std::string line = "Config keys:";
  for (const std::string& k : core::top_level_keys(schema.docs())) line += " " + k;
  return line + " env.* ('maxinfo list keys " + table + "'; env.*: 'maxinfo tabular --help').\n";
}

// `tabular check`: its flags, help and runner.
void add_check_subcommand(CLI::App& tab_cmd, CommandRunner& runner,
                          const std::vector<std::string>& command_line) {
  auto* cmd = tab_cmd.add_subcommand(
      "check", "Verify the soft Bellman theory checks 1-6 on an env or MDP file");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  MdpFlags mdp;
  mdp.add(*cmd, "Entropy temperature alpha > 0 (default 0.1)",
          "Information weight beta >= 0 (default 0.5)");
  add_common_options(*cmd, *common);
  cmd->footer(
      std::string(
          "Prints each check, its measured value and bound, PASS or FAIL; exits 1 on any FAIL.\n"
          "Writes checks.csv, convergence.csv and convergence.png/.svg (||Q_k - Q*|| against k on "
          "a log\naxis beside e_0 gamma^k) into --out (default results/tabular-check-<UTC "
          "time>).\n") +
      keys_line(check_options(), "tabular-check") +
      "Example: maxinfo tabular check --env riverswim --alpha 0.05 --beta 1 --out runs/check1");
  cmd->callback([=, &runner] {
    const YAML::Node flags = mdp.overrides();
    runner = [common, flags] { return check_command(*common, flags); };
  });
}

// `tabular solve`: its flags, help and runner.
void add_solve_subcommand(CLI::App& tab_cmd, CommandRunner& runner,
                          const std::vector<std::string>& command_line) {
  auto* cmd = tab_cmd.add_subcommand(
      "solve", "Write the soft-optimal (or, at alpha 0, hard-optimal) Q, V and pi as CSVs");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  MdpFlags mdp;
  mdp.add(*cmd, "Entropy temperature alpha >= 0 (default 0.1; 0 = hard-optimal)",
          "Information weight beta >= 0 on the bonus (default 1)");
  auto bonus = std::make_shared<std::string>();
  cmd->add_option("--bonus", *bonus, "CSV state,action,bonus of I(s,a) >= 0 (default: I = 0)")
      ->check(regular_file_validator("bonus file"));
  add_common_options(*cmd, *common);
  cmd->footer(
      std::string(
          "Solves Q* = T* Q* by soft value iteration, with T* Q = r + gamma P V and\n"
          "V(s) = alpha log sum_a exp((Q(s,a) + beta I(s,a)) / alpha) (the hard max at alpha 0),\n"
          "pi(a|s) proportional to exp((Q + beta I) / alpha) (uniform over the argmax at alpha "
          "0).\n"
          "Writes q.csv (state,action,q), v.csv (state,v) and policy.csv "
          "(state,action,probability)\n"
          "into --out (default results/tabular-solve-<UTC time>). Theory: docs/theory.md section "
          "4.\n") +
      keys_line(solve_options(), "tabular-solve") +
      "Example: maxinfo tabular solve --env riverswim --alpha 0 --out runs/riverswim-optimal");
  cmd->callback([=, &runner] {
    YAML::Node flags = mdp.overrides();
    if (!bonus->empty()) flags["bonus"] = *bonus;
    runner = [common, flags] { return solve_command(*common, flags); };
  });
}

// The help footer of `tabular run` or `tabular sweep`.
std::string run_footer(bool sweep) {
  return sweep ? "Writes sweep.csv (agent, size, replicate, solved, first_solved_episode), "
                 "summary.csv\n"
                 "(largest N solved per agent) and sweep.png/.svg.\n"
                 "Example: maxinfo tabular sweep --agents maxinfo-soft,psrl,q-learning --sizes "
                 "4,8,12 "
                 "--episodes 2000"
               : "Writes episodes.csv (agent, replicate, episode, return, regret, "
                 "cumulative_regret,\n"
                 "states_visited, bad_episode, information_weight), summary.csv, regret.png/.svg "
                 "and\n"
                 "coverage.png/.svg, config.yaml, meta.json.\n"
                 "Example: maxinfo tabular run --env deepsea --set env.size=20 --agents "
                 "maxinfo-soft,psrl "
                 "--episodes 1000 --replicates 5";
}

// `tabular run` or, with sweep, `tabular sweep`: they share their flags (sweep has --sizes
// instead of --env).
void add_run_subcommand(CLI::App& tab_cmd, CommandRunner& runner,
                        const std::vector<std::string>& command_line, bool sweep) {
  auto* cmd = tab_cmd.add_subcommand(
      sweep ? "sweep" : "run",
      sweep ? "bsuite DeepSea sweep over N: the largest N each agent solves"
            : "Episodic exploration run: regret, coverage, summary and plots");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  auto env = std::make_shared<std::string>();
  auto agents = std::make_shared<std::vector<std::string>>();
  auto sizes = std::make_shared<std::vector<std::int64_t>>();
  auto episodes = std::make_shared<std::string>();
  auto replicates = std::make_shared<std::string>();
  if (!sweep) cmd->add_option("--env", *env, "Built-in environment (default: deepsea)");
  if (sweep)
    cmd->add_option("--sizes", *sizes, "DeepSea sizes N, comma-separated (default 4,6,8,10,12)")
        ->delimiter(',');
  cmd->add_option("--agents", *agents, "Agents, comma-separated (default: all six)")
      ->delimiter(',');
  // Kept as text and checked with their config keys, so -1 is refused like any bad value.
  CLI::Option* episodes_opt =
      cmd->add_option("--episodes", *episodes, "Episodes per run (default 500)");
  CLI::Option* replicates_opt =
      cmd->add_option("--replicates", *replicates, "Independent replicates per agent (default 5)");
  add_common_options(*cmd, *common);
  cmd->footer(run_footer(sweep));
  cmd->callback([=, &runner] {
    YAML::Node flags(YAML::NodeType::Map);
    if (!env->empty()) flags["env"]["name"] = *env;
    if (!agents->empty()) flags["agents"] = *agents;
    if (!sizes->empty()) flags["sweep"]["sizes"] = *sizes;
    if (episodes_opt->count() > 0) flags["episodes"] = *episodes;
    if (replicates_opt->count() > 0) flags["replicates"] = *replicates;
    runner = [common, flags, sweep] {
      return sweep ? sweep_command(*common, flags) : run_command(*common, flags);
    };
  });
}

}  // namespace

void add_tabular_command(CLI::App& app, CommandRunner& runner,
                         const std::vector<std::string>& command_line) {
  auto* tab_cmd = app.add_subcommand(
      "tabular",
      "Tabular MDPs: Theorem 3.1 checks, soft-optimal solutions, exploration runs, DeepSea sweep");
  tab_cmd->require_subcommand(1);
  tab_cmd->footer(env_help() + agent_help() + "Docs: docs/tabular.md");
  add_check_subcommand(*tab_cmd, runner, command_line);
  add_solve_subcommand(*tab_cmd, runner, command_line);
  for (const bool sweep : {false, true}) add_run_subcommand(*tab_cmd, runner, command_line, sweep);
}

}  // namespace maxinfo::experiments
