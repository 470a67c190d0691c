// Unit tests of tabular/: the MDP model and its file format, the soft operators and solvers
// against closed forms and golden values, the Dirichlet gain, the environments and the agents.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "maxinfo/core/error.hpp"
#include "maxinfo/tabular/agents.hpp"
#include "maxinfo/tabular/checks.hpp"
#include "maxinfo/tabular/dirichlet.hpp"
#include "maxinfo/tabular/environments.hpp"
#include "maxinfo/tabular/experiment.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::tabular {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A file under a per-process temp folder, removed with the folder at the end of the test.
class TempFiles {
 public:
  TempFiles() : dir_(fs::temp_directory_path() / ("maxinfo-tab-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~TempFiles() { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

 private:
  fs::path dir_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

// The message of the Error (not UsageError) f throws: a program's mistake, exit 1.
std::string program_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return std::string("(a UsageError: ") + e.what() + ")";
  } catch (const Error& e) {
    return e.what();
  }
  return "(no Error)";
}

TEST(Mdp, BuilderMergesDuplicatesAndValidates) {
  MdpBuilder b(2, 1, 0.5);
  b.add_transition(0, 0, 1, 0.25);
  b.add_transition(0, 0, 1, 0.25);
  b.add_transition(0, 0, 0, 0.5);
  b.add_transition(1, 0, 1, 1.0);
  const SparseMdp m = b.build();
  EXPECT_EQ(m.num_transitions(), 3);
  EXPECT_EQ(m.next_state[0], 0);
  EXPECT_DOUBLE_EQ(m.probability[1], 0.5);
}

TEST(Mdp, ValidationErrorsNameTheProblem) {
  EXPECT_THAT(error_of([] { MdpBuilder(2, 1, 1.0); }),
              HasSubstr("'gamma' must lie in [0, 1), got 1"));
  EXPECT_THAT(error_of([] {
                MdpBuilder b(2, 1, 0.9, "f.yaml");
                b.add_transition(0, 0, 1, 0.7);
                b.add_transition(1, 0, 1, 1.0);
                b.build();
              }),
              HasSubstr("f.yaml: transition (s=0, a=0): probabilities sum to 0.7"));
  EXPECT_THAT(error_of([] {
                MdpBuilder b(2, 1, 0.9);
                b.add_transition(0, 0, 1, 1.0);
                b.build();
              }),
              HasSubstr("transition (s=1, a=0) has no successor"));
  EXPECT_THAT(error_of([] { MdpBuilder(2, 1, 0.9).add_transition(0, 0, 5, 1.0); }),
              HasSubstr("next state 5 is outside [0, 1]"));
  EXPECT_THAT(error_of([] { MdpBuilder(2, 1, 0.9).add_transition(0, 0, 1, 1.5); }),
              HasSubstr("probability 1.5 is outside [0, 1]"));
  EXPECT_THAT(error_of([] {
                MdpBuilder b(1, 1, 0.9);
                b.add_transition(0, 0, 0, 1.0);
                b.set_initial(Eigen::VectorXd::Constant(1, 0.5));
                b.build();
              }),
              HasSubstr("'initial' sums to 0.5"));
}

// register_environment and register_agent refuse a taken name, an empty one and an entry
// without a builder or parser as the program's mistake (Error, exit 1, never UsageError), and
// leave the registry as it was; the built-in six are listed first, in their order.
TEST(Registries, ATakenOrEmptyNameOrNoBuilderOrParserIsTheProgramsError) {
  const std::size_t envs_before = list_environments().size();
  const auto noop = [](const EnvParams&, Environment&) {};
  EXPECT_THAT(
      program_error_of([&] {
        register_environment(
            {.info = {.name = "deepsea", .description = "again", .params = {}}, .build = noop});
      }),
      HasSubstr("environment named 'deepsea' is already registered"));
  EXPECT_THAT(program_error_of([&] {
                register_environment(
                    {.info = {.name = "", .description = "none", .params = {}}, .build = noop});
              }),
              HasSubstr("the entry has no name"));
  EXPECT_EQ(
      program_error_of([] {
        register_environment(
            {.info = {.name = "no-build", .description = "none", .params = {}}, .build = nullptr});
      }),
      "registering an environment: 'no-build' has no build");
  EXPECT_EQ(list_environments().size(), envs_before);
  const std::vector<EnvInfo> envs = list_environments();
  ASSERT_GE(envs.size(), 6u);
  const char* builtin[] = {"riverswim", "riverswim-sl", "deepsea", "chain", "garnet", "gridworld"};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(envs[i].name, builtin[i]);
  EXPECT_EQ(environment_registry().names().size(), envs.size());

  const std::size_t agents_before = list_agents().size();
  const auto parse = [](const core::OptionsReader&, const YAML::Node&) { return AgentSpec{}; };
  EXPECT_THAT(program_error_of([&] {
                register_agent({.info = {.name = "psrl", .description = "again"}, .parse = parse});
              }),
              HasSubstr("agent named 'psrl' is already registered"));
  EXPECT_EQ(
      program_error_of([] {
        register_agent({.info = {.name = "no-parse", .description = "none"}, .parse = nullptr});
      }),
      "registering an agent: 'no-parse' has no parse function");
  EXPECT_EQ(list_agents().size(), agents_before);
}

TEST(Mdp, YamlRoundTripAndCsvTriplets) {
  TempFiles t;
  const SparseMdp m = two_state_example();
  const SparseMdp back = load_mdp_file(t.write("small.yaml", mdp_to_yaml(m)));
  EXPECT_EQ(back.next_state, m.next_state);
  EXPECT_EQ(back.probability, m.probability);
  EXPECT_EQ(back.reward, m.reward);
  t.write("p.csv",
          "state,action,next_state,probability\n0,0,0,0.5\n0,0,1,0.5\n1,0,0,0.8\n1,0,1,0.2\n0,1,1,"
          "1\n1,1,0,"
          "0.1\n1,1,1,0.9\n");
  const SparseMdp csv = load_mdp_file(t.write(
      "c.yaml",
      "states: 2\nactions: 2\ngamma: 0.9\nrewards: [[5, 10], [-1, 2]]\ntransitions_csv: p.csv\n"));
  EXPECT_EQ(csv.probability, m.probability);
}

TEST(Mdp, BadFilesGetClearErrors) {
  TempFiles t;
  const std::string head = "states: 2\nactions: 1\ngamma: 0.9\nrewards: [[0], [1]]\n";
  auto err = [&](const std::string& body) {
    const fs::path p = t.write("bad.yaml", body);
    return error_of([&] { load_mdp_file(p); });
  };
  EXPECT_THAT(
      err(head + "transitions: [[0, 0, 1, 1], [1, 0, 1, 0.5]]\n"),
      HasSubstr("transition (s=1, a=0): probabilities sum to 0.5, must sum to 1 within 1e-9"));
  EXPECT_THAT(err(head + "transitions: [[0, 0, 1, 1]]\nextra: 1\n"),
              HasSubstr("unknown key 'extra'"));
  EXPECT_THAT(err(head), HasSubstr("exactly one of 'transitions' and 'transitions_csv'"));
  // Sizes are plain decimal integers: a leading 0 is not octal (states: 0500000001 once read as
  // 83886081 states, under the 1e8 limit, and allocated them; the fuzzer found it).
  EXPECT_THAT(err("states: 0500000001\nactions: 1\ngamma: 0.9\nrewards: []\ntransitions: []\n"),
              HasSubstr("key 'states' must be in [1, 1e8], got 500000001"));
  EXPECT_THAT(err("states: 0x10\nactions: 1\ngamma: 0.9\nrewards: []\ntransitions: []\n"),
              HasSubstr("key 'states' must be an integer, got '0x10'"));
  EXPECT_THAT(err(head + "transitions: [[0, 0, 1.5, 1], [1, 0, 1, 1]]\n"),
              HasSubstr("transitions[0][2] (next_state)' must be an integer index, got 1.5"));
  EXPECT_THAT(err(head + "transitions: [[0, 0, 1, x], [1, 0, 1, 1]]\n"),
              HasSubstr("key 'transitions[0][3]' must be a number, got 'x'"));
  EXPECT_THAT(err("states: 2\nactions: 1\ngamma: 1.2\nrewards: [[0], [1]]\ntransitions: []\n"),
              HasSubstr("'gamma' must lie in [0, 1), got 1.2"));
  EXPECT_THAT(err("states: 2\nactions: 1\ngamma: 0.9\nrewards: [[0]]\ntransitions: []\n"),
              HasSubstr("key 'rewards' must be a list of 2 rows"));
  EXPECT_THAT(err(head + "transitions_csv: missing.csv\n"), HasSubstr("does not exist"));
  EXPECT_THAT(error_of([] { load_mdp_file("/nonexistent/x.yaml"); }), HasSubstr("does not exist"));
  // Reproduced with fuzz/fuzz_mdp: a complex key threw a bare YAML exception, and an index beyond
  // int's range was cast to Index (undefined behaviour) before the range check.
  EXPECT_THAT(err("? [a]\n: 1\n" + head), HasSubstr("a key must be a name, got a list"));
  EXPECT_THAT(err(head + "transitions: [[1e10, 0, 0, 1], [1, 0, 1, 1]]\n"),
              HasSubstr("transitions[0][0] (state)' must be an integer index, got 1e+10"));
  EXPECT_THAT(err(head + "transitions: [[0, 0, -3e9, 1], [1, 0, 1, 1]]\n"),
              HasSubstr("must be an integer index, got -3e+09"));
}

TEST(SoftBellman, LogSumExpIsStableAtTinyAndZeroAlpha) {
  QTable q(1, 3);
  q << 1000.0, 999.0, -1000.0;
  const double v0 = soft_state_value(q, QTable(), {0.0, 0.0})[0];
  EXPECT_EQ(v0, 1000.0);
  const double v_tiny = soft_state_value(q, QTable(), {1e-300, 0.0})[0];
  EXPECT_EQ(v_tiny, 1000.0);
  const double v1 = soft_state_value(q, QTable(), {1.0, 0.0})[0];
  EXPECT_NEAR(v1, 1000.0 + std::log(1.0 + std::exp(-1.0)), 1e-12);
  const double v_big = soft_state_value(q, QTable(), {1e6, 0.0})[0];
  EXPECT_TRUE(std::isfinite(v_big));
  // α log Σ exp(Q/α) = α log|A| + mean Q + var Q / (2α) + O(1/α²) for large α
  const double mean = 999.0 / 3.0, var = (1e6 + 998001.0 + 1e6) / 3.0 - mean * mean;
  EXPECT_NEAR(v_big, 1e6 * std::log(3.0) + mean + var / 2e6, 1e-3);
  const Policy p = soft_improvement(q, QTable(), {0.0, 0.0});
  EXPECT_EQ(p(0, 0), 1.0);
  EXPECT_EQ(p(0, 2), 0.0);
  QTable tie(1, 2);
  tie << 1.0, 1.0;
  EXPECT_EQ(soft_improvement(tie, QTable(), {0.0, 0.0})(0, 1), 0.5);
  // the bonus enters as β I
  QTable bonus(1, 3);
  bonus << 0.0, 3.0, 0.0;
  EXPECT_EQ(soft_state_value(q, bonus, {0.0, 1.0})[0], 1002.0);
}

// Below α ≈ 5.6e-309 the inverse 1/α overflows; 0 · inf at the max (or a tie) was NaN, and value
// iteration then reported "did not reach tolerance". Such an α is the hard max, within α log A.
TEST(SoftBellman, ATemperatureWhoseInverseOverflowsIsTheHardMaxNotNaN) {
  for (int A : {2, 3}) {
    QTable q = QTable::Constant(2, A, 1.5);
    q(1, 0) = 2.0;
    const Eigen::VectorXd v = soft_state_value(q, QTable(), {1e-320, 0.0});
    ASSERT_TRUE(v.allFinite()) << A;
    EXPECT_EQ(v[0], 1.5) << A;
    EXPECT_EQ(v[1], 2.0) << A;
    const Policy p = soft_improvement(q, QTable(), {1e-320, 0.0});
    EXPECT_DOUBLE_EQ(p(0, 0), 1.0 / A);
    EXPECT_EQ(p(1, 0), 1.0);
  }
  EnvParams e;
  e.name = "riverswim";
  const SparseMdp mdp = make_environment(e).mdp;
  const IterationResult tiny = soft_value_iteration(mdp, QTable(), {1e-320, 0.0});
  const IterationResult hard = soft_value_iteration(mdp, QTable(), {0.0, 0.0});
  ASSERT_TRUE(tiny.converged);
  EXPECT_LT((tiny.q - hard.q).cwiseAbs().maxCoeff(), 1e-9);
}

// Inputs whose soft values leave a double's range are refused as overflow before any sweep
// (alpha = 1e308 once returned NaN values with only converged = false).
TEST(SoftBellman, InputsWhoseValuesOverflowADoubleAreRefusedAsOverflow) {
  MdpBuilder b(2, 2, 0.9);
  for (Index s = 0; s < 2; ++s)
    for (Index a = 0; a < 2; ++a) b.add_transition(s, a, (s + a) % 2, 1.0);
  b.set_reward(0, 1, 1.0);
  const SparseMdp mdp = b.build();
  const QTable bonus = QTable::Constant(2, 2, 0.5);
  auto refusal = [&](const SparseMdp& m, const QTable& i, SoftParams p) {
    return error_of([&] { soft_value_iteration(m, i, p); });
  };
  EXPECT_THAT(refusal(mdp, QTable(), {1e308, 0.0}), HasSubstr("the soft values overflow a double"));
  EXPECT_THAT(refusal(mdp, bonus, {0.1, 1e308}), HasSubstr("beta = 1e+308"));
  EXPECT_THAT(refusal(mdp, QTable::Constant(2, 2, 1e308), {0.1, 1.0}), HasSubstr("max I = 1e+308"));
  SparseMdp big = mdp;
  big.reward(0, 0) = 1e308;
  EXPECT_THAT(refusal(big, QTable(), {0.1, 0.0}), HasSubstr("(1e+308 + 0 + "));
  EXPECT_THAT(error_of([&] {
                soft_policy_iteration(big, QTable(), {0.1, 0.0});
              }),
              HasSubstr("overflow"));
  // just inside the bound it runs, and the values are finite
  SparseMdp edge = mdp;
  edge.reward(0, 0) = 1e305;
  const IterationResult r = soft_value_iteration(edge, QTable(), {0.1, 0.0});
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_TRUE(soft_value_overflow(edge, 0.0, {0.1, 0.0}).empty());
}

// The two-action fast path (one exp and one log per state) and the general path both match a
// direct long-double α log Σ exp(x/α), with and without the bonus, and reusing one scratch.
TEST(SoftBellman, StateValueMatchesDirectLogSumExpForEveryActionCount) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  SoftValueScratch scratch;
  Eigen::VectorXd v;
  for (const Eigen::Index A : {1, 2, 3, 5}) {
    QTable q(7, A), bonus(7, A);
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      q.data()[k] = u(gen);
      bonus.data()[k] = std::abs(u(gen));
    }
    for (const SoftParams p :
         {SoftParams{0.3, 0.0}, SoftParams{0.3, 0.7}, SoftParams{2.0, 1.5}, SoftParams{0.0, 0.7}}) {
      soft_state_value_into(q, bonus, p, v, scratch);
      for (Eigen::Index s = 0; s < q.rows(); ++s) {
        long double top = -1e300L, sum = 0.0L;
        for (Eigen::Index a = 0; a < A; ++a)
          top = std::max<long double>(top, q(s, a) + p.beta * bonus(s, a));
        for (Eigen::Index a = 0; a < A; ++a)
          sum += p.alpha == 0.0 ? 0.0L : std::exp((q(s, a) + p.beta * bonus(s, a) - top) / p.alpha);
        const long double direct = p.alpha == 0.0 ? top : top + p.alpha * std::log(sum);
        EXPECT_NEAR(v[s], static_cast<double>(direct), 1e-13) << "A=" << A << " s=" << s;
      }
      EXPECT_EQ(v, soft_state_value(q, bonus, p));
    }
  }
}

