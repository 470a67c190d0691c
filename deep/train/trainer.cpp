#include "maxinfo/deep/train/trainer.hpp"

#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "maxinfo/core/checksum.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/progress.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/run_folder.hpp"
#include "maxinfo/core/signals.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/deep/agents/archive.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/environment.hpp"
#include "maxinfo/deep/envs/mujoco_env.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/nets/device.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {
namespace fs = std::filesystem;

const core::OptionSchema<RunSettings>& run_options() {
  static const core::OptionSchema<RunSettings> schema = [] {
    using S = RunSettings;
    core::OptionSchema<S> s;
    s.seed("seed", &S::seed, "0", "master seed: networks, replay sampling, episodes, evaluation")
        .text("device", &S::device, "cpu",
              "where the networks run (cuda needs a libtorch built with it)", "cpu, cuda or cuda:N")
        .text("env.name", &S::env_name, "pendulum-swingup", "the task (maxinfo list envs)",
              "a registered task")
        .text("env.model", &S::env_model, "\"\"",
              "a user MJCF for the task (with the task's joint, actuator and body names)",
              "a file path, or empty")
        .option({.key = "env.action_repeat",
                 .accepts = "a non-negative integer",
                 .default_yaml = "0",
                 .doc = "env steps per agent step; 0 = the task's default (2 on MuJoCo tasks, 1 "
                        "on gym tasks)"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  const std::int64_t repeat = r.integer(k, 0);
                  o.action_repeat = repeat == 0 ? environment_info(o.env_name).default_action_repeat
                                                : static_cast<int>(repeat);
                })
        .number("env.action_cost", &S::action_cost, "0.0",
                "r <- r - K ||a||_2 on every physics step", "a number >= 0",
                [](double x) { return x >= 0; })
        .integer("steps", &S::steps, "50000", "agent steps (after action repeat)", 1)
        .integer("batch_size", &S::batch_size, "256", "transitions per update", 1)
        .option({.key = "buffer_size",
                 .accepts = "a positive integer",
                 .default_yaml = "1000000",
                 .doc = "replay capacity (capped at steps); uniform sampling with replacement"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  o.buffer_size = std::min(r.integer(k, 1), o.steps);
                })
        .integer("random_steps", &S::random_steps, "0",
                 "uniform random actions for the first steps (the official JAX code: 0)", 0)
        .integer("eval.every", &S::eval_every, "10000",
                 "agent steps between deterministic evaluations (and one at the end)", 1)
        .integer("eval.episodes", &S::eval_episodes, "5",
                 "episodes per evaluation (tanh of the mean action, seeded per evaluation)", 1)
        .integer("eval.video_every", &S::video_every, "0",
                 "record the first episode of every N-th evaluation to video/step-S.mp4 (0: "
                 "never; MuJoCo tasks; ffmpeg, else PNG frames)",
                 0)
        .option({.key = "eval.video_size",
                 .accepts = "WIDTHxHEIGHT, both even, 2 to 4096",
                 .default_yaml = "320x240",
                 .doc = "the frame size of eval.video_every's videos"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  std::tie(o.video.width, o.video.height) = parse_frame_size(r.text(k), k);
                })
        .option({.key = "eval.video_camera",
                 .accepts = "a camera of the task's model, or empty",
                 .default_yaml = "\"\"",
                 .doc = "the camera of eval.video_every's videos (empty: the task's view, else the "
                        "model's first)"},
                [](const core::OptionsReader& r, const std::string& k, S& o) {
                  o.video.camera = r.text(k);
                  o.video.camera_key = k + " =";
                })
        .integer("log_every", &S::log_every, "1000", "agent steps between train.csv rows", 1)
        .integer("checkpoint_every", &S::checkpoint_every, "10000",
                 "a checkpoint at the first episode end after each multiple", 1);
    return s;
  }();
  return schema;
}

