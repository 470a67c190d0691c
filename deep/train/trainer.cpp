#include "deep/train/trainer.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "core/run_folder.hpp"
#include "core/statistics.hpp"
#include "deep/agents/archive.hpp"
#include "deep/agents/registry.hpp"
#include "deep/agents/settings.hpp"
#include "deep/envs/environment.hpp"
#include "deep/envs/registry.hpp"
#include "deep/nets/device.hpp"

namespace maxinfo::deep {
namespace fs = std::filesystem;

YAML::Node deep_defaults() {
  YAML::Node n = YAML::Load(R"(
experiment: deep       # which experiment a config is for (maxinfo compare reads it)
seed: 0                # master seed: networks, replay sampling, episodes, evaluation
device: cpu            # cpu | cuda | cuda:N
env:
  name: pendulum-swingup   # see `maxinfo list envs`
  model: ""                # a user MJCF for the task (needs the task's joint/actuator names)
  action_repeat: 0         # 0 = the task's default: 2 on MuJoCo tasks, 1 on gym tasks
  action_cost: 0.0         # r <- r - K ||a||_2 per physics step
steps: 50000           # agent steps (after action repeat)
batch_size: 256
buffer_size: 1000000   # capped at steps
random_steps: 0        # uniform random actions for the first steps (the official JAX code: 0)
eval:
  every: 10000         # agent steps between evaluations (and one at the end)
  episodes: 5          # deterministic episodes per evaluation
log_every: 1000        # agent steps between train.csv rows
checkpoint_every: 10000   # a checkpoint at the first episode end after each multiple
replicates: 1          # maxinfo deep train: seeds seed .. seed+replicates-1, each in OUT/seed-S when > 1
)");
  n["agent"] = agent_defaults();
  return n;
}

bool logs_pendulum_states(const std::string& env_name) {
  return env_name == "pendulum-swingup" || env_name == "pendulum";
}

namespace {

constexpr const char* kCheckpoint = "checkpoint.pt";

// The run's settings, read once from the resolved config.
struct RunSettings {
  std::uint64_t seed = 0;
  std::string device = "cpu";
  std::string env_name, env_model;
  int action_repeat = 1;
  double action_cost = 0.0;
  std::int64_t steps = 0, batch_size = 0, buffer_size = 0, random_steps = 0;
  std::int64_t eval_every = 0, eval_episodes = 0, log_every = 0, checkpoint_every = 0;
  YAML::Node agent;
};

RunSettings read_settings(const core::Config& cfg) {
  RunSettings s;
  const YAML::Node& r = cfg.root();
  s.seed = cfg.get<std::uint64_t>("seed");
  s.device = cfg.get<std::string>("device");
  s.env_name = cfg.get<std::string>("env.name");
  s.env_model = cfg.get<std::string>("env.model");
  const bool gym = s.env_name == "pendulum" || s.env_name == "mountaincar-continuous";
  const std::int64_t repeat = read_integer(r["env"], "action_repeat", "env.action_repeat", 0);
  s.action_repeat = repeat == 0 ? (gym ? 1 : 2) : static_cast<int>(repeat);
  s.action_cost = read_number(
      r["env"], "action_cost", "env.action_cost", [](double x) { return x >= 0; }, "a number >= 0");
  s.steps = read_integer(r, "steps", "steps", 1);
  s.batch_size = read_integer(r, "batch_size", "batch_size", 1);
  s.buffer_size = std::min(read_integer(r, "buffer_size", "buffer_size", 1), s.steps);
  s.random_steps = read_integer(r, "random_steps", "random_steps", 0);
  s.eval_every = read_integer(r["eval"], "every", "eval.every", 1);
  s.eval_episodes = read_integer(r["eval"], "episodes", "eval.episodes", 1);
  s.log_every = read_integer(r, "log_every", "log_every", 1);
  s.checkpoint_every = read_integer(r, "checkpoint_every", "checkpoint_every", 1);
  s.agent = cfg.node("agent");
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

// Deterministic returns of agent on env over episodes episodes seeded from (seed, index).
std::vector<double> run_evaluation(Agent& agent, Environment& env, std::int64_t episodes,
                                   std::uint64_t seed, std::uint64_t index) {
  std::vector<double> returns;
  for (std::int64_t e = 0; e < episodes; ++e) {
    Eigen::VectorXd obs = env.reset(core::derive_seed(
        seed, {core::stream_id(core::StreamPurpose::eval), index, static_cast<std::uint64_t>(e)}));
    double total = 0.0;
    for (;;) {
      const StepResult r = env.step(agent.evaluate(obs));
      total += r.reward;
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
    if (!std::isfinite(total)) fail("evaluation return is not finite");
    returns.push_back(total);
  }
  return returns;
}

// A CSV log appended as the run goes; on resume it is cut back to the rows at or before the
// checkpoint's step (the rows a killed run wrote after its last checkpoint are replayed).
class Log {
 public:
  Log(const fs::path& path, std::vector<std::string> header, bool resume, std::int64_t keep_step)
      : path_(path) {
    if (resume && fs::exists(path)) {
      std::ifstream in(path);
      std::string line, kept;
      std::getline(in, line);
      kept = line + "\n";
      while (std::getline(in, line)) {
        if (line.empty()) continue;
        const std::int64_t step = std::stoll(line.substr(0, line.find(',')));
        if (step <= keep_step) kept += line + "\n";
      }
      {
        core::AtomicFile f(path);
        f.stream() << kept;
        f.commit();
      }
      out_.open(path, std::ios::app);
      writer_ = std::make_unique<core::CsvWriter>(out_, std::move(header), /*write_header=*/false);
    } else {
      out_.open(path, std::ios::trunc);
      writer_ = std::make_unique<core::CsvWriter>(out_, std::move(header));
    }
    if (!out_) fail("cannot write " + path.string());
  }
  core::CsvWriter& csv() { return *writer_; }
  void flush() { out_.flush(); }

 private:
  fs::path path_;
  std::ofstream out_;
  std::unique_ptr<core::CsvWriter> writer_;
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
  std::int64_t next_checkpoint = 0;
  double last_return = NAN;  // the last finished training episode's return
  core::Rng rng;             // replay sampling and random actions
};

void save_checkpoint(const fs::path& folder, const Agent& agent, const ReplayBuffer& buffer,
                     const LoopState& st) {
  torch::serialize::OutputArchive archive;
  agent.save(archive);
  buffer.save(archive);
  write_int(archive, "loop/step", st.step);
  write_int(archive, "loop/episode", st.episode);
  write_int(archive, "loop/evals", st.evals);
  write_int(archive, "loop/next_checkpoint", st.next_checkpoint);
  write_double(archive, "loop/last_return", st.last_return);
  write_rng(archive, "loop/rng", st.rng);
  write_text(archive, "loop/agent", agent.name());
  const fs::path tmp = folder / (std::string(kCheckpoint) + ".tmp");
  archive.save_to(tmp.string());
  fs::rename(tmp, folder / kCheckpoint);  // atomic: a kill leaves the old or the new one
}

void load_checkpoint(const fs::path& folder, Agent& agent, ReplayBuffer& buffer, LoopState& st) {
  const fs::path file = folder / kCheckpoint;
  if (!fs::exists(file)) {
    usage_fail("--resume " + folder.string() + ": no " + kCheckpoint +
               " in it (a run writes its first checkpoint after checkpoint_every steps)");
  }
  torch::serialize::InputArchive archive;
  archive.load_from(file.string());
  const std::string saved = read_text(archive, "loop/agent");
  if (saved != agent.name()) {
    fail("checkpoint " + file.string() + " is of agent " + saved + ", the config says " +
         agent.name());
  }
  agent.load(archive);
  buffer.load(archive);
  st.step = read_int(archive, "loop/step");
  st.episode = read_int(archive, "loop/episode");
  st.evals = read_int(archive, "loop/evals");
  st.next_checkpoint = read_int(archive, "loop/next_checkpoint");
  st.last_return = read_double(archive, "loop/last_return");
  read_rng(archive, "loop/rng", st.rng);
}

std::string eval_status(const std::vector<double>& returns) {
  std::ostringstream s;
  s << "eval " << std::fixed << std::setprecision(1) << core::mean(returns);
  return s.str();
}

}  // namespace

TrainSummary train(const core::Config& cfg, const fs::path& folder, bool resume,
                   const TrainHooks& hooks) {
  const RunSettings s = read_settings(cfg);
  const c10::Device device = choose_device(s.device);
  std::unique_ptr<Environment> env = make_run_env(s);
  std::unique_ptr<Environment> eval_env = make_run_env(s);
  const auto obs_dim = static_cast<std::int64_t>(env->observation_spec().size());
  const auto act_dim = static_cast<std::int64_t>(env->action_spec().size());
  std::unique_ptr<Agent> agent = make_agent(
      s.agent, obs_dim, act_dim, device,
      core::derive_seed(s.seed, {core::stream_id(core::StreamPurpose::init)}), hooks.threads);
  ReplayBuffer buffer(s.buffer_size, obs_dim, act_dim, device);

  LoopState st;
  st.rng = core::make_rng(s.seed, {core::stream_id(core::StreamPurpose::policy)});
  st.next_checkpoint = s.checkpoint_every;
  if (resume) load_checkpoint(folder, *agent, buffer, st);

  const bool states = logs_pendulum_states(s.env_name);
  Log train_log(
      folder / "train.csv",
      concat({"step", "episode", "episode_return", "steps_per_second"}, agent->metric_names()),
      resume, st.step);
  Log eval_log(folder / "eval.csv", {"step", "episode", "return"}, resume, st.step);
  Log episode_log(folder / "episodes.csv", {"step", "episode", "return", "length"}, resume,
                  st.step);
  std::unique_ptr<Log> state_log;
  if (states) {
    state_log = std::make_unique<Log>(folder / "states.csv",
                                      std::vector<std::string>{"step", "theta", "theta_dot"},
                                      resume, st.step);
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
    EvalResult r{st.step, run_evaluation(*agent, *eval_env, s.eval_episodes, s.seed,
                                         static_cast<std::uint64_t>(st.evals))};
    for (std::size_t e = 0; e < r.returns.size(); ++e) {
      eval_log.csv().write(st.step, static_cast<std::int64_t>(e), r.returns[e]);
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
      state_log->csv().write(t, std::atan2(obs[1], obs[0]), obs[2]);
    }
    obs = r.observation;
    episode_return += r.reward;
    ++episode_length;
    st.step = t;

    const bool log_now = t % s.log_every == 0;
    const bool episode_end = r.terminated || r.truncated;
    const bool checkpoint_now = episode_end && (t >= st.next_checkpoint || t == s.steps);
    // Metrics cost device-to-host copies, so they are read only when logged or before a
    // checkpoint: a checkpoint is written only after an update whose losses were all finite.
    const std::vector<double> metrics =
        agent->update(buffer.sample(s.batch_size, st.rng), log_now || checkpoint_now);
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
      std::vector<std::string> row{
          core::CsvWriter::to_field(t), core::CsvWriter::to_field(st.episode),
          core::CsvWriter::to_field(st.last_return), core::CsvWriter::to_field(sps)};
      for (double m : metrics) row.push_back(core::CsvWriter::to_field(m));
      train_log.csv().row(row);
      train_log.flush();
    }
    if (t % s.eval_every == 0 || t == s.steps) evaluate_now();

    if (episode_end) {
      st.last_return = episode_return;
      episode_log.csv().write(t, st.episode - 1, episode_return, episode_length);
      need_reset = true;
      if (checkpoint_now) {
        while (st.next_checkpoint <= t) st.next_checkpoint += s.checkpoint_every;
        episode_log.flush();
        if (state_log) state_log->flush();
        save_checkpoint(folder, *agent, buffer, st);
        summary.last_checkpoint = (folder / kCheckpoint).string();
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

EvalResult evaluate_checkpoint(const fs::path& folder, std::int64_t episodes, std::uint64_t seed) {
  core::Config cfg(deep_defaults());
  cfg.merge_file((folder / "config.yaml").string());
  RunSettings s = read_settings(cfg);
  const c10::Device device = choose_device(s.device);
  std::unique_ptr<Environment> env = make_run_env(s);
  const auto obs_dim = static_cast<std::int64_t>(env->observation_spec().size());
  const auto act_dim = static_cast<std::int64_t>(env->action_spec().size());
  std::unique_ptr<Agent> agent = make_agent(s.agent, obs_dim, act_dim, device, 0);
  ReplayBuffer buffer(s.buffer_size, obs_dim, act_dim, device);
  LoopState st;
  load_checkpoint(folder, *agent, buffer, st);
  return {st.step, run_evaluation(*agent, *env, episodes, seed, 0)};
}

}  // namespace maxinfo::deep
