// `maxinfo deep train|eval`: SAC-family agents on MuJoCo and classic-control tasks, with
// evaluation, logs, checkpoints, resume and plots (docs/deep.md).
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <tuple>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/deep_report.hpp"
#include "experiments/key_tables.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/nets/device.hpp"
#include "maxinfo/deep/nets/gemm.hpp"
#include "maxinfo/deep/render/episode_recorder.hpp"
#include "maxinfo/deep/train/trainer.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

// The deep config (the trainer's keys, replicates included).
YAML::Node deep_config_defaults() {
  return deep::deep_defaults();
}

// The run's keys, and one row pointing to the agents' own (listed with the agents that read them).
std::vector<core::OptionDoc> deep_table_keys() {
  std::vector<core::OptionDoc> keys = deep::deep_run_keys();
  keys.push_back({.key = "agent.*",
                  .accepts = "the agent's keys (maxinfo list agents)",
                  .default_yaml = "maxinfosac's",
                  .doc = "agent.name picks the agent; its keys and defaults are listed with it"});
  return keys;
}

const bool key_table_registered =
    register_key_table({.name = "deep",
                        .description = "maxinfo deep train: the run's keys (agent.*: maxinfo "
                                       "list agents)",
                        .keys = deep_table_keys});

// The config's top-level keys (seed, steps, replicates, ...), read as deep::run_options() reads
// them, where no parsed deep::RunSettings is at hand (a saved config, the base of replicates).
core::OptionsReader run_keys(const core::Config& cfg) {
  return core::OptionsReader(cfg.root(), "");
}

// agent.name, as its registry's parse reads it.
std::string agent_name(const core::Config& cfg) {
  return core::OptionsReader(cfg.root()["agent"], "agent").text("name");
}

std::int64_t replicates_of(const core::Config& cfg) {
  const std::int64_t r = run_keys(cfg).integer("replicates", 1);
  // Replicate r trains seed + r: refuse a range that would wrap past 2^64 - 1 to seed 0.
  const std::uint64_t seed = run_keys(cfg).unsigned_integer("seed");
  if (seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(r - 1)) {
    usage_fail("seed = " + std::to_string(seed) + ": with replicates = " + std::to_string(r) +
               " the seeds seed, ..., seed + " + std::to_string(r - 1) +
               " would pass 2^64 - 1 and wrap to 0; expected a seed <= " +
               std::to_string(std::numeric_limits<std::uint64_t>::max() -
                              static_cast<std::uint64_t>(r - 1)));
  }
  return r;
}

// One libtorch and one OpenBLAS thread (more per operation were slower on two cores: the
// matrices are small, docs/performance.md) and the tuned allocator; returns the compute threads
// the learners get for their independent networks (--threads; 0 = every core).
int set_compute_threads(std::size_t threads) {
  deep::configure_cpu_runtime(1);
  return threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                      : static_cast<int>(threads);
}

// The folder of replicate r of a run in top (top itself when there is one replicate).
fs::path seed_folder(const fs::path& top, std::int64_t replicates, std::uint64_t seed) {
  return replicates == 1 ? top : top / ("seed-" + std::to_string(seed));
}

nlohmann::json read_meta(const fs::path& dir) {
  std::ifstream in(dir / "meta.json");
  if (!in) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json::object();
  }
}

bool seed_complete(const fs::path& dir) {
  return read_meta(dir).value("complete", false);
}