namespace {

// The keys read by `maxinfo deep train` itself rather than by one run's settings.
core::OptionDoc experiment_key() {
  return {.key = "experiment",
          .accepts = "deep",
          .default_yaml = "deep",
          .doc = "which experiment the config is for (maxinfo compare reads it)"};
}
core::OptionDoc replicates_key() {
  return {.key = "replicates",
          .accepts = "a positive integer",
          .default_yaml = "1",
          .doc = "maxinfo deep train: seeds seed .. seed + R - 1, each into OUT/seed-S when R > 1"};
}

}  // namespace

std::vector<core::OptionDoc> deep_run_keys() {
  std::vector<core::OptionDoc> keys = {experiment_key()};
  for (const core::OptionDoc& d : run_options().docs()) keys.push_back(d);
  keys.push_back(replicates_key());
  return keys;
}

YAML::Node deep_defaults() {
  YAML::Node n = core::defaults_of(deep_run_keys(), core::NestedStyle::block);
  n["agent"] = agent_defaults();
  return n;
}

bool logs_pendulum_states(const std::string& env_name) {
  return environment_info(env_name).logs_pendulum_states;
}

namespace {

constexpr const char* kCheckpoint = "checkpoint.pt";

// The loop's settings of cfg, checked; the agent, identity and environment are left to the caller.
RunSettings read_loop_settings(const core::Config& cfg) {
  RunSettings s = run_options().parse(cfg.root(), "");
  // One update holds about (critics + actor + targets + ensemble members) × batch × width
  // activations and as many gradients; refuse a batch whose estimate exceeds this machine's
  // memory up front, instead of dying in the allocator mid-run.
  const YAML::Node a = cfg.node("agent");  // const: lookups must not add keys
  // The estimate names the key that made it large: the batch, or the widest layer (agent.hidden
  // or agent.ensemble.hidden), whichever sits further above its default.
  double widest = 1.0, members = 0.0;
  std::string widest_key = "agent.hidden";
  for (const auto& [h, key] : {std::pair{a["hidden"], "agent.hidden"},
                               std::pair{a["ensemble"]["hidden"], "agent.ensemble.hidden"}})
    if (h && h.IsSequence())
      for (const auto& w : h)
        if (w.as<double>(1.0) > widest) {
          widest = w.as<double>(1.0);
          widest_key = key;
        }
  if (a["ensemble"]["members"]) members = a["ensemble"]["members"].as<double>(0.0);
  const double bytes = static_cast<double>(s.batch_size) * widest * (6.0 + 2.0 * members) * 4.0 *
                       2.0 * 3.0;  // float32; values and gradients; ~3 layers
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                        static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > 0.5 * memory) {
    const bool blame_width = widest > static_cast<double>(s.batch_size);
    const std::string culprit =
        blame_width
            ? widest_key + " has a layer of " + std::to_string(static_cast<std::int64_t>(widest)) +
                  " units (with batch_size = " + std::to_string(s.batch_size) + ")"
            : "batch_size = " + std::to_string(s.batch_size) + " (with layers of up to " +
                  std::to_string(static_cast<std::int64_t>(widest)) + " units)";
    usage_fail(culprit + ": one update would need about " +
               std::to_string(static_cast<std::int64_t>(bytes / 1e9)) + " GB, over half of this " +
               "machine's " + std::to_string(static_cast<std::int64_t>(memory / 1e9)) +
               " GB (the official code uses batch_size 256 and layers of 256 units)");
  }
  return s;
}

// The training (or evaluation) environment: the task, its action cost inside the repeat (so the
// cost is paid per physics step, as in the official code), then the repeat.
std::unique_ptr<Environment> make_run_env(const RunSettings& s) {
  std::unique_ptr<Environment> env = make_environment(s.env_name, s.env_model);
  if (s.action_cost > 0.0) env = std::make_unique<ActionCost>(std::move(env), s.action_cost);
  if (s.action_repeat > 1) env = std::make_unique<ActionRepeat>(std::move(env), s.action_repeat);
  return env;
}

