// End-to-end: `maxinfo deep train|eval`, `plot` of several deep runs, resume after a real kill,
// and the errors users get for bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "cli_helpers.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A fast pendulum run: small networks, short evaluations.
const std::string kSmall =
    "deep train --quiet --env pendulum --set batch_size=32 --set 'agent.hidden=[32,32]' "
    "--set 'agent.ensemble.hidden=[32,32]' --set eval.every=250 --set eval.episodes=2 "
    "--set checkpoint_every=300 --set log_every=100 ";

// Runs args into DIR/whole, then again into DIR/killed, SIGKILLed once its first checkpoint
// exists, resumes that, and expects the same eval.csv and episodes.csv as the whole run.
void expect_a_killed_run_resumes_as_whole(const TempDir& dir, const std::string& args) {
  ASSERT_EQ(run_maxinfo(args + "--out " + dir.str("whole")).exit_code, 0);
  const fs::path killed = dir.path() / "killed", pid_file = dir.path() / "pid";
  const std::string cmd = std::string(MAXINFO_BINARY) + " " + args + "--out " + killed.string() +
                          " > /dev/null 2>&1 & echo $! > " + pid_file.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(killed / "checkpoint.pt") &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(killed / "checkpoint.pt"));
  pid_t pid = 0;
  std::ifstream(pid_file) >> pid;
  ASSERT_GT(pid, 0);
  ::kill(pid, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_THAT(read_file(killed / "meta.json"), HasSubstr("\"complete\": false"))
      << "the run finished before it was killed";
  const CommandOutput r = run_maxinfo("deep train --quiet --resume " + killed.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(dir.path() / "whole" / "eval.csv"), read_file(killed / "eval.csv"));
  EXPECT_EQ(read_file(dir.path() / "whole" / "episodes.csv"), read_file(killed / "episodes.csv"));
}