// Trains one seed into dir (fresh, or resumed from its checkpoint), then writes its meta.json
// and plots. The seed is marked complete only once its last file (a plot) is in place; a seed
// whose training finished but whose plots did not (a kill, a gnuplot failure) only redraws.
deep::TrainSummary train_seed(const core::Config& cfg, const deep::RunSettings& settings,
                              const fs::path& dir, bool resume, const RunContext& ctx,
                              const std::vector<std::string>& command_line) {
  core::RunFolder folder = core::RunFolder::open_existing(dir);
  folder.set_command_line(command_line);
  nlohmann::json meta = {
      {"command", "deep train"}, {"complete", false}, {"seeds", {{"master", settings.seed}}}};
  deep::TrainSummary s;
  const nlohmann::json old = read_meta(dir);
  if (resume && old.value("training_complete", false) &&
      old.value("steps", std::int64_t{-1}) == settings.steps) {
    meta = old;
    s.steps_done = old.value("steps", std::int64_t{0});
  } else {
    if (!resume) folder.write_text("config.yaml", cfg.to_yaml_string());
    deep::TrainHooks hooks;
    hooks.quiet = ctx.quiet;
    hooks.threads = set_compute_threads(ctx.threads);
    s = deep::train(settings, dir, resume, hooks);
    meta.update({{"training_complete", true},
                 {"steps", s.steps_done},
                 {"sgemm", deep::sgemm_path(deep::choose_device(settings.device))},
                 {"steps_per_second_last_session", s.steps_per_second},
                 {"compute_threads", hooks.threads}});
    folder.write_meta(meta);
  }
  render_deep_plots(folder, {read_deep_run(dir)});
  meta["complete"] = true;
  folder.write_meta(meta);
  return s;
}

// Says on stderr which matrix products the run uses (they differ in speed, not in results).
void note_sgemm_path(const core::Config& base) {
  const std::string path = deep::sgemm_path(deep::choose_device(run_keys(base).text("device")));
  std::cerr << "matrix products: " << path
            << (path == "onednn"  ? " (oneDNN's dnnl_sgemm; MAXINFO_SGEMM=torch for torch::mm)"
                : path == "torch" ? " (torch::mm; oneDNN's dnnl_sgemm is the default where present)"
                                  : "")
            << "\n";
}

// Trains (or, on resume, continues or skips) replicate r of base: seed seed0 + r in its folder.
// parsed: base's settings when the caller has parsed them (validate).
void train_replicate(const core::Config& base, const std::optional<deep::RunSettings>& parsed,
                     const core::RunFolder& top, std::int64_t r, bool resume, const RunContext& ctx,
                     const std::vector<std::string>& command_line) {
  const std::int64_t replicates = replicates_of(base);
  const std::uint64_t seed =
      run_keys(base).unsigned_integer("seed") + static_cast<std::uint64_t>(r);
  core::Config cfg = base;
  cfg.set("seed=" + std::to_string(seed));
  cfg.set("replicates=1");
  // One seed's settings: base's own when it is that seed's config, else its config parsed once.
  auto settings = [&] {
    return replicates == 1 && parsed ? *parsed : deep::parse_run_settings(cfg);
  };
  const fs::path dir = seed_folder(top.path(), replicates, seed);
  if (replicates > 1) fs::create_directories(dir);
  // The top folder's config.yaml is what --resume reads: in place before the first seed.
  if (r == 0 && replicates > 1 && !resume) top.write_text("config.yaml", base.to_yaml_string());
  if (resume && seed_complete(dir)) {
    if (!ctx.quiet) std::cerr << "seed " << seed << ": complete, skipped\n";
    return;
  }
  const bool has_checkpoint = fs::exists(dir / "checkpoint.pt");
  if (resume && !has_checkpoint && !ctx.quiet)
    std::cerr << "seed " << seed << ": no checkpoint yet, starting it from step 0\n";
  if (!ctx.quiet && replicates > 1)
    std::cerr << "[seed " << seed << ", " << r + 1 << "/" << replicates << "]\n";
  train_seed(cfg, settings(), dir, resume && has_checkpoint, ctx, command_line);
}

// A run's final evaluation return: the mean over the episodes of its last evaluation step.
double final_eval_return(const DeepRun& run) {
  const core::CsvTable t = core::read_csv(run.dir / "eval.csv");
  const std::size_t cs = t.column("step"), cr = t.column("return");
  double last_step = -1;
  std::vector<double> last;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double step = core::parse_double_field(t, i, cs, t.source);
    if (step > last_step) {
      last_step = step;
      last.clear();
    }
    last.push_back(core::parse_double_field(t, i, cr, t.source));
  }
  return core::mean(last);
}