void check_finite(const Eigen::VectorXd& v, const std::string& what, std::int64_t step) {
  if (!v.allFinite()) {
    fail(what + " is not finite at step " + std::to_string(step) +
         "; the run stops here and the last checkpoint is left as it was");
  }
}

// What an evaluation records: episodes [0, episodes) as videos at stem(e), by recorder.
struct EvalVideos {
  EpisodeRecorder* recorder = nullptr;
  std::int64_t episodes = 0;
  std::function<fs::path(std::int64_t)> stem;
};

// Deterministic returns of agent on env over episodes episodes seeded from (seed, index), and
// the videos of the episodes `videos` asks for.
EvalResult run_evaluation(Agent& agent, Environment& env, std::int64_t episodes, std::uint64_t seed,
                          std::uint64_t index, const EvalVideos& videos = {}) {
  EvalResult result;
  for (std::int64_t e = 0; e < episodes; ++e) {
    Eigen::VectorXd obs = env.reset(core::derive_seed(
        seed, {core::stream_id(core::StreamPurpose::eval), index, static_cast<std::uint64_t>(e)}));
    const bool record = videos.recorder != nullptr && e < videos.episodes;
    if (record) {
      videos.recorder->begin(videos.stem(e));
      videos.recorder->frame(env);
    }
    double total = 0.0;
    for (;;) {
      const StepResult r = env.step(agent.evaluate(obs));
      if (record) videos.recorder->frame(env);
      total += r.reward;
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
    if (record) result.videos.push_back(videos.recorder->end());
    if (!std::isfinite(total)) fail("evaluation return is not finite");
    result.returns.push_back(total);
  }
  return result;
}

// A CSV log appended as the run goes; on resume it is cut back to the rows at or before the
// checkpoint's step (the rows a killed run wrote after its last checkpoint are replayed), and
// the rows left must be the ones the checkpoint counted: a missing file or missing rows are
// refused rather than continued with a gap.
class Log {
 public:
  Log(const fs::path& path, std::vector<std::string> header, bool resume, std::int64_t keep_step,
      std::int64_t expected_rows)
      : path_(path) {
    if (resume) {
      std::string kept;
      if (fs::exists(path)) {
        std::ifstream in(path);
        std::string line;
        std::getline(in, line);
        kept = line + "\n";
        std::int64_t line_no = 1;
        while (std::getline(in, line)) {
          ++line_no;
          if (line.empty()) continue;
          const auto step = core::parse_int64(line.substr(0, line.find(',')));
          if (!step) {
            usage_fail("--resume: " + path.string() + " line " + std::to_string(line_no) +
                       " does not start with a step number: '" + line.substr(0, 40) + "'");
          }
          if (*step <= keep_step) {
            kept += line + "\n";
            ++rows_;
          }
        }
      }
      if (expected_rows >= 0 && rows_ != expected_rows) {
        usage_fail("--resume: " + path.string() +
                   (fs::exists(path) ? " holds " + std::to_string(rows_) + " rows"
                                     : std::string(" is missing")) +
                   " up to step " + std::to_string(keep_step) + ", but the checkpoint counted " +
                   std::to_string(expected_rows) +
                   "; the run's logs were changed after it was written, so it cannot continue "
                   "them (start a fresh run, or restore the file)");
      }
      if (fs::exists(path)) {
        core::AtomicFile f(path);
        f.stream() << kept;
        f.commit();
        out_.open(path, std::ios::app);
        writer_ =
            std::make_unique<core::CsvWriter>(out_, std::move(header), /*write_header=*/false);
      }
    }
    if (!writer_) {
      out_.open(path, std::ios::trunc);
      writer_ = std::make_unique<core::CsvWriter>(out_, std::move(header));
    }
    if (!out_) fail("cannot write " + path.string() + ": " + core::write_error_reason(path, errno));
  }
  // Writes one row from values.
  template <class... T>
  void write(const T&... fields) {
    writer_->write(fields...);
    ++rows_;
  }
  // Writes one row of formatted fields.
  void row(const std::vector<std::string>& fields) {
    writer_->row(fields);
    ++rows_;
  }
  // Flushes; a failed write (a full disk) throws Error naming the file.
  void flush() {
    errno = 0;
    out_.flush();
    if (!out_) {
      fail("cannot write " + path_.string() + ": " + core::write_error_reason(path_, errno) +
           "; the run stops here and the last checkpoint is left as it was");
    }
  }
  // The data rows in the file (kept and written).
  std::int64_t rows() const { return rows_; }
  // The file's name, the key of its row count in a checkpoint.
  std::string name() const { return path_.filename().string(); }

 private:
  fs::path path_;
  std::ofstream out_;
  std::unique_ptr<core::CsvWriter> writer_;
  std::int64_t rows_ = 0;
};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The loop's own counters and streams (everything a checkpoint holds besides agent and buffer).
struct LoopState {
  std::int64_t step = 0;     // agent steps done
  std::int64_t episode = 0;  // training episodes started
  std::int64_t evals = 0;    // evaluations done
  std::int64_t updates = 0;  // gradient updates done (updates_per_step per agent step)
  std::int64_t next_checkpoint = 0;
  double last_return = NAN;                      // the last finished training episode's return
  core::Rng rng;                                 // replay sampling and random actions
  std::map<std::string, std::int64_t> log_rows;  // each log's rows at the checkpoint
  std::string config;                            // the run's config (config_identity)
};

// A config as "key: value" lines, one per leaf, the step budget left out: what a resumed
// run must share with its checkpoint (it may only extend or shorten the run).
std::string config_identity(const YAML::Node& node, const std::string& prefix = "") {
  std::string out;
  if (node.IsMap()) {
    // Sort the keys, not the nodes: assigning a YAML::Node (as a sort would) rebinds the tree.
    std::vector<std::string> keys;
    for (const auto& kv : node) keys.push_back(kv.first.Scalar());
    std::sort(keys.begin(), keys.end());
    for (const std::string& k : keys) {
      const std::string key = prefix.empty() ? k : prefix + "." + k;
      // the step budget and the videos change no result: a resumed run may change them
      if (key != "steps" && key.rfind("eval.video", 0) != 0) out += config_identity(node[k], key);
    }
    return out;
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  return prefix + ": " + e.c_str() + "\n";
}

// The keys whose lines differ between two config_identity texts, with both values.
std::string config_differences(const std::string& saved, const std::string& now) {
  auto parse = [](const std::string& text) {
    std::map<std::string, std::string> m;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      const auto colon = line.find(": ");
      if (colon != std::string::npos) m[line.substr(0, colon)] = line.substr(colon + 2);
    }
    return m;
  };
  const auto a = parse(saved), b = parse(now);
  std::string diff;
  auto add = [&](const std::string& key, const std::string& was, const std::string& is) {
    if (diff.size() < 600)
      diff += (diff.empty() ? "" : "; ") + key + ": checkpoint " + was + ", config.yaml " + is;
  };
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end())
      add(k, v, "(absent)");
    else if (it->second != v)
      add(k, v, it->second);
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) add(k, "(absent)", v);
  return diff;
}

