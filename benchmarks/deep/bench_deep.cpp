// Google Benchmark program for deep/ on CPU: a 256×256×256 float32 torch::mm as the
// reference rate, gradient updates per second of every agent (sac, maxinfosac, eps-maxinfosac,
// sac-intrinsic) through the public make_agent/update API at 1 and 2 torch threads, the achieved
// GFLOP/s of each update against an analytic count of its matrix products, and environment steps
// per second of every registered task with random actions.
//
// Problem: batch 256, actor/critic hidden [256, 256], ensemble of 5 members [256, 256], obs dim 17
// and act dim 6 (cheetah-run's sizes), a replay buffer of 10000 random transitions, fixed seeds.
// run.sh builds this, runs it with OPENBLAS_NUM_THREADS=1 and =2, runs sac_update.py (the same SAC
// update in PyTorch Python) and prints a summary.
//
// Counters (all computed from this program's own steady-clock timing of the timed loop):
//   matmul:  GFLOP/s at 2·256³ flops per product;
//   update:  updates_per_s, GFLOP_per_update (the analytic count below), GFLOP/s, vs_matmul (the
//            achieved rate over the torch::mm rate at the same thread count, measured first in the
//            same process), vs_dnnl (the same over the dnnl_sgemm rate: the products the agents
//            actually call), and for the agents with an ensemble vs_sac_flop_scaled =
//            time / (sac_time · flops / flops_sac): 1 means the extra work runs at SAC's rate;
//   env:     steps_per_s and physics_steps_per_s.
// Environment: MAXINFO_SGEMM=torch sends the agents' products to torch::mm/bmm (OpenBLAS) instead
// of oneDNN; MAXINFO_PROFILE_DIR=DIR writes a libtorch profiler trace of 20 updates per agent
// (DIR/AGENT.json, chrome://tracing format) after its timing.
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>
#include <algorithm>

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"
#include "maxinfo/deep/nets/gemm.hpp"
#include "maxinfo/deep/nets/replay_buffer.hpp"