// Pendulum tasks log coverage.csv: the visited fraction of the (θ, θ̇) grid at the end, per run;
// empty unless every run has one.
std::vector<double> final_coverage(const std::vector<DeepRun>& runs) {
  std::vector<double> coverage;
  for (const DeepRun& r : runs) {
    if (!fs::exists(r.dir / "coverage.csv")) break;
    const core::CsvTable t = core::read_csv(r.dir / "coverage.csv");
    if (t.rows.empty()) break;
    coverage.push_back(
        core::parse_double_field(t, t.rows.size() - 1, t.column("visited_fraction"), t.source));
  }
  if (coverage.size() != runs.size()) coverage.clear();
  return coverage;
}

// The runs as an experiment's output: learning curves and the agent's final return (mean and
// interval over the seeds), with each seed's final return and coverage.
ExperimentOutput deep_output(const core::Config& base, const std::vector<DeepRun>& runs) {
  ExperimentOutput out;
  out.x_label = "agent steps";
  out.y_label = "evaluation return";
  out.metric_name = "final evaluation return";
  out.higher_is_better = true;
  out.curves = learning_curves(runs);
  std::vector<double> finals;
  for (const DeepRun& r : runs) finals.push_back(final_eval_return(r));
  const std::string agent = agent_name(base);
  if (finals.size() > 1) {
    const core::MeanInterval mi = core::mean_interval(finals);
    out.scores.push_back({agent, mi.mean, mi.se, mi.lower, mi.upper, mi.n, {}});
  } else {
    out.scores.push_back({agent, finals[0], 0.0, finals[0], finals[0], 1, {}});
  }
  out.scores.back().per_replicate["final_return"] = finals;
  const std::vector<double> coverage = final_coverage(runs);
  if (!coverage.empty()) out.scores.back().per_replicate["final_coverage"] = coverage;
  return out;
}

// Trains every replicate of base under top; resume continues unfinished seeds and skips done
// ones. parsed: base's settings when the caller has parsed them (validate), else parsed here.
ExperimentOutput train_all(const core::Config& base, std::optional<deep::RunSettings> parsed,
                           const core::RunFolder& top, bool resume, const RunContext& ctx,
                           const std::vector<std::string>& command_line) {
  const std::int64_t replicates = replicates_of(base);
  if (!ctx.quiet) note_sgemm_path(base);
  std::vector<DeepRun> runs;
  for (std::int64_t r = 0; r < replicates; ++r) {
    train_replicate(base, parsed, top, r, resume, ctx, command_line);
    const std::uint64_t seed =
        run_keys(base).unsigned_integer("seed") + static_cast<std::uint64_t>(r);
    runs.push_back(read_deep_run(seed_folder(top.path(), replicates, seed)));
  }
  if (replicates > 1) {
    render_deep_plots(top, runs);
    top.write_meta({{"command", "deep train"}, {"complete", true}, {"replicates", replicates}});
  }
  return deep_output(base, runs);
}

// Parses cfg's settings once, failing before any folder exists when the config cannot run (bad
// env, agent or key values).
deep::RunSettings validate(const core::Config& cfg) {
  if (const std::string e = run_keys(cfg).text("experiment"); e != "deep") {
    usage_fail("config key 'experiment' = '" + e + "': this config is for `maxinfo " + e +
               "`, not `maxinfo deep train`");
  }
  replicates_of(cfg);
  return deep::parse_run_settings(cfg);  // parses every option; builds no network
}

void print_final(const ExperimentOutput& out, const fs::path& dir) {
  const MethodScore& s = out.scores.front();
  std::cout << s.method << ": final evaluation return " << std::fixed << std::setprecision(1)
            << s.mean;
  if (s.replicates > 1) std::cout << " +- " << s.se << " (" << s.replicates << " seeds)";
  std::cout << "\nresults: " << dir.string()
            << " (eval.csv, train.csv, episodes.csv, learning_curve.png"
            << (fs::exists(dir / "temperatures.png") ? ", temperatures.png" : "")
            << (fs::exists(dir / "coverage.png") ? ", coverage.png" : "")
            << (fs::exists(dir / "checkpoint.pt") ? ", checkpoint.pt" : "") << ")\n";
}