// The backup's one-successor fast path (DeepSea) equals the sum written out per transition.
TEST(SoftBellman, BackupMatchesTheSumOverSuccessors) {
  for (const char* name : {"deepsea", "garnet", "riverswim"}) {
    EnvParams p;
    p.name = name;
    const Environment e = make_environment(p);
    const SparseMdp& m = e.mdp;
    Eigen::VectorXd v(m.num_states);
    for (Index s = 0; s < m.num_states; ++s) v[s] = std::sin(1.0 + s);
    const QTable b = bellman_backup(m, v);
    for (Index s = 0; s < m.num_states; ++s)
      for (Index a = 0; a < m.num_actions; ++a) {
        double acc = 0.0;
        for (auto j = m.row_start[m.row(s, a)]; j < m.row_start[m.row(s, a) + 1]; ++j)
          acc += m.probability[j] * v[m.next_state[j]];
        EXPECT_DOUBLE_EQ(b(s, a), m.reward(s, a) + m.gamma * acc) << name;
      }
  }
}

TEST(SoftBellman, PolicyValueOfTheSoftPolicyEqualsTheSoftValue) {
  // V^π for π ∝ exp(Q/α) equals α log Σ exp(Q/α): the identity behind soft optimality
  QTable q(2, 3);
  q << 0.3, -1.2, 2.0, 5.0, 5.0, 4.0;
  QTable bonus(2, 3);
  bonus << 0.1, 0.5, 0.0, 0.2, 0.0, 1.0;
  const SoftParams p{0.7, 0.4};
  const Eigen::VectorXd v = soft_state_value(q, bonus, p);
  const Eigen::VectorXd vp = policy_state_value(q, soft_improvement(q, bonus, p), bonus, p);
  EXPECT_NEAR((v - vp).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

// Golden values: pymdptoolbox's small() MDP (docs/theory.md §4.6), measured independently.
TEST(Golden, TwoStateHardAndSoftValues) {
  const SparseMdp m = two_state_example(0.9);
  const auto hard = soft_value_iteration(m, QTable(), {0.0, 0.0});
  const Eigen::VectorXd v = soft_state_value(hard.q, QTable(), {0.0, 0.0});
  EXPECT_NEAR(v[0], 42.44186, 1e-5);
  EXPECT_NEAR(v[1], 36.04651, 1e-5);
  const auto soft = soft_value_iteration(m, QTable(), {1.0, 0.0});
  const Eigen::VectorXd vs = soft_state_value(soft.q, QTable(), {1.0, 0.0});
  EXPECT_NEAR(vs[0], 44.665746, 1e-6);
  EXPECT_NEAR(vs[1], 38.398469, 1e-6);
  const Policy pi = soft_improvement(soft.q, QTable(), {1.0, 0.0});
  EXPECT_NEAR(pi(0, 0), 0.101586, 1e-6);
  EXPECT_NEAR(pi(0, 1), 0.898414, 1e-6);
  EXPECT_NEAR(pi(1, 0), 0.720790, 1e-6);
  EXPECT_NEAR(pi(1, 1), 0.279210, 1e-6);
  const auto cold = soft_value_iteration(m, QTable(), {0.1, 0.0});
  const Eigen::VectorXd vc = soft_state_value(cold.q, QTable(), {0.1, 0.0});
  EXPECT_NEAR(vc[0], 42.441878, 1e-6);
  EXPECT_NEAR(vc[1], 36.046531, 1e-6);
  // soft policy iteration reaches the same soft values
  const auto pir = soft_policy_iteration(m, QTable(), {1.0, 0.0});
  EXPECT_NEAR(soft_state_value(pir.q, QTable(), {1.0, 0.0})[0], 44.665746, 1e-6);
}

TEST(Golden, RiverSwimOsbandOptimalValues) {
  const std::vector<std::pair<double, std::vector<double>>> golden = {
      {0.9, {1.3045, 1.546, 2.0714, 2.804, 3.7988, 5.1469}},
      {0.95, {4.669, 5.079, 5.901, 6.906, 8.088, 9.473}},
      {0.99, {37.855, 38.492, 39.694, 41.011, 42.383, 43.802}}};
  for (const auto& [gamma, values] : golden) {
    EnvParams p;
    p.name = "riverswim";
    p.gamma = gamma;
    const Environment env = make_environment(p);
    const auto vi = soft_value_iteration(env.mdp, QTable(), {0.0, 0.0});
    const Eigen::VectorXd v = soft_state_value(vi.q, QTable(), {0.0, 0.0});
    for (Index s = 0; s < 6; ++s)
      EXPECT_NEAR(v[s], values[s], 1e-3) << "gamma " << gamma << " s" << s;
    const Policy pi = soft_improvement(vi.q, QTable(), {0.0, 0.0});
    for (Index s = 0; s < 6; ++s) EXPECT_EQ(pi(s, 1), 1.0) << "always right, s" << s;
    // the exact evaluation of the optimal policy gives the same values
    const QTable qe = soft_policy_evaluation_exact(env.mdp, pi, QTable(), {0.0, 0.0});
    EXPECT_NEAR(qe(0, 1), v[0], 1e-9);
  }
}

TEST(Dirichlet, DigammaKnownValues) {
  constexpr double euler = 0.57721566490153286;
  EXPECT_NEAR(digamma(1.0), -euler, 1e-13);
  EXPECT_NEAR(digamma(0.5), -euler - 2.0 * std::numbers::ln2, 1e-13);
  EXPECT_NEAR(digamma(10.0), -euler + 7129.0 / 2520.0, 1e-13);  // ψ(n) = −γ + H_{n−1}
  EXPECT_NEAR(digamma(1e-3), -1000.0 - euler + 1.6449340668e-3 - 1.2020569e-6 + 1.0823232e-9,
              1e-11);  // Laurent series
}

TEST(Dirichlet, InformationGainClosedForms) {
  // Beta(1, 1): H(1/2) − [ψ(3) − ψ(2)] = log 2 − 1/2
  const std::vector<double> uniform{1.0, 1.0};
  EXPECT_NEAR(dirichlet_information_gain(uniform), std::numbers::ln2 - 0.5, 1e-13);
  // Beta(a, b) against the definition H(E θ) − E[H(θ)] by numerical integration
  const double a = 2.5, b = 0.7;
  const int n = 200000;
  double expected_entropy = 0.0, norm = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) / n;
    const double w = std::pow(x, a - 1) * std::pow(1 - x, b - 1);
    expected_entropy += w * (-x * std::log(x) - (1 - x) * std::log(1 - x));
    norm += w;
  }
  const double m = a / (a + b);
  const double by_definition =
      -m * std::log(m) - (1 - m) * std::log(1 - m) - expected_entropy / norm;
  const std::vector<double> ab{a, b};
  EXPECT_NEAR(dirichlet_information_gain(ab), by_definition, 2e-4);
  // the sparse form equals the dense one; the gain decreases with counts and tends to 0
  const std::vector<double> dense{0.1 + 3.0, 0.1, 0.1 + 1.0, 0.1, 0.1};
  const std::vector<double> counts{3.0, 1.0};
  EXPECT_NEAR(dirichlet_information_gain_sparse(counts, 0.1, 5), dirichlet_information_gain(dense),
              1e-13);
  double prev = dirichlet_information_gain_sparse({}, 0.1, 5);
  for (double c : {1.0, 10.0, 100.0, 1e4}) {
    const std::vector<double> cs{c, c};
    const double g = dirichlet_information_gain_sparse(cs, 0.1, 5);
    EXPECT_LT(g, prev);
    prev = g;
  }
  EXPECT_LT(prev, 1e-3);
  EXPECT_NEAR(gaussian_reward_information_gain(1.0, 0.0), 0.5 * std::log(2.0), 1e-15);
}