// The checksum file beside a checkpoint: "fnv1a64 HEX BYTES" lines, the newest first. It is
// written before the checkpoint is renamed into place and keeps the previous line, so a kill
// between the two renames leaves a pair that still verifies.
constexpr const char* kChecksum = "checkpoint.pt.fnv1a64";

void save_checkpoint(const fs::path& folder, const Agent& agent, const ReplayBuffer& buffer,
                     const LoopState& st) {
  torch::serialize::OutputArchive archive;
  agent.save(archive);
  buffer.save(archive);
  write_int(archive, "loop/step", st.step);
  write_int(archive, "loop/episode", st.episode);
  write_int(archive, "loop/evals", st.evals);
  write_int(archive, "loop/updates", st.updates);
  write_int(archive, "loop/next_checkpoint", st.next_checkpoint);
  write_double(archive, "loop/last_return", st.last_return);
  write_rng(archive, "loop/rng", st.rng);
  write_text(archive, "loop/agent", agent.name());
  write_text(archive, "loop/config", st.config);
  for (const auto& [name, rows] : st.log_rows) write_int(archive, "loop/rows/" + name, rows);
  std::ostringstream bytes;
  archive.save_to(bytes);
  const std::string data = bytes.str();
  std::string sums =
      "fnv1a64 " + core::fnv1a64_hex(data) + " " + std::to_string(data.size()) + "\n";
  {
    std::ifstream old(folder / kChecksum);
    std::string first;
    if (std::getline(old, first) && !first.empty()) sums += first + "\n";
  }
  {
    core::AtomicFile f(folder / kChecksum);
    f.stream() << sums;
    f.commit();
  }
  core::AtomicFile f(folder / kCheckpoint);  // a failure (a full disk) leaves the old one
  f.stream().write(data.data(), static_cast<std::streamsize>(data.size()));
  f.commit();
}