namespace {

namespace core = maxinfo::core;
namespace deep = maxinfo::deep;

constexpr std::int64_t kBatch = 256;
constexpr std::int64_t kHidden = 256;
constexpr std::int64_t kMembers = 5;
constexpr std::int64_t kObs = 17;
constexpr std::int64_t kAct = 6;
constexpr std::int64_t kBufferSize = 10000;
constexpr int kBatches = 32;  // distinct batches cycled through by the timed loop
constexpr int kWarmup = 3;    // untimed updates (Adam state allocation, first-touch pages)
constexpr std::uint64_t kSeed = 20260705;
constexpr std::int64_t kMatmulN = 256;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Analytic FLOP count of one update: matrix products only. A linear layer in -> out on R rows
// costs 2·in·out·R forward; its backward costs the same again for the weight gradient (when its
// weights are trained) and the same again for the input gradient (when something upstream needs
// it). So a trained layer costs 2× forward in backward, except a first layer whose input needs no
// gradient (1×), and a layer only backpropagated through to reach its input costs 1× forward.
// Everything is in multiply-accumulates per row (sum of in·out over the layers).

struct NetMacs {
  double all;    // sum of in·out over every layer
  double first;  // the first layer's in·out (whose input gradient is skipped when not needed)
};

// Tanh-Gaussian actor: trunk obs -> 256 -> 256 (ReLU), then the mean and log-std heads 256 -> act.
constexpr NetMacs kActor{kObs * kHidden + kHidden * kHidden + 2.0 * kHidden * kAct,
                         static_cast<double>(kObs* kHidden)};
// Twin critic: two MLPs [obs, act] -> 256 -> 256 -> 1.
constexpr NetMacs kCritic{2.0 * ((kObs + kAct) * kHidden + kHidden * kHidden + kHidden),
                          2.0 * (kObs + kAct) * kHidden};
// Ensemble: E members [obs, act] -> 256 -> 256 -> obs + 1, one baddbmm per layer.
constexpr NetMacs kEnsemble{
    kMembers *
        static_cast<double>((kObs + kAct) * kHidden + kHidden * kHidden + kHidden * (kObs + 1)),
    kMembers* static_cast<double>((kObs + kAct) * kHidden)};

double fwd(double macs, double rows) {
  return 2.0 * macs * rows;
}

// SacLearner::update (deep/agents/sac.cpp) without a bonus.
double sac_flops(double b) {
  double f = 0;
  // Critic target (no grad): actor sample on s', target twin critic on (s', a').
  f += fwd(kActor.all, b) + fwd(kCritic.all, b);
  // Critic loss: forward, backward with weight gradients everywhere and input gradients for all
  // but the first layer (its input, the stored (s, a), needs none).
  f += fwd(kCritic.all, b) + fwd(kCritic.all, b) + fwd(kCritic.all - kCritic.first, b);
  // Actor loss: actor forward, critic forward on (s, a~π); autograd::grad w.r.t. the actor only,
  // so the critic is backpropagated to the action only (1× forward, first layer included) and the
  // actor gets weight gradients everywhere, input gradients for all but its first layer.
  f += fwd(kActor.all, b) + fwd(kCritic.all, b) + fwd(kCritic.all, b);
  f += fwd(kActor.all, b) + fwd(kActor.all - kActor.first, b);
  return f;
}

// Ensemble::train_step on b rows: forward, weight gradients everywhere, input gradients for all
// but the first layer.
double ensemble_train_flops(double b) {
  return fwd(kEnsemble.all, b) + fwd(kEnsemble.all, b) + fwd(kEnsemble.all - kEnsemble.first, b);
}

// MaxInfoSAC: SAC + target bonus (ensemble on B rows, no grad) + the tuned actor bonus (target
// actor on B rows, one 2B-row ensemble forward, backward to the action for the first B rows only:
// Ensemble::information_gain_pair) + one ensemble training step on B rows.
double maxinfosac_flops(double b) {
  double f = sac_flops(b);
  f += fwd(kEnsemble.all, b);
  f += fwd(kActor.all, b) + fwd(kEnsemble.all, 2 * b);
  f += fwd(kEnsemble.all, b);
  f += ensemble_train_flops(b);
  return f;
}

// sac-intrinsic: SAC + target bonus (B rows) + untuned actor bonus (B rows forward and backward to
// the action) + one ensemble training step.
double sac_intrinsic_flops(double b) {
  return sac_flops(b) + fwd(kEnsemble.all, b) + 2 * fwd(kEnsemble.all, b) + ensemble_train_flops(b);
}

// eps-maxinfosac: the intrinsic reward IG(s, a) (ensemble on B rows, no grad), two SAC updates,
// one ensemble training step.
double eps_maxinfosac_flops(double b) {
  return fwd(kEnsemble.all, b) + 2 * sac_flops(b) + ensemble_train_flops(b);
}

// REDQ's update (N critics as one batched product per layer; kCritic is two of them): the target
// (actor on s', the M drawn target critics only), the critic loss (forward and backward of all
// N), and, once per actor_every updates, the actor loss (actor, N critics forward and backward to
// the action).
double redq_flops(double b, double n, double m, double actor_every) {
  const double critics = n / 2.0;  // in units of kCritic
  double f = fwd(kActor.all, b) + m / 2.0 * fwd(kCritic.all, b);
  f += critics * (2 * fwd(kCritic.all, b) + fwd(kCritic.all - kCritic.first, b));
  const double actor = fwd(kActor.all, b) + critics * 2 * fwd(kCritic.all, b) + fwd(kActor.all, b) +
                       fwd(kActor.all - kActor.first, b);
  return f + actor / actor_every;
}

// The bonus's cost in a MaxInfo learner with the actor every actor_every updates: the target
// bonus and the ensemble step every update, the tuned actor bonus with the actor.
double maxinfo_bonus_flops(double b, double actor_every) {
  const double actor_bonus = fwd(kActor.all, b) + fwd(kEnsemble.all, 2 * b) + fwd(kEnsemble.all, b);
  return fwd(kEnsemble.all, b) + ensemble_train_flops(b) + actor_bonus / actor_every;
}

double agent_flops(const std::string& name) {
  if (name == "sac") return sac_flops(kBatch);
  if (name == "maxinfosac") return maxinfosac_flops(kBatch);
  if (name == "eps-maxinfosac") return eps_maxinfosac_flops(kBatch);
  if (name == "sac-intrinsic") return sac_intrinsic_flops(kBatch);
  // DroQ's dropout and LayerNorm are elementwise: its products are SAC's (the actor maximises the
  // mean of the two critics instead of their min). OAC's update is SAC's; its shift is in act().
  if (name == "droq" || name == "oac") return sac_flops(kBatch);
  if (name == "maxinfodroq" || name == "maxinfooac") return maxinfosac_flops(kBatch);
  if (name == "redq") return redq_flops(kBatch, 10, 2, 20);
  if (name == "maxinforedq") return redq_flops(kBatch, 10, 2, 20) + maxinfo_bonus_flops(kBatch, 20);
  return 0;
}

// Results of earlier benchmarks in this process, for the ratio counters (Google Benchmark runs
// benchmarks in registration order; the last run of each overwrites its entry).
std::map<int, double>& matmul_gflops() {
  static std::map<int, double> m;
  return m;
}
double& dnnl_gflops() {
  static double g = 0;
  return g;
}
std::map<std::pair<std::string, int>, double>& update_seconds() {
  static std::map<std::pair<std::string, int>, double> m;
  return m;
}

// ---------------------------------------------------------------------------------------------

void BM_Matmul(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  torch::set_num_threads(threads);
  torch::manual_seed(kSeed);
  const torch::Tensor a = torch::randn({kMatmulN, kMatmulN});
  const torch::Tensor b = torch::randn({kMatmulN, kMatmulN});
  for (int i = 0; i < kWarmup; ++i) benchmark::DoNotOptimize(torch::mm(a, b).data_ptr());
  const auto start = Clock::now();
  for (auto _ : state) {
    torch::Tensor c = torch::mm(a, b);
    benchmark::DoNotOptimize(c.data_ptr());
  }
  const double s = seconds_since(start);
  const double flops = 2.0 * kMatmulN * kMatmulN * kMatmulN;
  const double gflops = flops * static_cast<double>(state.iterations()) / s / 1e9;
  matmul_gflops()[threads] = gflops;
  state.counters["GFLOP/s"] = gflops;
  state.counters["torch_threads"] = torch::get_num_threads();
}
BENCHMARK(BM_Matmul)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()->Unit(
    benchmark::kMicrosecond);

// The same product through oneDNN's dnnl_sgemm (row-major), which Debian's libtorch loads with
// libdnnl.so.2: found at run time, skipped when absent. The agents' products go there too
// (deep/nets/gemm.hpp), so this is the rate their vs_dnnl counters divide by.
void BM_MatmulDnnl(benchmark::State& state) {
  using Sgemm = int (*)(char, char, std::int64_t, std::int64_t, std::int64_t, float, const float*,
                        std::int64_t, const float*, std::int64_t, float, float*, std::int64_t);
  auto* sgemm = reinterpret_cast<Sgemm>(dlsym(RTLD_DEFAULT, "dnnl_sgemm"));
  if (sgemm == nullptr) {
    state.SkipWithError("dnnl_sgemm is not in this process");
    return;
  }
  torch::set_num_threads(1);  // oneDNN's OpenMP team follows libtorch's thread count
  torch::manual_seed(kSeed);
  const torch::Tensor a = torch::randn({kMatmulN, kMatmulN});
  const torch::Tensor b = torch::randn({kMatmulN, kMatmulN});
  torch::Tensor c = torch::empty({kMatmulN, kMatmulN});
  const std::int64_t n = kMatmulN;
  auto once = [&] {
    sgemm('N', 'N', n, n, n, 1.0f, a.data_ptr<float>(), n, b.data_ptr<float>(), n, 0.0f,
          c.data_ptr<float>(), n);
  };
  for (int i = 0; i < kWarmup; ++i) once();
  const auto start = Clock::now();
  for (auto _ : state) {
    once();
    benchmark::DoNotOptimize(c.data_ptr());
  }
  const double s = seconds_since(start);
  dnnl_gflops() = 2.0 * n * n * n * static_cast<double>(state.iterations()) / s / 1e9;
  state.counters["GFLOP/s"] = dnnl_gflops();
  state.counters["max_abs_diff_vs_torch_mm"] = (torch::mm(a, b) - c).abs().max().item<double>();
}
BENCHMARK(BM_MatmulDnnl)->UseRealTime()->Unit(benchmark::kMicrosecond);

// A buffer of kBufferSize random transitions (obs ~ N(0, 1), actions ~ U[-1, 1], next_obs = obs +
// 0.1·N(0, 1), reward ~ U[0, 1], 1% terminated).
deep::ReplayBuffer random_buffer(core::Rng& rng) {
  deep::ReplayBuffer buffer(kBufferSize, kObs, kAct);
  std::vector<double> obs(kObs), act(kAct), next(kObs);
  for (std::int64_t t = 0; t < kBufferSize; ++t) {
    for (auto& x : obs) x = core::standard_normal(rng);
    for (auto& x : act) x = 2.0 * core::uniform01(rng) - 1.0;
    for (std::int64_t i = 0; i < kObs; ++i) next[i] = obs[i] + 0.1 * core::standard_normal(rng);
    buffer.add(obs, act, core::uniform01(rng), next, core::uniform01(rng) < 0.01);
  }
  return buffer;
}

// Updates per second of agent `name` through make_agent/update, batches pre-sampled from the
// buffer (sampling is timed separately in BM_ReplaySample).
// Args: libtorch intra-op threads, and the agent's task threads (make_agent's threads: the twin
// critic's heads side by side). maxinfo deep train runs torch 1 / task = --threads.
void BM_Update(benchmark::State& state, const std::string& name) {
  const int threads = static_cast<int>(state.range(0));
  const int task_threads = static_cast<int>(state.range(1));
  torch::set_num_threads(threads);
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::problem)});
  const deep::ReplayBuffer buffer = random_buffer(rng);
  std::vector<deep::TransitionBatch> batches;
  for (int i = 0; i < kBatches; ++i) batches.push_back(buffer.sample(kBatch, rng));

  YAML::Node node = deep::agent_defaults();
  node["name"] = name;
  std::unique_ptr<deep::Agent> agent =
      deep::make_agent(node, kObs, kAct, c10::Device(c10::kCPU), kSeed, task_threads);
  for (int i = 0; i < kWarmup; ++i) agent->update(batches[i % kBatches], false);

  std::size_t k = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    auto out = agent->update(batches[k++ % kBatches], false);
    benchmark::DoNotOptimize(out);
  }
  const double s = seconds_since(start) / static_cast<double>(state.iterations());
  update_seconds()[{name, threads * 10 + task_threads}] = s;
  if (const char* prof = std::getenv("MAXINFO_PROFILE_DIR"); prof != nullptr) {
    torch::autograd::profiler::RecordProfile guard(std::string(prof) + "/" + name + ".json");
    for (int i = 0; i < 20; ++i) agent->update(batches[i % kBatches], false);
  }

  const double flops = agent_flops(name);
  const double gflops = flops / s / 1e9;
  state.counters["updates_per_s"] = 1.0 / s;
  state.counters["GFLOP_per_update"] = flops / 1e9;
  state.counters["GFLOP/s"] = gflops;
  state.counters["torch_threads"] = torch::get_num_threads();
  state.counters["task_threads"] = task_threads;
  if (auto it = matmul_gflops().find(threads); it != matmul_gflops().end()) {
    state.counters["vs_matmul"] = gflops / it->second;
  }
  if (dnnl_gflops() > 0) state.counters["vs_dnnl"] = gflops / dnnl_gflops();
  if (name != "sac") {
    if (auto it = update_seconds().find({"sac", threads * 10 + task_threads});
        it != update_seconds().end()) {
      state.counters["vs_sac_flop_scaled"] = s / (it->second * flops / sac_flops(kBatch));
    }
  }
}
// MaxInfoSAC's actor-phase information gain alone, three ways that compute the same values:
// mode 1 = as the agent does it (Ensemble::information_gain_pair: one 2B-row forward [π; π̄],
// backward over the π rows only); mode 2 = autograd on the same 2B-row pass, whose backward runs
// over all 2B rows (the π̄ half multiplies zeros); mode 0 = the π rows with grad and the π̄ rows in
// a separate no-grad pass.
void BM_EnsembleActorPass(benchmark::State& state) {
  const std::int64_t mode = state.range(0);
  torch::set_num_threads(static_cast<int>(state.range(1)));
  torch::manual_seed(kSeed);
  deep::EnsembleOptions o;
  o.obs_dim = kObs;
  o.act_dim = kAct;
  o.members = kMembers;
  o.hidden = {kHidden, kHidden};
  deep::Ensemble ensemble(o);
  const torch::Tensor obs = torch::randn({kBatch, kObs});
  const torch::Tensor target_action = torch::rand({kBatch, kAct}) * 2 - 1;
  const torch::Tensor action = (torch::rand({kBatch, kAct}) * 2 - 1).requires_grad_(true);
  auto once = [&] {
    torch::Tensor ig;
    if (mode == 1) {
      ig = ensemble->information_gain_pair(obs, action, target_action).first;
    } else if (mode == 2) {
      const torch::Tensor both =
          ensemble->information_gain(torch::cat({obs, obs}), torch::cat({action, target_action}));
      ig = both.slice(0, 0, kBatch);
    } else {
      ig = ensemble->information_gain(obs, action);
      torch::NoGradGuard no_grad;
      benchmark::DoNotOptimize(ensemble->information_gain(obs, target_action).data_ptr());
    }
    const torch::Tensor g = torch::autograd::grad({ig.mean()}, {action})[0];
    benchmark::DoNotOptimize(g.data_ptr());
  };
  for (int i = 0; i < kWarmup; ++i) once();
  const auto start = Clock::now();
  for (auto _ : state) once();
  const double s = seconds_since(start) / static_cast<double>(state.iterations());
  state.counters["passes_per_s"] = 1.0 / s;
  state.counters["GFLOP_useful"] =
      (fwd(kEnsemble.all, 2 * kBatch) + fwd(kEnsemble.all, kBatch)) / 1e9;
}
BENCHMARK(BM_EnsembleActorPass)
    ->ArgsProduct({{1, 2, 0}, {1}})
    ->ArgNames({"mode", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// ReplayBuffer::sample of one batch of 256 (what the trainer pays per update besides update()).
void BM_ReplaySample(benchmark::State& state) {
  torch::set_num_threads(1);
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::problem)});
  const deep::ReplayBuffer buffer = random_buffer(rng);
  for (auto _ : state) {
    deep::TransitionBatch b = buffer.sample(kBatch, rng);
    benchmark::DoNotOptimize(b.obs.data_ptr());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReplaySample)->UseRealTime()->Unit(benchmark::kMicrosecond);