TEST(Environments, TooLargeStateSpacesAreRefusedBeforeAllocating) {
  // garnet S = 10^8, A = 4, branching 3: 4e8 rows x 80 B + 1.2e9 transitions x 24 B
  EXPECT_NEAR(estimated_run_bytes(1e8, 4, 1.2e9), 4e8 * 80 + 1.2e9 * 24, 1.0);
  EnvParams p;
  p.name = "garnet";
  p.size = 100'000'000;
  try {
    make_environment(p);
    FAIL() << "garnet with 10^8 states was accepted";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("config key 'env.size': garnet with 100000000 states and 4 "
                                    "actions would need about 56.6 GiB of memory; the limit is 8 "
                                    "GiB"));
  }
  // the largest sizes that fit still build (checked without building them: the estimate only)
  EXPECT_LT(estimated_run_bytes(1e6 * 1.0, 2, 6e6), kMaxRunBytes);  // riverswim at its maximum
  p.size = 200;
  EXPECT_EQ(make_environment(p).mdp.num_states, 200);
}

TEST(Environments, DeepSeaMatchesBsuite) {
  EnvParams p;
  p.name = "deepsea";
  p.size = 10;
  const Environment e = make_environment(p);
  EXPECT_EQ(e.mdp.num_states, 56);
  EXPECT_EQ(e.horizon, 10);
  EXPECT_NEAR(e.optimal_return, 0.99, 1e-12);  // 1 − 0.01 (N right moves at 0.01/N each)
  // the mapping is a fair coin per cell and fixed by its seed
  const auto m1 = deepsea_action_mapping(50, 42), m2 = deepsea_action_mapping(50, 42);
  EXPECT_EQ(m1, m2);
  double ones = 0;
  for (auto x : m1) ones += x;
  EXPECT_NEAR(ones / m1.size(), 0.5, 0.04);
  EXPECT_NE(deepsea_action_mapping(50, 43), m1);
  // right in (r, c) is the mapped action: reward −0.01/N, column + 1
  const Index s00 = deepsea_state(10, 0, 0);
  const Index right = m1.empty() ? 0 : deepsea_action_mapping(10, 42)[0];
  EXPECT_NEAR(e.mdp.reward(s00, right), -0.001, 1e-15);
  EXPECT_EQ(e.mdp.next_state[static_cast<std::size_t>(e.mdp.row_start[e.mdp.row(s00, right)])],
            deepsea_state(10, 1, 1));
  EXPECT_EQ(e.bad_action[static_cast<std::size_t>(e.mdp.row(s00, 1 - right))], 1);
  // the uniformly random policy reaches the treasure w.p. 2^-N: the expected return is tiny
  const Policy uniform = Policy::Constant(56, 2, 0.5);
  const QTable q =
      soft_policy_evaluation_exact(with_gamma(e.mdp, 0.999999), uniform, QTable(), {0.0, 0.0});
  EXPECT_LT(0.5 * (q(0, 0) + q(0, 1)), 0.0);
  p.randomize_actions = false;
  EXPECT_NEAR(make_environment(p).mdp.reward(s00, 1), -0.001, 1e-15);
}