int train_command(const CommonOptions& opts, const YAML::Node& flags, const std::string& resume) {
  if (!resume.empty()) {
    if (!opts.config_file.empty() || !opts.sets.empty() || flags.size() > 0 || opts.seed_given ||
        !opts.out.empty() || opts.force) {
      usage_fail("--resume " + resume +
                 ": the run continues with its saved config.yaml; drop --config, --set, --out, "
                 "--seed, --force and the --env/--agent/--steps/--device flags");
    }
    if (!fs::exists(fs::path(resume) / "config.yaml"))
      usage_fail("--resume " + resume + ": no config.yaml in it (not a deep run folder)");
    core::Config cfg(deep_config_defaults());
    cfg.merge_file((fs::path(resume) / "config.yaml").string());
    const core::RunFolder top = core::RunFolder::open_existing(resume);
    const ExperimentOutput out =
        train_all(cfg, std::nullopt, top, true, {opts.threads, opts.quiet, ""}, opts.command_line);
    print_final(out, top.path());
    return 0;
  }
  const core::Config cfg = load_config(deep_config_defaults(), opts, flags);
  const deep::RunSettings settings = validate(cfg);
  core::RunFolder top =
      create_run_folder(opts, "deep-" + settings.agent.name + "-" + settings.env_name);
  // A fresh run removes its folder when it fails before its first checkpoint (or a finished
  // CSV); after one, the folder stays so that --resume can continue it.
  try {
    const ExperimentOutput out =
        train_all(cfg, settings, top, false, {opts.threads, opts.quiet, ""}, opts.command_line);
    top.commit();
    print_final(out, top.path());
  } catch (...) {
    bool any_checkpoint = false;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(top.path(), ec); !ec && it != fs::end(it);
         it.increment(ec))
      if (it->path().filename() == "checkpoint.pt") any_checkpoint = true;
    if (!any_checkpoint) {
      keep_or_discard_failed_run(top);
    } else {
      std::cerr << "the run stopped; its last checkpoint is kept: continue with maxinfo deep train "
                   "--resume "
                << top.path().string();
      if (top.staged())
        std::cerr << " (a --force run: the results it was to replace, in " << top.target().string()
                  << ", are untouched)";
      std::cerr << "\n";
    }
    throw;
  }
  return 0;
}

// `deep eval`'s flags.
struct EvalOptions {
  std::string run, camera, size = "320x240", out;
  std::int64_t episodes = 10;
  std::uint64_t seed = 12345;
  std::size_t threads = 0;
  bool video = false, force = false;
};

int eval_command(const EvalOptions& o) {
  set_compute_threads(o.threads);
  if (o.episodes < 1) usage_fail("--episodes = " + std::to_string(o.episodes) + ": expected >= 1");
  if (!is_deep_run(o.run)) usage_fail("--run " + o.run + ": not a deep run folder");
  core::Config cfg(deep_config_defaults());
  cfg.merge_file((fs::path(o.run) / "config.yaml").string());
  const deep::RunSettings settings = deep::parse_run_settings(cfg);
  fs::path video_folder;
  deep::RecordingSettings video;
  if (o.video) {
    std::tie(video.width, video.height) = deep::parse_frame_size(o.size, "--size");
    video.camera = o.camera;
    video_folder = o.out.empty() ? fs::path(o.run) / "video" : fs::path(o.out);
    // earlier episode videos are results: replaced only with --force
    std::error_code ec;
    for (std::int64_t e = 0; e < o.episodes && !o.force; ++e)
      for (const char* ext : {".mp4", ""})
        if (fs::exists(video_folder / ("episode-" + std::to_string(e) + ext), ec))
          usage_fail(
              "--video: " + (video_folder / ("episode-" + std::to_string(e) + ext)).string() +
              " exists; pass --force to replace it, or --out another folder");
  } else if (!o.camera.empty() || !o.out.empty() || o.size != "320x240") {
    usage_fail("--camera, --size and --out need --video");
  }
  const deep::EvalResult r =
      deep::evaluate_checkpoint(settings, o.run, o.episodes, o.seed, video_folder, video);
  const DeepRun info = read_deep_run(o.run);
  std::cout << info.agent << " on " << info.env << ", checkpoint at step " << r.step << ", "
            << o.episodes << " deterministic episodes (seed " << o.seed << "):\n";
  for (std::size_t i = 0; i < r.returns.size(); ++i)
    std::cout << "  episode " << i << ": " << std::fixed << std::setprecision(2) << r.returns[i]
              << (i < r.videos.size() ? "  " + r.videos[i].string() : "") << "\n";
  std::cout << "mean return " << core::mean(r.returns);
  if (r.returns.size() > 1) std::cout << " +- " << core::standard_error(r.returns) << " (s.e.)";
  std::cout << "\n";
  if (o.video)
    std::cout << "videos: " << r.videos.size() << " in " << video_folder.string() << " ("
              << (deep::find_ffmpeg().empty()
                      ? "PNG frames: no ffmpeg on PATH (install Debian's ffmpeg for MP4)"
                      : "H.264 MP4 through " + deep::find_ffmpeg())
              << ")\n";
  return 0;
}