// The product path is printed and recorded; MAXINFO_SGEMM=torch switches it, a bad value is
// refused before any folder exists. The environment the suite runs in (CI runs the deep label a
// second time with MAXINFO_SGEMM=torch) decides what the default run must report.
TEST(CliDeep, TrainPrintsAndRecordsTheMatrixProductPath) {
  TempDir dir("deep-sgemm");
  const std::string tiny =
      "deep train --env pendulum --steps 60 --set batch_size=16 --set 'agent.hidden=[8]' "
      "--set 'agent.ensemble.hidden=[8]' --set eval.every=60 --set eval.episodes=1 --out ";
  const CommandOutput t = run_maxinfo_env("MAXINFO_SGEMM=torch", tiny + dir.str("torch"));
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_THAT(t.output, HasSubstr("matrix products: torch"));
  EXPECT_EQ(meta_of(dir.path() / "torch").value("sgemm", ""), "torch");

  const CommandOutput d = run_maxinfo(tiny + dir.str("default"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const std::string recorded = meta_of(dir.path() / "default").value("sgemm", "");
  const char* env = std::getenv("MAXINFO_SGEMM");
  if (env != nullptr && std::string(env) == "torch") {
    EXPECT_EQ(recorded, "torch");
  } else {
    EXPECT_TRUE(recorded == "onednn" || recorded == "torch") << recorded;
    EXPECT_THAT(d.output, HasSubstr("matrix products: " + recorded));
  }

  const CommandOutput bad = run_maxinfo_env("MAXINFO_SGEMM=blas", tiny + dir.str("bad"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("MAXINFO_SGEMM='blas': allowed are auto"));
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
}

TEST(CliDeep, TrainWritesLogsCheckpointAndPlotsThenEvalAndPlotReadThem) {
  TempDir dir("deep-train");
  const CommandOutput r =
      run_maxinfo(kSmall + "--agent maxinfosac --steps 600 --out " + dir.str("a"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("maxinfosac: final evaluation return"));
  const fs::path run = dir.path() / "a";
  for (const char* f : {"config.yaml", "meta.json", "train.csv", "eval.csv", "episodes.csv",
                        "states.csv", "checkpoint.pt", "learning_curve.png", "learning_curve.svg",
                        "temperatures.png", "coverage.png", "coverage.csv"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  const core::CsvTable train = core::read_csv(run / "train.csv");
  for (const char* c : {"critic_loss", "actor_loss", "alpha", "beta", "entropy", "info_gain",
                        "target_info_gain", "steps_per_second"})
    EXPECT_NO_THROW(train.column(c)) << c;
  EXPECT_EQ(train.rows.size(), 6u);
  const core::CsvTable eval = core::read_csv(run / "eval.csv");
  EXPECT_EQ(eval.rows.size(), 2u * 3u);  // steps 250, 500, 600 (the end) x 2 episodes

  const CommandOutput e = run_maxinfo("deep eval --run " + run.string() + " --episodes 3");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_THAT(e.output, HasSubstr("checkpoint at step 600"));
  EXPECT_THAT(e.output, HasSubstr("mean return"));

  ASSERT_EQ(run_maxinfo(kSmall + "--agent sac --steps 600 --out " + dir.str("b")).exit_code, 0);
  const CommandOutput p =
      run_maxinfo("plot " + run.string() + " " + dir.str("b") + " --out " + dir.str("plots"));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const core::CsvTable curve = core::read_csv(dir.path() / "plots" / "learning_curve.csv");
  EXPECT_EQ(curve.rows.size(), 2u * 3u);  // two agents x three evaluation steps
  EXPECT_TRUE(fs::exists(dir.path() / "plots" / "coverage.png"));

  // A finished run is left alone by --resume; a used folder is refused without --force.
  const CommandOutput again = run_maxinfo("deep train --resume " + run.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("complete, skipped"));
  const CommandOutput used = run_maxinfo(kSmall + "--steps 600 --out " + run.string());
  EXPECT_EQ(used.exit_code, 2);
  EXPECT_THAT(used.output, HasSubstr("--force"));
}

TEST(CliDeep, AKilledRunResumesToTheSameEvaluationReturns) {
  TempDir dir("deep-kill");
  const std::string args = kSmall + "--agent eps-maxinfosac --set agent.hold_steps=8 --steps 3000 ";
  expect_a_killed_run_resumes_as_whole(dir, args);
}

TEST(CliDeep, BadInputExitsTwoNamingTheKeyAndLeavesNoFolder) {
  TempDir dir("deep-bad");
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--agent nope", "config key 'agent.name': unknown agent 'nope'; known: sac, maxinfosac"},
      {"--agent maxinfosca",
       "config key 'agent.name': unknown agent 'maxinfosca'; did you mean 'maxinfosac'? known: "},
      {"--env nope", "config key 'env.name': unknown environment 'nope'; known: pendulum"},
      {"--steps 0", "config key 'steps': expected a positive integer, got '0'"},
      {"--set agent.gamma=1", "config key 'agent.gamma': expected 0 <= gamma < 1, got '1'"},
      {"--set agent.typo=1", "typo"},
      {"--set env.model=/nonexistent.xml --env cartpole-swingup", "/nonexistent.xml"},
      {"--env pendulum --set env.model=x.xml", "takes no MuJoCo model"},
      {"--device cuda:7", "--device cuda:7"},
      {"--set 'agent.hidden=[0]'", "agent.hidden"},
      {"--agent redq --set agent.redq.target_subset=12",
       "config key 'agent.redq.target_subset': expected an integer in [1, 10] (at most "
       "agent.redq.critics), got '12'"},
      {"--agent redq --set agent.redq.target_subset=0",
       "config key 'agent.redq.target_subset': expected a positive integer, got '0'"},
      {"--agent droq --set agent.droq.dropout=1",
       "config key 'agent.droq.dropout': expected 0 <= p < 1, got '1'"},
      {"--agent oac --set agent.bonus=rnd", "agent 'oac' takes no exploration bonus"},
      {"--set agent.updates_per_step=0",
       "config key 'agent.updates_per_step': expected a positive integer, got '0'"},
      {"--set agent.bonus=rdn",
       "config key 'agent.bonus': unknown bonus 'rdn'; did you mean 'rnd'? known: "},
      {"--agent sac --set agent.bonus=rnd",
       "config key 'agent.bonus': agent 'sac' takes no exploration bonus, got 'rnd'"},
      {"--set agent.bonus=curiosity", "set agent.beta.tune=false"},
      {"--set agent.bonus=disagreement --set agent.disagreement.aggregate=median",
       "config key 'agent.disagreement.aggregate': expected mean, sum or max, got 'median'"},
  };
  for (const Case& c : cases) {
    const CommandOutput r = run_maxinfo("deep train --quiet " + c.args + " --out " + dir.str("x"));
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(fs::exists(dir.path() / "x")) << c.args;
  }
  const CommandOutput resume_set =
      run_maxinfo("deep train --resume " + dir.str() + " --set seed=1");
  EXPECT_EQ(resume_set.exit_code, 2);
  EXPECT_THAT(resume_set.output, HasSubstr("saved config.yaml"));
  const CommandOutput resume_none = run_maxinfo("deep train --resume " + dir.str());
  EXPECT_EQ(resume_none.exit_code, 2);
  EXPECT_THAT(resume_none.output, HasSubstr("no config.yaml"));
}

// Every bonus on every agent that takes one trains from the CLI and logs its own columns; a run
// with a bonus other than the default, killed after its first checkpoint, resumes to the same
// evaluations and episodes.
TEST(CliDeep, EveryBonusTrainsOnEveryBonusAgentAndAKilledRndRunResumes) {
  TempDir dir("deep-bonus");
  const std::string tiny = kSmall +
                           "--set 'agent.curiosity.hidden=[16]' --set 'agent.rnd.hidden=[16]' "
                           "--set 'agent.rnd_disagreement.hidden=[16]' --steps 120 ";
  const std::vector<std::pair<std::string, std::string>> bonuses = {
      {"information-gain", "info_gain"},
      {"disagreement", "disagreement"},
      {"curiosity", "curiosity"},
      {"rnd", "rnd_error"},
      {"rnd-disagreement", "rnd_disagreement"}};
  int n = 0;
  for (const char* agent : {"maxinfosac", "sac-intrinsic", "eps-maxinfosac"})
    for (const auto& [bonus, column] : bonuses) {
      const std::string out = dir.str("run" + std::to_string(n++));
      std::string args =
          tiny + "--set log_every=50 --agent " + agent + " --set agent.bonus=" + bonus;
      if (bonus == "curiosity" && std::string(agent) == "maxinfosac")
        args += " --set agent.beta.tune=false";
      const CommandOutput r = run_maxinfo(args + " --out " + out);
      ASSERT_EQ(r.exit_code, 0) << agent << " " << bonus << "\n" << r.output;
      EXPECT_THAT(read_file(fs::path(out) / "train.csv"), HasSubstr(column))
          << agent << " " << bonus;
      EXPECT_THAT(read_file(fs::path(out) / "config.yaml"), HasSubstr("bonus: " + bonus));
    }

  const std::string args = kSmall + "--set agent.bonus=rnd --steps 1500 ";
  expect_a_killed_run_resumes_as_whole(dir, args);
}

// The learners MaxInfoRL is compared with and boosts train from the CLI at a reduced
// update-to-data ratio, checkpoint, and load in deep eval; a redq run killed after its first
// checkpoint resumes to the same evaluations and episodes.
TEST(CliDeep, TheNewAgentsTrainAndEvaluateAndAKilledRedqRunResumes) {
  TempDir dir("deep-new-agents");
  for (const char* agent : {"redq", "maxinforedq", "droq", "maxinfodroq", "oac", "maxinfooac"}) {
    const fs::path out = dir.path() / agent;
    const CommandOutput r =
        run_maxinfo(kSmall +
                    "--steps 400 --set agent.updates_per_step=2 --set agent.redq.critics=4 "
                    "--agent " +
                    std::string(agent) + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << agent << "\n" << r.output;
    EXPECT_THAT(read_file(out / "train.csv"), HasSubstr("step,updates,episode")) << agent;
    EXPECT_TRUE(fs::exists(out / "checkpoint.pt")) << agent;
    const CommandOutput e = run_maxinfo("deep eval --run " + out.string() + " --episodes 1");
    EXPECT_EQ(e.exit_code, 0) << agent << "\n" << e.output;
  }
  const std::string args =
      kSmall +
      "--agent redq --set agent.updates_per_step=2 --set agent.redq.critics=4 --steps 1500 ";
  expect_a_killed_run_resumes_as_whole(dir, args);
}

TEST(CliDeep, CompareRanksScheduleVariantsByFinalReturnOverSeeds) {
  TempDir dir("deep-compare");
  {
    std::ofstream base(dir.path() / "base.yaml");
    base << "experiment: deep\nenv: {name: pendulum}\nsteps: 200\nreplicates: 2\n"
            "batch_size: 32\neval: {every: 100, episodes: 2}\n"
            "agent: {name: eps-maxinfosac, hidden: [32, 32], ensemble: {members: 3, "
            "hidden: [32, 32], learning_rate: 0.0003, noise_std: 0.001}}\n";
  }
  const CommandOutput r = run_maxinfo("compare --quiet --base " + dir.str("base.yaml") +
                                      " --vary agent.hold_steps=1,32 --out " + dir.str("cmp"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("higher is better"));
  const core::CsvTable ranking = core::read_csv(dir.path() / "cmp" / "compare.csv");
  ASSERT_EQ(ranking.rows.size(), 2u);
  const std::size_t mean = ranking.column("final evaluation return_mean");
  EXPECT_GE(std::stod(ranking.rows[0][mean]), std::stod(ranking.rows[1][mean]));
  EXPECT_EQ(ranking.rows[0][ranking.column("replicates")], "2");
  for (const char* f : {"cells/000/seed-0/eval.csv", "cells/001/seed-1/eval.csv",
                        "cells/000/learning_curve.png", "comparison.png"})
    EXPECT_TRUE(fs::exists(dir.path() / "cmp" / f)) << f;
}

TEST(CliDeep, ListShowsEnvironmentsAndAgents) {
  const CommandOutput envs = run_maxinfo("list envs");
  ASSERT_EQ(envs.exit_code, 0) << envs.output;
  EXPECT_THAT(envs.output, HasSubstr("cheetah-run    obs 17, act 6"));
  EXPECT_THAT(envs.output, HasSubstr("pendulum-swingup    obs 3, act 1"));
  const CommandOutput agents = run_maxinfo("list agents");
  ASSERT_EQ(agents.exit_code, 0) << agents.output;
  for (const char* a : {"sac", "maxinfosac", "eps-maxinfosac", "sac-intrinsic", "hold_steps"})
    EXPECT_THAT(agents.output, HasSubstr(a));
  const CommandOutput bonuses = run_maxinfo("list bonuses");
  ASSERT_EQ(bonuses.exit_code, 0) << bonuses.output;
  for (const char* b : {"information-gain", "disagreement", "curiosity  (stored transitions only)",
                        "rnd", "rnd-disagreement", "agent.rnd.embedding",
                        "agent that takes one: maxinfosac eps-maxinfosac sac-intrinsic"})
    EXPECT_THAT(bonuses.output, HasSubstr(b));
}

TEST(CliDeep, AnAgentRegisteredFromATestFileTrainsEvaluatesAndChecksItsOptions) {
  // maxinfo-deep-test-agent is the deep CLI plus tests/cli/uniform_random_agent.cpp, which
  // registers uniform-random (actions uniform on [-scale, scale], a = 0 in evaluation) and its
  // agent.scale key with one register_agent call.
  const std::string binary = MAXINFO_TEST_AGENT_BINARY;
  const CommandOutput list = run_shell(binary + " list agents");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_THAT(list.output, HasSubstr("uniform-random\n    uniform random actions"));
  EXPECT_THAT(list.output, HasSubstr("keys: agent.updates_per_step agent.scale"));
  EXPECT_THAT(list.output, HasSubstr("scale: 1.0"));
  const CommandOutput help = run_shell(binary + " deep train --help");
  EXPECT_THAT(help.output, HasSubstr("maxinfooac | uniform-random (default maxinfosac)"));
  EXPECT_THAT(help.output, HasSubstr(",hold_steps,lambda,redq,droq,oac,scale,bonus,"));
  TempDir dir("deep-registered");
  const CommandOutput run = run_shell(binary + " " + kSmall +
                                      "--agent uniform-random --set agent.scale=0.25 --steps 400 "
                                      "--out " +
                                      dir.str("run"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("uniform-random: final evaluation return"));
  const fs::path folder = dir.path() / "run";
  EXPECT_THAT(read_file(folder / "config.yaml"), HasSubstr("scale: 0.25"));
  // The option reached the agent: every batch's largest |action| is within (0.2, 0.25].
  const core::CsvTable train = core::read_csv(folder / "train.csv");
  ASSERT_EQ(train.rows.size(), 4u);
  for (std::size_t i = 0; i < train.rows.size(); ++i) {
    const double m = std::stod(train.rows[i][train.column("max_abs_action")]);
    EXPECT_LE(m, 0.25 + 1e-6) << i;
    EXPECT_GT(m, 0.2) << i;
  }
  // Its checkpoint holds its state; deep eval loads it and plays a = 0 (the same return each
  // episode: the gym pendulum's evaluation starts are seeded, so compare two evals instead).
  const CommandOutput e1 =
      run_shell(binary + " deep eval --run " + folder.string() + " --episodes 2 --seed 5");
  const CommandOutput e2 =
      run_shell(binary + " deep eval --run " + folder.string() + " --episodes 2 --seed 5");
  ASSERT_EQ(e1.exit_code, 0) << e1.output;
  EXPECT_THAT(e1.output, HasSubstr("uniform-random on pendulum, checkpoint at step 400"));
  EXPECT_EQ(e1.output, e2.output);

  const CommandOutput bad = run_shell(
      binary + " " + kSmall + "--agent uniform-random --set agent.scale=2 --out " + dir.str("bad"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("config key 'agent.scale': expected 0 < scale <= 1, got '2'"));
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
  const CommandOutput unknown =
      run_shell(binary + " " + kSmall + "--agent nope --out " + dir.str("bad"));
  EXPECT_THAT(unknown.output, HasSubstr("known: sac, maxinfosac, eps-maxinfosac, sac-intrinsic, "
                                        "redq, maxinforedq, droq, maxinfodroq, oac, maxinfooac, "
                                        "uniform-random"));
  // A bonus registered the same way (squared_action_bonus.cpp: c |a|^2): listed, its key set
  // from the command line, its column in train.csv, its bad value refused naming the key.
  EXPECT_THAT(run_shell(binary + " list bonuses").output,
              HasSubstr("squared-action\n    c * |a|^2 (a test-only bonus)\n    keys: "
                        "agent.squared_action.scale"));
  const CommandOutput bonus =
      run_shell(binary + " " + kSmall +
                "--steps 200 --agent sac-intrinsic --set agent.bonus=squared-action "
                "--set agent.squared_action.scale=0.5 --out " +
                dir.str("bonus"));
  ASSERT_EQ(bonus.exit_code, 0) << bonus.output;
  EXPECT_THAT(read_file(dir.path() / "bonus" / "train.csv"), HasSubstr(",squared_action,"));
  const CommandOutput bad_scale = run_shell(binary + " " + kSmall +
                                            "--agent maxinfosac --set agent.bonus=squared-action "
                                            "--set agent.squared_action.scale=0 --out " +
                                            dir.str("bad-scale"));
  EXPECT_EQ(bad_scale.exit_code, 2);
  EXPECT_THAT(bad_scale.output,
              HasSubstr("config key 'agent.squared_action.scale': expected a number > 0, got '0'"));
  // A task registered the same way (short_pendulum_env.cpp: the gym pendulum, 50-step episodes).
  EXPECT_THAT(run_shell(binary + " list envs").output, HasSubstr("pendulum-short    obs 3, act 1"));
  std::string on_short = kSmall;
  on_short.replace(on_short.find("--env pendulum "), 15, "--env pendulum-short ");
  const CommandOutput short_run = run_shell(
      binary + " " + on_short + "--agent uniform-random --steps 150 --out " + dir.str("short"));
  ASSERT_EQ(short_run.exit_code, 0) << short_run.output;
  const core::CsvTable episodes = core::read_csv(dir.path() / "short" / "episodes.csv");
  ASSERT_EQ(episodes.rows.size(), 3u);
  for (const auto& row : episodes.rows) EXPECT_EQ(row[episodes.column("length")], "50");
  EXPECT_TRUE(fs::exists(dir.path() / "short" / "states.csv"));  // its entry logs (θ, θ̇)
  // The shipped binary has neither.
  EXPECT_THAT(run_maxinfo("list agents").output, ::testing::Not(HasSubstr("uniform-random")));
  EXPECT_THAT(run_maxinfo("list envs").output, ::testing::Not(HasSubstr("pendulum-short")));
}

// `maxinfo` is built without libtorch (0.8 s and 166 MB to load) and hands whatever needs the
// deep module to maxinfo-deep beside it: the same output and exit codes, and a clear error
// naming the missing binary when it is not there.
TEST(CliDeep, TheBinaryWithoutLibtorchHandsDeepCommandsToMaxinfoDeep) {
  const CommandOutput needed = run_shell("ldd " + std::string(MAXINFO_BINARY));
  ASSERT_EQ(needed.exit_code, 0) << needed.output;
  EXPECT_THAT(needed.output, HasSubstr("libyaml-cpp"));  // ldd did list the libraries
  EXPECT_THAT(needed.output, ::testing::Not(HasSubstr("libtorch")));
  const std::string deep_binary = MAXINFO_DEEP_BINARY;
  for (const std::string args : {"list agents", "deep --help", "deep train --help"}) {
    const CommandOutput light = run_maxinfo(args), full = run_shell(deep_binary + " " + args);
    EXPECT_EQ(light.exit_code, 0) << args << "\n" << light.output;
    EXPECT_EQ(light.output, full.output) << args;
  }
  EXPECT_THAT(run_maxinfo("deep train --help").output, HasSubstr("Usage: maxinfo deep train"));
  TempDir dir("deep-handoff");
  const CommandOutput bad = run_maxinfo("deep train --quiet --agent nope --out " + dir.str("r"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;  // maxinfo-deep's usage error, passed through
  EXPECT_THAT(bad.output, HasSubstr("nope"));
  // Alone in a folder, the light binary still runs everything else and names what is missing.
  fs::copy_file(MAXINFO_BINARY, dir.path() / "maxinfo");
  const std::string alone = (dir.path() / "maxinfo").string();
  EXPECT_EQ(run_shell(alone + " list policies").exit_code, 0);
  const CommandOutput missing = run_shell(alone + " deep --help");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr((dir.path() / "maxinfo-deep").string()));
  EXPECT_EQ(run_shell(alone + " list envs").exit_code, 1);
}

TEST(CliDeep, ShippedConfigsRun) {
  TempDir dir("deep-configs");
  for (const char* name :
       {"deep-eps-maxinfosac", "deep-pendulum-swingup", "deep-cartpole-swingup-sparse"}) {
    const std::string file =
        std::string(MAXINFO_SOURCE_DIR) + "/experiments/configs/" + name + ".yaml";
    const CommandOutput r =
        run_maxinfo("deep train --quiet --config " + file +
                    " --steps 2 --set replicates=1 --set eval.episodes=1 --out " + dir.str(name));
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.output;
  }
}

// The figures' sweep files plan (every cell's config checked) and state their cell counts.
TEST(CliDeep, TheBaselineFiguresSweepFilesPlan) {
  TempDir dir("deep-fig-sweeps");
  const std::vector<std::pair<std::string, int>> files = {
      {"fig9-redq", 60},       {"fig12-rnd", 40},          {"fig13-15-eps", 50},
      {"fig17-oac", 40},       {"fig5-action-cost", 75},   {"fig12-rnd-small", 12},
      {"fig17-oac-small", 12}, {"fig13-15-eps-small", 12}, {"fig5-action-cost-small", 15},
      {"fig1-state", 120},     {"fig1-state-small", 18},   {"fig9-redq-small", 12}};
  for (const auto& [name, cells] : files) {
    const std::string file =
        std::string(MAXINFO_SOURCE_DIR) + "/experiments/sweeps/" + name + ".yaml";
    const CommandOutput r = run_maxinfo("sweep plan " + file + " --out " + dir.str(name));
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::to_string(cells) + " cells")) << name;
    EXPECT_THAT(r.output, HasSubstr("estimated CPU time: ")) << name;
  }
}

// The plan's CPU-time estimate grows with the networks' widths as their multiply-adds per row
// between 64-wide ends: [1024, 1024] costs 12 times [256, 256]; maxinfosac's ensemble counts as
// much as its actor and critics, so widening only those gives (12 + 1)/2 = 6.5.
TEST(CliDeep, TheCpuEstimateScalesWithTheNetworkWidths) {
  TempDir dir("deep-estimate-widths");
  auto estimate = [&](const std::string& name, const std::string& agent) {
    std::ofstream(dir.path() / (name + ".yaml"))
        << "command: deep train\nbase: {steps: 100000" << agent
        << "}\nvary: {eval.episodes: [1]}\nseeds: [0]\n";
    const CommandOutput r =
        run_maxinfo("sweep plan " + dir.str(name + ".yaml") + " --out " + dir.str(name));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::istringstream in(r.output.substr(r.output.find("estimated CPU time: ") + 20));
    double value = 0.0;
    std::string unit;
    in >> value >> unit;
    return value * (unit == "CPU-hours" ? 3600.0 : unit == "CPU-minutes" ? 60.0 : 1.0);
  };
  const double narrow = estimate("narrow", ", agent: {name: sac}");
  const double wide = estimate("wide", ", agent: {name: sac, hidden: [1024, 1024]}");
  EXPECT_NEAR(wide / narrow, 12.0, 0.6);
  const double info = estimate("info", ", agent: {name: maxinfosac}");
  const double info_wide =
      estimate("info-wide", ", agent: {name: maxinfosac, hidden: [1024, 1024]}");
  EXPECT_NEAR(info_wide / info, 6.5, 0.35);
}

// A short sac run of task with a checkpoint (600 steps: one 500-step episode ends first).
std::string tiny_video_run(const std::string& task, const std::string& extra = "") {
  return "deep train --quiet --env " + task +
         " --set agent.name=sac --set batch_size=32 --set 'agent.hidden=[32,32]' --set steps=600 "
         "--set eval.every=200 --set eval.episodes=1 --set checkpoint_every=100 " +
         extra + " --out ";
}

// The RGB frames of a video decoded by ffmpeg, each of w x h.
std::vector<std::string> decoded_frames(const fs::path& video, int w, int h) {
  const fs::path raw = video.string() + ".rgb";
  const CommandOutput d = run_shell("ffmpeg -v error -y -i " + video.string() +
                                    " -f rawvideo -pix_fmt rgb24 " + raw.string());
  EXPECT_EQ(d.exit_code, 0) << d.output;
  const std::string bytes = read_file(raw);
  fs::remove(raw);
  const std::size_t size = 3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  EXPECT_EQ(bytes.size() % size, 0u);
  std::vector<std::string> frames;
  for (std::size_t at = 0; at + size <= bytes.size(); at += size)
    frames.push_back(bytes.substr(at, size));
  return frames;
}

double pixel_sd(const std::string& f) {
  double m = 0.0, ss = 0.0;
  for (unsigned char c : f) m += c;
  m /= static_cast<double>(f.size());
  for (unsigned char c : f) ss += (c - m) * (c - m);
  return std::sqrt(ss / static_cast<double>(f.size()));
}

double mean_abs_difference(const std::string& a, const std::string& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d += std::abs(static_cast<int>(static_cast<unsigned char>(a[i])) -
                  static_cast<int>(static_cast<unsigned char>(b[i])));
  return d / static_cast<double>(a.size());
}

TEST(CliDeepVideo, EvalVideosDecodeToEveryStepAndRepeatWithTheSeed) {
  TempDir dir("deep-video");
  for (const std::string task : {"pendulum-swingup", "cartpole-swingup"}) {
    const std::string run = dir.str(task);
    ASSERT_EQ(run_maxinfo(tiny_video_run(task) + run).exit_code, 0) << task;
    const CommandOutput e =
        run_maxinfo("deep eval --run " + run + " --episodes 1 --video --size 64x48");
    ASSERT_EQ(e.exit_code, 0) << e.output;
    EXPECT_THAT(e.output, HasSubstr("H.264 MP4 through"));
    const std::vector<std::string> frames =
        decoded_frames(fs::path(run) / "video" / "episode-0.mp4", 64, 48);
    // 500 agent steps and the state after reset
    ASSERT_EQ(frames.size(), 501u) << task;
    EXPECT_GT(pixel_sd(frames[0]), 5.0) << task << ": a blank first frame";
    EXPECT_GT(pixel_sd(frames[250]), 5.0) << task;
    EXPECT_GT(mean_abs_difference(frames[0], frames[500]), 0.05) << task << ": a still video";
    // the same seed gives the same frames; another seed starts elsewhere
    ASSERT_EQ(run_maxinfo("deep eval --run " + run + " --episodes 1 --video --size 64x48 --out " +
                          dir.str(task + "-again"))
                  .exit_code,
              0);
    EXPECT_EQ(decoded_frames(dir.path() / (task + "-again") / "episode-0.mp4", 64, 48), frames);
    ASSERT_EQ(run_maxinfo("deep eval --run " + run +
                          " --episodes 1 --seed 7 --video --size "
                          "64x48 --out " +
                          dir.str(task + "-seed7"))
                  .exit_code,
              0);
    EXPECT_NE(decoded_frames(dir.path() / (task + "-seed7") / "episode-0.mp4", 64, 48)[0],
              frames[0]);
  }
}

TEST(CliDeepVideo, WithoutFfmpegFramesArePngsAndWithoutEglTheMessageNamesThePackages) {
  TempDir dir("deep-video-fallback");
  const std::string run = dir.str("run");
  ASSERT_EQ(run_maxinfo(tiny_video_run("cartpole-swingup") + run).exit_code, 0);
  const CommandOutput png =
      run_maxinfo_env("MAXINFO_FFMPEG=", "deep eval --run " + run +
                                             " --episodes 1 --video --size 32x24 --camera "
                                             "lookatcart");
  ASSERT_EQ(png.exit_code, 0) << png.output;
  EXPECT_THAT(png.output, HasSubstr("PNG frames: no ffmpeg on PATH"));
  const fs::path frames = fs::path(run) / "video" / "episode-0";
  std::size_t count = 0;
  for (const auto& f : fs::directory_iterator(frames)) {
    ++count;
    EXPECT_EQ(read_file(f.path()).substr(1, 3), "PNG");
  }
  EXPECT_EQ(count, 501u);
  EXPECT_TRUE(fs::exists(frames / "frame-00500.png"));
  // the same folder again needs --force
  const CommandOutput again =
      run_maxinfo_env("MAXINFO_FFMPEG=", "deep eval --run " + run + " --episodes 1 --video");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.output, HasSubstr("episode-0 exists; pass --force"));
  // no libEGL: exit 1, naming what to install, and no video left behind
  const CommandOutput no_gl =
      run_maxinfo_env("MAXINFO_EGL=/nonexistent/libEGL.so.1",
                      "deep eval --run " + run + " --episodes 1 --video --out " + dir.str("none"));
  EXPECT_EQ(no_gl.exit_code, 1);
  EXPECT_THAT(no_gl.output, HasSubstr("cannot render: no /nonexistent/libEGL.so.1"));
  EXPECT_THAT(no_gl.output, HasSubstr("libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri"));
  EXPECT_FALSE(fs::exists(dir.path() / "none" / "episode-0.mp4"));
  // training without video never opens GL
  EXPECT_EQ(run_maxinfo_env("MAXINFO_EGL=/nonexistent/libEGL.so.1",
                            tiny_video_run("cartpole-swingup") + dir.str("plain"))
                .exit_code,
            0);
}

TEST(CliDeepVideo, TrainingRecordsEveryNthEvaluationAndChangesNoResult) {
  TempDir dir("deep-video-train");
  ASSERT_EQ(run_maxinfo(tiny_video_run("pendulum-swingup") + dir.str("plain")).exit_code, 0);
  const CommandOutput v =
      run_maxinfo(tiny_video_run("pendulum-swingup",
                                 "--set eval.video_every=2 --set eval.video_size=32x32 "
                                 "--set eval.video_camera=lookat") +
                  dir.str("video"));
  ASSERT_EQ(v.exit_code, 0) << v.output;
  // evaluations at steps 200, 400, 600: the second is recorded
  std::vector<std::string> videos;
  for (const auto& f : fs::directory_iterator(dir.path() / "video" / "video"))
    videos.push_back(f.path().filename().string());
  EXPECT_EQ(videos, std::vector<std::string>{"step-400.mp4"});
  EXPECT_EQ(decoded_frames(dir.path() / "video" / "video" / "step-400.mp4", 32, 32).size(), 501u);
  for (const char* log : {"eval.csv", "episodes.csv", "train.csv"})
    EXPECT_EQ(read_file(dir.path() / "video" / log), read_file(dir.path() / "plain" / log)) << log;
}

TEST(CliDeepVideo, BadVideoRequestsExitTwoNamingWhatIsWrong) {
  TempDir dir("deep-video-bad");
  const std::string run = dir.str("run");
  ASSERT_EQ(run_maxinfo(tiny_video_run("cartpole-swingup") + run).exit_code, 0);
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"--video --size 85x84", "--size: expected WIDTHxHEIGHT with even numbers"},
           {"--video --camera side",
            "--camera side: the model has no such camera; its cameras: "
            "fixed, lookatcart"},
           {"--camera fixed", "--camera, --size and --out need --video"}}) {
    const CommandOutput r = run_maxinfo("deep eval --run " + run + " --episodes 1 " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.expect)) << c.args;
  }
  // a gym task has no MuJoCo model: refused before the run folder exists
  const CommandOutput gym = run_maxinfo(
      "deep train --quiet --env pendulum --set steps=10 --set eval.video_every=1 --out " +
      dir.str("gym"));
  EXPECT_EQ(gym.exit_code, 2);
  EXPECT_THAT(gym.output, HasSubstr("eval.video_every = 1: task 'pendulum' has no MuJoCo model"));
  EXPECT_FALSE(fs::exists(dir.path() / "gym"));
  const CommandOutput cam = run_maxinfo(tiny_video_run("cartpole-swingup",
                                                       "--set eval.video_every=1 "
                                                       "--set eval.video_camera=nope") +
                                        dir.str("cam"));
  EXPECT_EQ(cam.exit_code, 2);
  EXPECT_THAT(
      cam.output,
      HasSubstr("eval.video_camera = nope: the model has no such camera; its cameras: fixed, "
                "lookatcart"));
}

// `deep compare-model`: our hopper against a copy with other whitespace and no comments is
// identical (exit 0); with one joint damping changed in the 7th digit it differs from the first
// step (exit 1); a classic-control task has no model to compare (exit 2).
TEST(CliDeepCompareModel, IdenticalCopyAgreesAndAChangedDampingDiffers) {
  TempDir dir("deep-compare-model");
  std::string text = read_file(fs::path(MAXINFO_SOURCE_DIR) / "deep" / "assets" / "hopper.xml");
  text = text.substr(text.find("<mujoco"));
  for (std::size_t at = 0; (at = text.find("\n  ", at)) != std::string::npos;)
    text.replace(at, 3, "\n");
  std::ofstream(dir.path() / "copy.xml") << text;
  const std::string changed_damping = "damping=\".0500001\"";
  const std::size_t damping = text.find("damping=\".05\"");
  ASSERT_NE(damping, std::string::npos);
  std::ofstream(dir.path() / "changed.xml")
      << text.replace(damping, std::string("damping=\".05\"").size(), changed_damping);
  const std::string cmd = "deep compare-model --env hopper-hop --episodes 2 --steps 60 --model ";
  const CommandOutput same = run_maxinfo(cmd + dir.str("copy.xml"));
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_THAT(same.output, HasSubstr("episode 1: return"));
  EXPECT_THAT(same.output, HasSubstr("identical: every observation and reward agrees"));
  const CommandOutput other = run_maxinfo(cmd + dir.str("changed.xml"));
  EXPECT_EQ(other.exit_code, 1) << other.output;
  EXPECT_THAT(other.output, HasSubstr("first at step 1"));
  EXPECT_THAT(other.output, HasSubstr("different: max |difference|"));
  const CommandOutput classic =
      run_maxinfo("deep compare-model --env pendulum --model " + dir.str("copy.xml"));
  EXPECT_EQ(classic.exit_code, 2);
  EXPECT_THAT(classic.output, HasSubstr("--env pendulum: a classic-control task has no MJCF"));
}

}  // namespace
}  // namespace maxinfo::testing