// Golden bits from numpy 1.24.2 (Debian bookworm):
// numpy.random.RandomState(seed).binomial(1, 0.5, [N, N]).flatten(), printed as digits.
TEST(Environments, DeepSeaMappingMatchesNumpyBits) {
  const auto bits = [](std::int64_t n, std::uint64_t seed) {
    std::string out;
    for (auto x : deepsea_action_mapping(n, seed)) out += static_cast<char>('0' + x);
    return out;
  };
  EXPECT_EQ(
      bits(10, 42),
      "0111000111011000010010000101101001110010000101011011111100000010010101100111100011000011"
      "100111101000");
  EXPECT_EQ(bits(5, 0), "1111010110111100011111010");
  EXPECT_EQ(bits(20, 7).substr(0, 64),
            "0101111000110001001011011011100000011010001001010100110001111100");
}

TEST(Environments, AllBuildAndBadParametersAreNamed) {
  for (const EnvInfo& info : list_environments()) {
    EnvParams p;
    p.name = info.name;
    const Environment e = make_environment(p);
    EXPECT_GT(e.optimal_return, 0.0) << info.name;
    EXPECT_EQ(e.terminal.size(), static_cast<std::size_t>(e.mdp.num_states));
  }
  EnvParams p;
  p.name = "nope";
  // the registry's one wording for an unknown name, with the closest name when one is near
  EXPECT_EQ(error_of([&] { make_environment(p); }),
            "config key 'env.name': unknown environment 'nope'; known: riverswim, riverswim-sl, "
            "deepsea, chain, garnet, gridworld");
  p.name = "deepse";
  EXPECT_THAT(error_of([&] { make_environment(p); }),
              HasSubstr("config key 'env.name': unknown environment 'deepse'; did you mean "
                        "'deepsea'? known: riverswim, "));
  p.name = "garnet";
  p.size = 5;
  p.branching = 6;
  EXPECT_THAT(
      error_of([&] { make_environment(p); }),
      HasSubstr(
          "config key 'env.branching': expected 1 <= branching <= size (5) for garnet, got '6'"));
  p.name = "chain";
  p.fail_prob = 2.0;
  EXPECT_THAT(error_of([&] { make_environment(p); }), HasSubstr("env.fail_prob"));
}