// The checkpoint's bytes, verified against the checksum file beside it.
std::string read_verified_checkpoint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot read checkpoint " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  const std::string data = s.str();
  const fs::path sum_file = file.parent_path() / kChecksum;
  std::ifstream sums(sum_file);
  if (!sums) {
    fail("checkpoint " + file.string() + " has no checksum file " + sum_file.filename().string() +
         " beside it, so it cannot be verified (written by an older maxinfo, or the file was "
         "removed); start a fresh run");
  }
  const std::string want = core::fnv1a64_hex(data) + " " + std::to_string(data.size());
  bool any_line = false;
  for (std::string line; std::getline(sums, line);) {
    if (line == "fnv1a64 " + want) return data;
    any_line = any_line || line.rfind("fnv1a64 ", 0) == 0;
  }
  if (!any_line) {
    // The checksum file is what is damaged (emptied, truncated): the checkpoint may be fine.
    fail("checkpoint " + file.string() + " cannot be verified: its checksum file " +
         sum_file.string() +
         " is empty or holds no 'fnv1a64 HEX BYTES' line (damaged); it is not loaded");
  }
  fail("checkpoint " + file.string() + " is corrupted: its checksum (fnv1a64 " + want +
       ") does not match " + sum_file.string() + "; it is not loaded");
}

void load_checkpoint(const fs::path& folder, Agent& agent, ReplayBuffer& buffer, LoopState& st,
                     const std::string& expected_config) {
  const fs::path file = folder / kCheckpoint;
  if (!fs::exists(file)) {
    usage_fail("--resume " + folder.string() + ": no " + kCheckpoint +
               " in it (a run writes its first checkpoint after checkpoint_every steps)");
  }
  std::istringstream bytes(read_verified_checkpoint(file));
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(bytes);
    const std::string saved = read_text(archive, "loop/agent");
    if (saved != agent.name()) {
      usage_fail("checkpoint " + file.string() + " is of agent " + saved + ", the config says " +
                 agent.name());
    }
    st.config = read_text(archive, "loop/config");
    if (!expected_config.empty() && st.config != expected_config) {
      usage_fail("--resume " + folder.string() +
                 ": config.yaml differs from the checkpoint's "
                 "config in more than the step budget (" +
                 config_differences(st.config, expected_config) +
                 "); a resumed run must be the run that was stopped");
    }
    agent.load(archive);
    try {
      buffer.load(archive);
    } catch (const UsageError&) {
      throw;
    } catch (const Error& e) {
      usage_fail("--resume " + folder.string() + ": " + e.what() +
                 " (the replay buffer holds min(buffer_size, steps) transitions, so a new step "
                 "budget must keep that number: give buffer_size a value below both budgets)");
    }
    st.step = read_int(archive, "loop/step");
    st.episode = read_int(archive, "loop/episode");
    st.evals = read_int(archive, "loop/evals");
    st.updates = read_int(archive, "loop/updates");
    st.next_checkpoint = read_int(archive, "loop/next_checkpoint");
    st.last_return = read_double(archive, "loop/last_return");
    read_rng(archive, "loop/rng", st.rng);
    for (const char* name : {"train.csv", "eval.csv", "episodes.csv", "states.csv"}) {
      torch::Tensor rows;
      if (archive.try_read(std::string("loop/rows/") + name, rows, /*is_buffer=*/true))
        st.log_rows[name] = rows.item<std::int64_t>();
    }
  } catch (const c10::Error& e) {
    const std::string what = e.what_without_backtrace();
    fail("checkpoint " + file.string() + " cannot be loaded into this run (" +
         what.substr(0, what.find('\n')) + ")");
  }
}