std::string env_list() {
  std::string s;
  for (const std::string& n : deep::environment_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string agent_list() {
  std::string s;
  for (const deep::AgentInfo& a : deep::agent_infos())
    s += "  " + a.name + ": " + a.description + "\n";
  return s;
}

// The agent block's keys (every registered agent's), comma-separated, for the help text.
std::string agent_keys() {
  std::string keys;
  for (const auto& kv : deep::agent_defaults())
    keys += (keys.empty() ? "" : ",") + kv.first.Scalar();
  return keys;
}

int list_envs() {
  for (const std::string& name : deep::environment_names()) {
    const auto env = deep::make_environment(name);
    std::cout << name << "    obs " << env->observation_spec().size() << ", act "
              << env->action_spec().size() << ", physics steps per step "
              << env->physics_steps_per_step() << "\n";
  }
  std::cout << "  (maxinfo deep train adds action repeat 2 on the MuJoCo tasks; docs/deep.md)\n";
  return 0;
}

int list_agents() {
  for (const deep::AgentInfo& a : deep::agent_infos()) {
    std::cout << a.name << "\n    " << a.description
              << "\n    updates per step: " << a.updates_per_step << "\n    keys:";
    for (const std::string& k : a.keys) std::cout << " agent." << k;
    std::cout << "\n";
  }
  std::cout << "defaults:\n" << YAML::Dump(deep::agent_defaults()) << "\n";
  return 0;
}

int list_bonuses() {
  for (const deep::BonusInfo& b : deep::bonus_infos()) {
    std::cout << b.name << (b.transition ? "  (stored transitions only)" : "") << "\n    "
              << b.description << "\n    keys:";
    for (const core::OptionDoc& o : deep::find_bonus(b.name)->options)
      std::cout << " agent." << o.key;
    std::cout << "\n";
  }
  std::cout << "Set with --set agent.bonus=NAME on an agent that takes one:";
  for (const deep::AgentInfo& a : deep::agent_infos())
    if (std::find(a.keys.begin(), a.keys.end(), "bonus") != a.keys.end())
      std::cout << " " << a.name;
  std::cout << "\n";
  return 0;
}

}  // namespace

int list_deep_topic(const std::string& what) {
  if (what == "bonuses") return list_bonuses();
  return what == "agents" ? list_agents() : list_envs();
}

// Multiply-adds per batch row of an MLP with these hidden widths between a nominal 64-wide input
// and output: how the estimate lets an update's cost grow with the networks' widths.
double mlp_cost(const YAML::Node& widths) {
  std::vector<double> w = {64.0};
  if (widths && widths.IsSequence())
    for (const YAML::Node& x : widths) w.push_back(x.as<double>());
  w.push_back(64.0);
  double cost = 0.0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) cost += w[i] * w[i + 1];
  return cost;
}