TEST(Environments, GarnetHasTheRequestedShapeAndIsSeeded) {
  EnvParams p;
  p.name = "garnet";
  p.size = 100;
  p.actions = 5;
  p.branching = 7;
  const Environment a = make_environment(p), b = make_environment(p);
  EXPECT_EQ(a.mdp.num_transitions(), 100 * 5 * 7);
  EXPECT_EQ(a.mdp.probability, b.mdp.probability);
  p.seed = 1;
  EXPECT_NE(make_environment(p).mdp.probability, a.mdp.probability);
}

TEST(Solvers, IterativeAndExactEvaluationAgreeAndVIStopsWithinTolerance) {
  EnvParams p;
  p.name = "garnet";
  p.gamma = 0.9;
  const Environment e = make_environment(p);
  const SoftParams sp{0.3, 0.0};
  const Policy uniform = Policy::Constant(e.mdp.num_states, e.mdp.num_actions, 0.25);
  const QTable exact = soft_policy_evaluation_exact(e.mdp, uniform, QTable(), sp);
  const auto iter = soft_policy_evaluation_iterative(e.mdp, uniform, QTable(), sp);
  EXPECT_LT(sup_distance(exact, iter.q), 1e-9);
  IterationOptions o;
  o.tolerance = 1e-6;
  const auto vi = soft_value_iteration(e.mdp, QTable(), sp, o);
  const auto pi = soft_policy_iteration(e.mdp, QTable(), sp);
  EXPECT_TRUE(vi.converged);
  EXPECT_LE(sup_distance(vi.q, pi.q), 1e-6);   // the stopping rule's promise
  EXPECT_GT(sup_distance(vi.q, pi.q), 1e-12);  // and it did stop early, not at the fixed point
}