std::string eval_status(const std::vector<double>& returns) {
  std::ostringstream s;
  s << "eval " << std::fixed << std::setprecision(1) << core::mean(returns);
  return s.str();
}

}  // namespace

RunSettings parse_run_settings(const core::Config& cfg) {
  sgemm_default_is_onednn();  // a bad MAXINFO_SGEMM is refused here
  RunSettings s = read_loop_settings(cfg);
  // an unknown task or a bad model file, refused now
  const std::unique_ptr<Environment> env = make_environment(s.env_name, s.env_model);
  if (s.video_every > 0) {
    const MujocoEnvironment* m = find_mujoco_environment(*env);
    if (m == nullptr)
      usage_fail("eval.video_every = " + std::to_string(s.video_every) + ": task '" + s.env_name +
                 "' has no MuJoCo model to render (videos are of MuJoCo tasks only)");
    video_camera_id(*m, s.video.camera, "eval.video_camera = " + s.video.camera);
  }
  choose_device(s.device);
  s.agent = parse_agent(cfg.node("agent"));
  s.identity = config_identity(cfg.root());
  return s;
}

TrainSummary train(const RunSettings& s, const fs::path& folder, bool resume,
                   const TrainHooks& hooks) {
  // From here on a stop signal is recorded and the loop stops at its next episode end (with a
  // checkpoint); before the loop starts, that is the first episode end.
  const core::GracefulStop graceful;
  const c10::Device device = choose_device(s.device);
  std::unique_ptr<Environment> env = make_run_env(s);
  std::unique_ptr<Environment> eval_env = make_run_env(s);
  // eval.video_every: the GL context is made now, so a machine that cannot render fails first
  std::unique_ptr<EpisodeRecorder> recorder;
  if (s.video_every > 0) {
    recorder = std::make_unique<EpisodeRecorder>(*eval_env, s.video);
    fs::create_directories(folder / "video");
  }
  const auto obs_dim = static_cast<std::int64_t>(env->observation_spec().size());
  const auto act_dim = static_cast<std::int64_t>(env->action_spec().size());
  std::unique_ptr<Agent> agent = s.agent.make(
      obs_dim, act_dim, device,
      core::derive_seed(s.seed, {core::stream_id(core::StreamPurpose::init)}), hooks.threads);
  ReplayBuffer buffer(s.buffer_size, obs_dim, act_dim, device);

  LoopState st;
  st.rng = core::make_rng(s.seed, {core::stream_id(core::StreamPurpose::policy)});
  st.next_checkpoint = s.checkpoint_every;
  st.config = s.identity;
  if (resume) load_checkpoint(folder, *agent, buffer, st, s.identity);
  // The rows each log must hold up to the checkpoint's step (-1: not recorded, not checked).
  auto expected = [&](const char* name) {
    const auto it = st.log_rows.find(name);
    return resume && it != st.log_rows.end() ? it->second : std::int64_t{-1};
  };

  const bool states = logs_pendulum_states(s.env_name);
  Log train_log(folder / "train.csv",
                concat({"step", "updates", "episode", "episode_return", "steps_per_second"},
                       agent->metric_names()),
                resume, st.step, expected("train.csv"));
  Log eval_log(folder / "eval.csv", {"step", "episode", "return"}, resume, st.step,
               expected("eval.csv"));
  Log episode_log(folder / "episodes.csv", {"step", "episode", "return", "length"}, resume, st.step,
                  expected("episodes.csv"));
  std::unique_ptr<Log> state_log;
  if (states) {
    state_log = std::make_unique<Log>(folder / "states.csv",
                                      std::vector<std::string>{"step", "theta", "theta_dot"},
                                      resume, st.step, expected("states.csv"));
  }

  TrainSummary summary;
  core::Progress progress("deep train " + agent->name() + " " + s.env_name, s.steps, hooks.quiet);
  progress.advance(st.step);
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t first_step = st.step;
  auto window_start = start;
  std::int64_t window_steps = 0;

  Eigen::VectorXd obs;
  bool need_reset = true;
  double episode_return = 0.0;
  std::int64_t episode_length = 0;

  bool stop = false;
  auto evaluate_now = [&]() {
    ++st.evals;
    EvalVideos videos;
    if (recorder && st.evals % s.video_every == 0)
      videos = {recorder.get(), 1, [&](std::int64_t) {
                  return folder / "video" / ("step-" + std::to_string(st.step));
                }};
    EvalResult r = run_evaluation(*agent, *eval_env, s.eval_episodes, s.seed,
                                  static_cast<std::uint64_t>(st.evals), videos);
    r.step = st.step;
    for (std::size_t e = 0; e < r.returns.size(); ++e) {
      eval_log.write(st.step, static_cast<std::int64_t>(e), r.returns[e]);
    }
    eval_log.flush();
    progress.set_status(eval_status(r.returns));
    if (hooks.after_eval && !hooks.after_eval(r)) stop = true;
    summary.evals.push_back(std::move(r));
  };

  while (st.step < s.steps) {
    if (need_reset) {
      obs = env->reset(core::derive_seed(s.seed, {core::stream_id(core::StreamPurpose::noise),
                                                  static_cast<std::uint64_t>(st.episode)}));
      ++st.episode;
      need_reset = false;
      episode_return = 0.0;
      episode_length = 0;
    }
    const std::int64_t t = st.step + 1;
    Eigen::VectorXd action(act_dim);
    if (t <= s.random_steps) {
      for (Eigen::Index i = 0; i < action.size(); ++i)
        action[i] = 2.0 * core::uniform01(st.rng) - 1.0;
    } else {
      action = agent->act(obs, t, s.steps);
      check_finite(action, "the agent's action", t);
    }
    const StepResult r = env->step(action);
    check_finite(r.observation, "the observation", t);
    check_finite(Eigen::VectorXd::Constant(1, r.reward), "the reward", t);
    buffer.add(std::span<const double>(obs.data(), obs.size()),
               std::span<const double>(action.data(), action.size()), r.reward,
               std::span<const double>(r.observation.data(), r.observation.size()), r.terminated);
    if (state_log) {
      state_log->write(t, std::atan2(obs[1], obs[0]), obs[2]);
    }
    obs = r.observation;
    episode_return += r.reward;
    ++episode_length;
    st.step = t;

    const bool log_now = t % s.log_every == 0;
    const bool episode_end = r.terminated || r.truncated;
    // A stop signal (SIGTERM, SIGUSR1 from Slurm, Ctrl-C) checkpoints at this episode end.
    const bool stopping = core::stop_signal() != 0;
    const bool checkpoint_now =
        episode_end && (t >= st.next_checkpoint || t == s.steps || stopping);
    // Metrics cost device-to-host copies, so they are read only when logged or before a
    // checkpoint: a checkpoint is written only after an update whose losses were all finite.
    // updates_per_step updates, each on its own batch; the last one's metrics are logged.
    std::vector<double> metrics;
    for (std::int64_t u = 1; u <= s.agent.updates_per_step; ++u)
      metrics = agent->update(buffer.sample(s.batch_size, st.rng),
                              u == s.agent.updates_per_step && (log_now || checkpoint_now));
    st.updates += s.agent.updates_per_step;
    ++window_steps;
    progress.advance();
    for (std::size_t i = 0; i < metrics.size(); ++i) {
      if (!std::isfinite(metrics[i])) {
        fail("training metric " + agent->metric_names()[i] + " is not finite at step " +
             std::to_string(t) + "; the run stops here and the last checkpoint is left as it was");
      }
    }

    if (log_now) {
      const auto now = std::chrono::steady_clock::now();
      const double sps =
          window_steps / std::max(1e-9, std::chrono::duration<double>(now - window_start).count());
      window_start = now;
      window_steps = 0;
      // episode_return is empty until the first training episode has ended.
      std::vector<std::string> row{
          core::CsvWriter::to_field(t), core::CsvWriter::to_field(st.updates),
          core::CsvWriter::to_field(st.episode),
          std::isnan(st.last_return) ? std::string() : core::CsvWriter::to_field(st.last_return),
          core::CsvWriter::to_field(sps)};
      for (double m : metrics) row.push_back(core::CsvWriter::to_field(m));
      train_log.row(row);
      train_log.flush();
    }
    if (t % s.eval_every == 0 || t == s.steps) evaluate_now();

    if (episode_end) {
      st.last_return = episode_return;
      episode_log.write(t, st.episode - 1, episode_return, episode_length);
      need_reset = true;
      if (checkpoint_now) {
        while (st.next_checkpoint <= t) st.next_checkpoint += s.checkpoint_every;
        episode_log.flush();
        if (state_log) state_log->flush();
        st.log_rows.clear();
        for (const Log* log : {&train_log, &eval_log, &episode_log, state_log.get()})
          if (log != nullptr) st.log_rows[log->name()] = log->rows();
        save_checkpoint(folder, *agent, buffer, st);
        summary.last_checkpoint = (folder / kCheckpoint).string();
        if (stopping && t < s.steps) {
          throw Interrupted("signal " + std::to_string(core::stop_signal()) +
                                " received: stopped at step " + std::to_string(t) +
                                " after writing its checkpoint",
                            core::stop_signal());
        }
      }
    }
    if (stop || (hooks.keep_going && !hooks.keep_going(t))) break;
  }
  progress.finish();
  episode_log.flush();
  if (state_log) state_log->flush();
  summary.steps_done = st.step;
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.steps_per_second = (st.step - first_step) / std::max(1e-9, secs);
  return summary;
}