// How much slower than its entry's rate (measured with [256, 256] actor, critics and ensemble)
// the config's widths make an agent: the ratio of mlp_costs, the ensemble's counted where the
// bonus trains one (information-gain, disagreement).
double width_slowdown(const core::Config& cfg) {
  const YAML::Node agent = cfg.node("agent");
  YAML::Node reference;
  reference.push_back(256);
  reference.push_back(256);
  double cost = mlp_cost(agent["hidden"] ? agent["hidden"] : reference);
  double base = mlp_cost(reference);
  const std::string name = agent_name(cfg);
  const auto infos = deep::agent_infos();
  const auto info = std::find_if(infos.begin(), infos.end(),
                                 [&](const deep::AgentInfo& i) { return i.name == name; });
  const bool takes_bonus = info != infos.end() && std::find(info->keys.begin(), info->keys.end(),
                                                            "bonus") != info->keys.end();
  const YAML::Node bonus = agent["bonus"];
  const std::string bonus_name =
      bonus && bonus.IsScalar() ? bonus.Scalar() : std::string("information-gain");
  if (takes_bonus && (bonus_name == "information-gain" || bonus_name == "disagreement")) {
    const YAML::Node ensemble = agent["ensemble"];
    cost += mlp_cost(ensemble && ensemble["hidden"] ? ensemble["hidden"] : reference);
    base += mlp_cost(reference);
  }
  return cost / base;
}

Experiment deep_experiment() {
  Experiment e{"deep",
               kDeepExperimentDescription,
               deep_config_defaults,
               [](const core::Config& cfg, const core::RunFolder& folder, const RunContext& ctx) {
                 const deep::RunSettings settings = validate(cfg);
                 folder.write_text("config.yaml", cfg.to_yaml_string());
                 return train_all(cfg, settings, folder, false, ctx, {});
               },
               {},
               {},
               {}};
  e.resume = [](const fs::path& dir, const RunContext& ctx) {
    core::Config cfg(deep_config_defaults());
    cfg.merge_file((dir / "config.yaml").string());
    return train_all(cfg, std::nullopt, core::RunFolder::open_existing(dir), true, ctx, {});
  };
  e.estimate_cpu_seconds = [](const core::Config& cfg) {
    // agent steps/s on one core, as the agent's entry gives it (docs/deep.md)
    const deep::AgentEntry* agent = deep::find_agent(agent_name(cfg));
    // the entry's rate is at its own updates_per_step; the config's may differ
    const deep::AgentInfo info = agent != nullptr ? agent->info : deep::AgentInfo{};
    const YAML::Node utd = cfg.node("agent")["updates_per_step"];
    const double updates =
        utd && !utd.IsNull()
            ? static_cast<double>(
                  core::OptionsReader(cfg.node("agent"), "agent").integer("updates_per_step", 1))
            : static_cast<double>(info.updates_per_step);
    const double rate = info.steps_per_second * static_cast<double>(info.updates_per_step) /
                        updates / width_slowdown(cfg);
    return static_cast<double>(run_keys(cfg).integer("steps", 1)) *
           static_cast<double>(replicates_of(cfg)) / rate;
  };
  return e;
}