TEST(Experiment, SolvedCriterionIsBsuites) {
  std::vector<std::uint8_t> bad(100, 1);
  EXPECT_EQ(first_solved_episode(bad), 0);
  // after 20 bad episodes, good ones: the running bad fraction drops below 0.9 at episode 23
  std::vector<std::uint8_t> b(20, 1);
  b.resize(40, 0);
  EXPECT_EQ(first_solved_episode(b), 23);  // 20/23 = 0.87 < 0.9, 20/22 = 0.909
  EXPECT_TRUE(deepsea_solved(b, 4));       // 23 < 2^4 + 100
  std::vector<std::uint8_t> late(200, 1);
  late.resize(2000, 0);
  EXPECT_FALSE(deepsea_solved(late, 6));  // first below 0.9 at 223 > 2^6 + 100 = 164
}

// run_experiment's cell (replicate r, agent index i) is run_episodes on a fresh agent with the
// documented streams: derive_seed(seed, {r, i, noise = 2}) for the env and {r, i, policy = 3}
// for the agent (`maxinfo tabular run` and Python's run_agent share them through run_cell).
// Written out here, not through cell_streams, so that a changed recipe fails.
TEST(Experiment, RunExperimentCellsUseTheDocumentedStreams) {
  EnvParams p;
  p.name = "riverswim";  // stochastic dynamics: another stream gives other returns
  const Environment env = make_environment(p);
  const YAML::Node defaults = agent_defaults();
  // q-learning twice: the agent index alone must give the two their own streams
  const std::vector<std::string> names = {"maxinfo-soft", "q-learning", "ucbvi", "q-learning"};
  std::vector<AgentSpec> specs;
  for (const std::string& n : names) specs.push_back(parse_agent(n, defaults[n]));
  ExperimentOptions o;
  o.episodes = 12;
  o.replicates = 3;
  o.seed = 9;
  o.threads = 2;
  std::atomic<int> cells{0};
  o.cell_done = [&cells] { ++cells; };
  const std::vector<std::vector<EpisodeLog>> logs = run_experiment(env, specs, o);
  EXPECT_EQ(cells.load(), 12);
  ASSERT_EQ(logs.size(), specs.size());
  const AgentContext c{env.mdp.num_states, env.mdp.num_actions, env.horizon, 12, env.mdp.gamma};
  for (std::uint64_t i = 0; i < specs.size(); ++i) {
    ASSERT_EQ(logs[i].size(), 3u);
    for (std::uint64_t r = 0; r < 3; ++r) {
      auto agent = specs[i].make(c);
      core::Rng er = core::make_rng(9, {r, i, 2}), ar = core::make_rng(9, {r, i, 3});
      const EpisodeLog want = run_episodes(env, *agent, 12, er, ar);
      const EpisodeLog& got = logs[i][r];
      const std::string cell = names[i] + " replicate " + std::to_string(r);
      EXPECT_EQ(got.returns, want.returns) << cell;
      EXPECT_EQ(got.regrets, want.regrets) << cell;
      EXPECT_EQ(got.bad, want.bad) << cell;
      EXPECT_EQ(got.states_visited, want.states_visited) << cell;
      EXPECT_EQ(got.information_weight, want.information_weight) << cell;
      EXPECT_EQ(run_cell(env, specs[i], 12, 9, r, i).returns, want.returns) << cell;
    }
  }
  // the streams differ per cell (q-learning at indices 1 and 3; replicates 0 and 1) ...
  EXPECT_NE(logs[1][0].returns, logs[3][0].returns);
  EXPECT_NE(logs[1][0].returns, logs[1][1].returns);
  // ... and the logs do not depend on the thread count
  o.threads = 1;
  const std::vector<std::vector<EpisodeLog>> serial = run_experiment(env, specs, o);
  for (std::size_t i = 0; i < specs.size(); ++i)
    for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(serial[i][r].returns, logs[i][r].returns);
  o.replicates = 0;
  EXPECT_EQ(error_of([&] { run_experiment(env, specs, o); }),
            "config key 'replicates': expected a positive integer, got '0'");
}