EvalResult evaluate_checkpoint(const RunSettings& s, const fs::path& folder, std::int64_t episodes,
                               std::uint64_t seed, const fs::path& video_folder,
                               const RecordingSettings& video) {
  const c10::Device device = choose_device(s.device);
  std::unique_ptr<Environment> env = make_run_env(s);
  const auto obs_dim = static_cast<std::int64_t>(env->observation_spec().size());
  const auto act_dim = static_cast<std::int64_t>(env->action_spec().size());
  std::unique_ptr<Agent> agent = s.agent.make(obs_dim, act_dim, device, 0, 1);
  ReplayBuffer buffer(s.buffer_size, obs_dim, act_dim, device);
  LoopState st;
  load_checkpoint(folder, *agent, buffer, st, s.identity);
  std::unique_ptr<EpisodeRecorder> recorder;
  EvalVideos videos;
  if (!video_folder.empty()) {
    recorder = std::make_unique<EpisodeRecorder>(*env, video);
    fs::create_directories(video_folder);
    videos = {recorder.get(), episodes,
              [&](std::int64_t e) { return video_folder / ("episode-" + std::to_string(e)); }};
  }
  EvalResult r = run_evaluation(*agent, *env, episodes, seed, 0, videos);
  r.step = st.step;
  return r;
}

}  // namespace maxinfo::deep