namespace {

// The help footer of `deep train`: its files, --threads and the config keys.
std::string train_footer() {
  return "Writes config.yaml, train.csv (losses, alpha, beta, information gain, entropy, steps/s\n"
         "every log_every steps), eval.csv (deterministic returns every eval.every steps),\n"
         "episodes.csv, states.csv (pendulum tasks), checkpoint.pt (atomic, at the first episode "
         "end\n"
         "after every checkpoint_every steps), learning_curve.png, temperatures.png, coverage.png\n"
         "(pendulum tasks) and meta.json. --threads: compute threads (default: all cores;\n"
         "eps-maxinfosac trains its two learners side by side, maxinfosac and sac-intrinsic\n"
         "compute the ensemble's gradient beside the SAC step; results do not depend on it).\n"
         "Config keys: seed device steps batch_size buffer_size random_steps replicates\n"
         "eval.every eval.episodes log_every checkpoint_every env.{name,model,action_repeat,\n"
         "action_cost} agent.{" +
         agent_keys() +
         "}.\n"
         "Example: maxinfo deep train --env pendulum-swingup --agent maxinfosac --steps 50000 "
         "--seed 0 --out runs/mis0";
}

// `deep train`: its flags, help and runner.
void add_train_subcommand(CLI::App& deep_cmd, CommandRunner& runner,
                          const std::vector<std::string>& command_line) {
  auto* cmd = deep_cmd.add_subcommand("train", "Train an agent; evaluate, log, checkpoint");
  auto common = std::make_shared<CommonOptions>();
  common->command_line = command_line;
  auto env = std::make_shared<std::string>();
  auto agent = std::make_shared<std::string>();
  auto device = std::make_shared<std::string>();
  auto resume = std::make_shared<std::string>();
  auto steps = std::make_shared<std::int64_t>(-1);
  cmd->add_option("--env", *env, "Task (default pendulum-swingup): " + env_list());
  std::string agent_names;
  for (const deep::AgentInfo& a : deep::agent_infos())
    agent_names += (agent_names.empty() ? "" : " | ") + a.name;
  cmd->add_option("--agent", *agent, agent_names + " (default maxinfosac)");
  cmd->add_option("--steps", *steps, "Agent steps, after action repeat (default 50000)");
  cmd->add_option("--device", *device, "cpu (default) | cuda | cuda:N");
  cmd->add_option("--resume", *resume,
                  "Continue a stopped run folder from its last checkpoint (its config.yaml "
                  "is used as saved)");
  add_common_options(*cmd, *common);
  cmd->footer(train_footer());
  cmd->callback([=, &runner] {
    YAML::Node flags(YAML::NodeType::Map);
    if (!env->empty()) flags["env"]["name"] = *env;
    if (!agent->empty()) flags["agent"]["name"] = *agent;
    if (!device->empty()) flags["device"] = *device;
    if (*steps != -1) flags["steps"] = *steps;
    runner = [common, flags, resume] { return train_command(*common, flags, *resume); };
  });
}

// `deep eval`: its flags and runner.
void add_eval_subcommand(CLI::App& deep_cmd, CommandRunner& runner) {
  auto* cmd = deep_cmd.add_subcommand("eval", "Evaluate a run's checkpoint deterministically");
  auto o = std::make_shared<EvalOptions>();
  cmd->add_option("--run", o->run, "A deep train run folder")->required();
  cmd->add_option("--episodes", o->episodes, "Episodes (default 10)");
  add_seed_option(*cmd, o->seed, "Seed of the evaluation episodes (default 12345)");
  add_threads_option(*cmd, o->threads, "Compute threads (default: all cores)");
  cmd->add_flag("--video", o->video,
                "Render every episode offscreen (MuJoCo tasks) to OUT/episode-N.mp4 through "
                "ffmpeg, or OUT/episode-N/frame-*.png without it");
  cmd->add_option("--camera", o->camera,
                  "--video: a camera of the task's model (default: the task's view, quadruped's y; "
                  "else the model's first)");
  cmd->add_option("--size", o->size,
                  "--video: the frame size WIDTHxHEIGHT, both even (default 320x240)");
  cmd->add_option("--out", o->out, "--video: the folder of the videos (default: RUN/video)");
  cmd->add_flag("--force", o->force, "--video: replace episode videos already there");
  cmd->callback([o, &runner] { runner = [o] { return eval_command(*o); }; });
}

}  // namespace

void add_deep_command(CLI::App& app, CommandRunner& runner,
                      const std::vector<std::string>& command_line) {
  auto* deep_cmd = app.add_subcommand("deep", kDeepCommandDescription);
  deep_cmd->require_subcommand(1);
  deep_cmd->footer("Environments: " + env_list() + "\nAgents:\n" + agent_list() +
                   "Docs: docs/deep.md");
  add_train_subcommand(*deep_cmd, runner, command_line);
  add_eval_subcommand(*deep_cmd, runner);
  add_compare_model_subcommand(*deep_cmd, runner);
}

}  // namespace maxinfo::experiments