TEST(Agents, SameSeedSameRunAndBadParamsAreNamed) {
  EnvParams p;
  p.name = "riverswim";
  const Environment env = make_environment(p);
  const AgentContext c{env.mdp.num_states, env.mdp.num_actions, env.horizon, 30, 0.95};
  const YAML::Node defaults = agent_defaults();
  for (const AgentInfo& info : list_agents()) {
    auto run = [&] {
      auto agent = make_agent(info.name, defaults[info.name], c);
      core::Rng er = core::make_rng(7, {1}), ar = core::make_rng(7, {2});
      return run_episodes(env, *agent, 30, er, ar);
    };
    const EpisodeLog a = run(), b = run();
    EXPECT_EQ(a.returns, b.returns) << info.name;
    ASSERT_EQ(a.returns.size(), 30u);
    for (std::size_t i = 0; i < a.returns.size(); ++i)
      EXPECT_NEAR(a.regrets[i], env.optimal_return - a.returns[i], 1e-12);
    EXPECT_GE(a.states_visited.back(), 1);
  }
  YAML::Node bad = YAML::Clone(defaults["q-learning"]);
  bad["learning_rate"] = 0;
  EXPECT_THAT(
      error_of([&] { make_agent("q-learning", bad, c); }),
      HasSubstr(
          "config key 'agent.q-learning.learning_rate': expected 0 < learning_rate <= 1, got '0'"));
  // Typed options and the parsed map build the same agent (equal returns on one seed), and the
  // options reach it: the defaults give other returns.
  {
    QLearningOptions o;
    o.epsilon = core::constant_schedule(0.5);
    o.learning_rate = 0.5;
    YAML::Node params = YAML::Clone(defaults["q-learning"]);
    params["epsilon"] = 0.5;
    params["learning_rate"] = 0.5;
    const AgentSpec spec = parse_agent("q-learning", params);
    auto run = [&](Agent& agent) {
      core::Rng er(5), ar(6);
      return run_episodes(env, agent, 30, er, ar).returns;
    };
    auto typed = make_agent(o, c);
    auto parsed = spec.make(c);
    auto plain = parse_agent("q-learning", defaults["q-learning"]).make(c);
    const std::vector<double> r = run(*typed);
    EXPECT_EQ(r, run(*parsed));
    EXPECT_NE(r, run(*plain));
    EXPECT_EQ(spec.resolved["epsilon"]["type"].as<std::string>(), "constant");
    EXPECT_DOUBLE_EQ(spec.resolved["epsilon"]["value"].as<double>(), 0.5);
  }
  bad = YAML::Clone(defaults["maxinfo-soft"]);
  bad["beta"] = YAML::Load("{type: wobble}");
  EXPECT_THAT(error_of([&] { make_agent("maxinfo-soft", bad, c); }),
              HasSubstr("agent.maxinfo-soft.beta"));
  EXPECT_EQ(error_of([&] { make_agent("sarsa", defaults["psrl"], c); }),
            "config key 'agents': unknown agent 'sarsa'; known: q-learning, soft-q, maxinfo-soft, "
            "eps-maxinfo, psrl, ucbvi");
  EXPECT_THAT(error_of([&] { parse_agent("maxinfo_soft", defaults["maxinfo-soft"]); }),
              HasSubstr("config key 'agents': unknown agent 'maxinfo_soft'; did you mean "
                        "'maxinfo-soft'? known: q-learning, "));
}