// Environment steps per second with uniform random actions in [-1, 1], resetting (with a new
// seed) whenever an episode terminates or is truncated; resets are inside the timing.
void BM_EnvStep(benchmark::State& state, const std::string& name) {
  std::unique_ptr<deep::Environment> env = deep::make_environment(name);
  const Eigen::Index act_dim = env->action_spec().size();
  core::Rng rng = core::make_rng(kSeed, {core::stream_id(core::StreamPurpose::policy)});
  std::uint64_t episode = 0;
  env->reset(kSeed + episode++);
  Eigen::VectorXd action(act_dim);
  std::int64_t resets = 0;
  const auto start = Clock::now();
  for (auto _ : state) {
    for (Eigen::Index i = 0; i < act_dim; ++i) action[i] = 2.0 * core::uniform01(rng) - 1.0;
    const deep::StepResult r = env->step(action);
    benchmark::DoNotOptimize(r.reward);
    if (r.terminated || r.truncated) {
      env->reset(kSeed + episode++);
      ++resets;
    }
  }
  const double s = seconds_since(start);
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_s"] = steps / s;
  state.counters["physics_steps_per_s"] = steps * env->physics_steps_per_step() / s;
  state.counters["resets"] = static_cast<double>(resets);
}

}  // namespace

int main(int argc, char** argv) {
  // sac first: the other agents' vs_sac_flop_scaled counters divide by its time.
  for (const char* agent : {"sac", "maxinfosac", "eps-maxinfosac", "sac-intrinsic", "redq",
                            "maxinforedq", "droq", "maxinfodroq", "oac", "maxinfooac"}) {
    std::string id = agent;
    std::replace(id.begin(), id.end(), '-', '_');
    benchmark::RegisterBenchmark(("BM_Update/" + id).c_str(), BM_Update, std::string(agent))
        ->Args({1, 1})
        ->Args({1, 2})
        ->Args({2, 1})
        ->ArgNames({"torch", "task"})
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string& name : deep::environment_names()) {
    benchmark::RegisterBenchmark(("BM_EnvStep/" + name).c_str(), BM_EnvStep, name)
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
  }
  // MAXINFO_SGEMM=torch routes the agents' products through torch::mm/bmm (OpenBLAS) instead of
  // oneDNN, to price the difference in one build.
  const char* sgemm = std::getenv("MAXINFO_SGEMM");
  if (sgemm != nullptr && std::string(sgemm) == "torch") deep::use_onednn_sgemm(false);
  benchmark::AddCustomContext("agent_sgemm", deep::onednn_sgemm_enabled() ? "onednn" : "torch");
  const char* blas = std::getenv("OPENBLAS_NUM_THREADS");
  benchmark::AddCustomContext("OPENBLAS_NUM_THREADS", blas != nullptr ? blas : "unset");
  benchmark::AddCustomContext("flops_sac", std::to_string(sac_flops(kBatch)));
  benchmark::AddCustomContext("flops_maxinfosac", std::to_string(maxinfosac_flops(kBatch)));
  benchmark::AddCustomContext("flops_eps-maxinfosac", std::to_string(eps_maxinfosac_flops(kBatch)));
  benchmark::AddCustomContext("flops_sac-intrinsic", std::to_string(sac_intrinsic_flops(kBatch)));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