// Integer options are read as integers: 2.5 or 1e3 is refused with the key, never truncated
// (hold 2.5 once ran as 2 while the config recorded 2.5).
TEST(Agents, IntegerOptionsRefuseFractionsRatherThanTruncating) {
  const YAML::Node defaults = agent_defaults();
  struct Case {
    const char* agent;
    const char* key;
    const char* value;
    const char* message;
  };
  for (const Case& c :
       {Case{"eps-maxinfo", "hold", "2.5",
             "config key 'agent.eps-maxinfo.hold': expected an integer in [1, 1000000000000], "
             "got '2.5'"},
        Case{"eps-maxinfo", "hold", "1e3", "expected an integer in [1, 1000000000000]"},
        Case{"eps-maxinfo", "hold", "0", "expected an integer in [1, 1000000000000]"},
        Case{"psrl", "plan_max_sweeps", "10.5",
             "config key 'agent.psrl.plan_max_sweeps': expected an integer in [1, 1000000000], "
             "got '10.5'"},
        Case{"maxinfo-soft", "plan_max_sweeps", "2e3", "expected an integer in [1, 1000000000]"}}) {
    YAML::Node params = YAML::Clone(defaults[c.agent]);
    params[c.key] = YAML::Load(c.value);
    const std::string e = error_of([&] { parse_agent(c.agent, params); });
    EXPECT_THAT(e, HasSubstr(c.message)) << c.agent << "." << c.key << " = " << c.value;
  }
  YAML::Node ok = YAML::Clone(defaults["eps-maxinfo"]);
  ok["hold"] = YAML::Load("3");
  ok["plan_max_sweeps"] = YAML::Load("20");
  EXPECT_NO_THROW(parse_agent("eps-maxinfo", ok));
}

// A β schedule whose bonus term overflows the planned values is refused by its key as the first
// episode plans (it once planned NaN values and acted on them).
TEST(Agents, AnInformationWeightThatOverflowsThePlanIsRefusedByItsKey) {
  EnvParams p;
  p.name = "riverswim";
  const Environment env = make_environment(p);
  const AgentContext c{env.mdp.num_states, env.mdp.num_actions, env.horizon, 5, 0.95};
  YAML::Node params = YAML::Clone(agent_defaults()["maxinfo-soft"]);
  params["beta"] = 1e308;
  auto agent = make_agent("maxinfo-soft", params, c);
  core::Rng er(1), ar(2);
  EXPECT_THAT(error_of([&] { run_episodes(env, *agent, 5, er, ar); }),
              HasSubstr("config key 'agent.maxinfo-soft.beta': the schedule reaches 1e+308 at "
                        "episode 1"));
  params["beta"] = 1e3;  // large, but the values stay finite
  auto fine = make_agent("maxinfo-soft", params, c);
  EXPECT_NO_THROW(run_episodes(env, *fine, 5, er, ar));
}

// maxinfo-soft's auto-tuned β (MaxInfoSAC's dual rule on log β, fed with the information gain the
// current and the Polyak-averaged policy collect on the visited states):
// - with polyak = 1 the two policies coincide, the gradient is zero and β stays at beta_initial;
// - with a lagging target, last episode's policy has just used up the gain of the actions it
//   favoured (its own visits shrank their I), so it collects less than the target and β rises;
//   a flipped sign would make it fall;
// - the steps shrink as the bonus vanishes.
TEST(Agents, MaxInfoSoftAutoBetaFollowsTheDualRule) {
  EnvParams p;
  p.name = "deepsea";
  p.size = 8;
  const Environment env = make_environment(p);
  const std::int64_t episodes = 80;
  const AgentContext c{env.mdp.num_states, env.mdp.num_actions, env.horizon, episodes, 0.99};
  auto betas = [&](double polyak) {
    YAML::Node cfg = YAML::Clone(agent_defaults()["maxinfo-soft"]);
    cfg["beta_auto"] = true;
    cfg["beta_initial"] = 2.0;
    cfg["beta_learning_rate"] = 0.05;
    cfg["polyak"] = polyak;
    auto agent = make_agent("maxinfo-soft", cfg, c);
    core::Rng er = core::make_rng(3, {1}), ar = core::make_rng(3, {2});
    return run_episodes(env, *agent, episodes, er, ar).information_weight;
  };
  const std::vector<double> fixed = betas(1.0);
  ASSERT_EQ(fixed.size(), static_cast<std::size_t>(episodes));
  for (double b : fixed) EXPECT_EQ(b, 2.0);
  const std::vector<double> tuned = betas(0.05);
  EXPECT_EQ(tuned.front(), 2.0);  // no visited states before the first episode: no update
  for (double b : tuned) EXPECT_TRUE(std::isfinite(b) && b > 0.0);
  EXPECT_GT(tuned.back(), 4.0);
  double early = 0.0, late = 0.0;
  for (std::size_t k = 3; k < 13; ++k) early += std::abs(std::log(tuned[k] / tuned[k - 1]));
  for (std::size_t k = tuned.size() - 10; k < tuned.size(); ++k)
    late += std::abs(std::log(tuned[k] / tuned[k - 1]));
  EXPECT_LT(late, 0.5 * early);
  EXPECT_EQ(tuned, betas(0.05));
}

TEST(Agents, GammaSamplerMoments) {
  core::Rng rng = core::make_rng(3, {1});
  for (double shape : {0.1, 1.0, 7.5}) {
    double s = 0, s2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double x = core::standard_gamma(rng, shape);
      s += x;
      s2 += x * x;
    }
    const double mean = s / n, var = s2 / n - mean * mean;
    EXPECT_NEAR(mean, shape, 0.02 * std::max(1.0, shape)) << shape;
    EXPECT_NEAR(var, shape, 0.05 * std::max(1.0, shape)) << shape;
  }
}

}  // namespace
}  // namespace maxinfo::tabular
