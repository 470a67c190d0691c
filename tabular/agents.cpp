#include "maxinfo/tabular/agents.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "maxinfo/core/argmax.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/core/temperature.hpp"
#include "maxinfo/tabular/dirichlet.hpp"
#include "maxinfo/tabular/soft_bellman.hpp"

namespace maxinfo::tabular {
namespace {

// Default schedules of the null (~) parameters, as YAML.
constexpr const char* kQLearningEpsilon = "{type: constant, value: 0.1}";
constexpr const char* kSoftQAlpha = "{type: constant, value: 0.05}";
constexpr const char* kMaxInfoBeta = "{type: constant, value: 1}";
constexpr const char* kEpsMaxInfoEpsilon = "{type: linear, start: 1, end: 0.1, fraction: 0.75}";

// The greedy action of a Q row, ties at random (a fresh table must not always pick action 0).
Index random_argmax(const double* q, Index A, core::Rng& rng) {
  return static_cast<Index>(core::argmax_random_tie(q, static_cast<std::size_t>(A), rng));
}

Index sample_row(const double* p, Index A, core::Rng& rng) {
  double u = core::uniform01(rng);
  for (Index a = 0; a + 1 < A; ++a) {
    u -= p[a];
    if (u < 0.0) return a;
  }
  return A - 1;
}

// ---------- model-free agents ----------

class QLearning final : public Agent {
 public:
  QLearning(const QLearningOptions& o, const AgentContext& c)
      : c_(c),
        epsilon_(o.epsilon),
        lr_(o.learning_rate),
        q_(QTable::Constant(c.num_states, c.num_actions, o.initial_q)) {}
  void begin_episode(std::int64_t episode, core::Rng&) override {
    eps_ = epsilon_->value(episode, c_.episodes);
  }
  Index act(Index s, core::Rng& rng) override {
    if (core::uniform01(rng) < eps_)
      return static_cast<Index>(core::uniform_index(rng, static_cast<std::size_t>(c_.num_actions)));
    return random_argmax(q_.row(s).data(), c_.num_actions, rng);
  }
  void observe(Index s, Index a, double r, Index next, bool terminal) override {
    const double target = r + (terminal ? 0.0 : c_.gamma * q_.row(next).maxCoeff());
    q_(s, a) += lr_ * (target - q_(s, a));
  }

 private:
  AgentContext c_;
  std::shared_ptr<const core::Schedule> epsilon_;
  double lr_, eps_ = 0.0;
  QTable q_;
};

class SoftQLearning final : public Agent {
 public:
  SoftQLearning(const SoftQOptions& o, const AgentContext& c)
      : c_(c),
        alpha_(o.alpha),
        lr_(o.learning_rate),
        q_(QTable::Zero(c.num_states, c.num_actions)) {}
  void begin_episode(std::int64_t episode, core::Rng&) override {
    alpha_now_ = alpha_->value(episode, c_.episodes);
    if (!(alpha_now_ > 0.0))
      fail("soft-q: the alpha schedule reached " + core::format_double(alpha_now_) +
           "; it must stay > 0");
  }
  Index act(Index s, core::Rng& rng) override {
    const Policy p = soft_improvement(q_.row(s), QTable(), {alpha_now_, 0.0});
    return sample_row(p.data(), c_.num_actions, rng);
  }
  void observe(Index s, Index a, double r, Index next, bool terminal) override {
    const double v =
        terminal ? 0.0 : soft_state_value(q_.row(next), QTable(), {alpha_now_, 0.0})[0];
    q_(s, a) += lr_ * (r + c_.gamma * v - q_(s, a));
  }

 private:
  AgentContext c_;
  std::shared_ptr<const core::Schedule> alpha_;
  double lr_, alpha_now_ = 1.0;
  QTable q_;
};

// ---------- the Bayesian model shared by the model-based agents ----------

// Transition weights in "lumped" form: explicit successors with weights, plus `rest` weight spread
// uniformly over the states not listed, so a Dirichlet over all S states costs O(observed).
struct LumpedModel {
  std::vector<std::vector<std::pair<Index, double>>> rows;  // per (s, a)
  std::vector<double> rest;                                 // per (s, a)
};

class Posterior {
 public:
  Posterior(const ModelOptions& o, const AgentContext& c)
      : c_(c), prior_(o.prior), kappa_(o.reward_kappa), noise_(o.reward_noise) {
    const std::size_t n = static_cast<std::size_t>(c.num_states) * c.num_actions;
    counts_.resize(n);
    visits_.assign(n, 0.0);
    reward_sum_.assign(n, 0.0);
    terminal_.assign(static_cast<std::size_t>(c.num_states), 0);
    gain_ = QTable(c.num_states, c.num_actions);
    const double fresh = fresh_gain();
    gain_.setConstant(fresh);
  }

  void observe(Index s, Index a, double r, Index next, bool terminal) {
    const std::size_t k = idx(s, a);
    auto& row = counts_[k];
    auto it = std::find_if(row.begin(), row.end(), [&](const auto& e) { return e.first == next; });
    if (it == row.end())
      row.emplace_back(next, 1.0);
    else
      it->second += 1.0;
    visits_[k] += 1.0;
    reward_sum_[k] += r;
    if (terminal) terminal_[static_cast<std::size_t>(next)] = 1;
    std::vector<double> n;
    n.reserve(row.size());
    for (const auto& e : row) n.push_back(e.second);
    gain_(s, a) = dirichlet_information_gain_sparse(n, prior_, c_.num_states) +
                  gaussian_reward_information_gain(kappa_, visits_[k]);
  }

  // the §1 gain of one more transition plus one more reward at (s, a)
  const QTable& information_gain() const { return gain_; }
  double visits(Index s, Index a) const { return visits_[idx(s, a)]; }

  QTable reward_mean() const {
    QTable r(c_.num_states, c_.num_actions);
    for (std::size_t k = 0; k < visits_.size(); ++k)
      r.data()[k] = reward_sum_[k] / (kappa_ + visits_[k]);
    return r;
  }
  QTable reward_sample(core::Rng& rng) const {
    QTable r = reward_mean();
    for (std::size_t k = 0; k < visits_.size(); ++k)
      r.data()[k] += noise_ / std::sqrt(kappa_ + visits_[k]) * core::standard_normal(rng);
    return r;
  }
  LumpedModel mean_model() const {
    LumpedModel m;
    m.rows.resize(counts_.size());
    m.rest.resize(counts_.size());
    for (std::size_t k = 0; k < counts_.size(); ++k) {
      for (const auto& [t, n] : counts_[k]) m.rows[k].emplace_back(t, n + prior_);
      m.rest[k] =
          prior_ * static_cast<double>(c_.num_states - static_cast<Index>(counts_[k].size()));
    }
    return m;
  }
  // A posterior draw: Gamma weights for the observed successors and for the lumped rest, whose
  // mass is then spread evenly (the within-rest split is its mean: an approximation, documented).
  LumpedModel sample_model(core::Rng& rng) const {
    LumpedModel m;
    m.rows.resize(counts_.size());
    m.rest.resize(counts_.size());
    for (std::size_t k = 0; k < counts_.size(); ++k) {
      for (const auto& [t, n] : counts_[k])
        m.rows[k].emplace_back(t, core::standard_gamma(rng, n + prior_));
      const auto unseen = c_.num_states - static_cast<Index>(counts_[k].size());
      m.rest[k] = unseen > 0 ? core::standard_gamma(rng, prior_ * unseen) : 0.0;
    }
    return m;
  }
  const std::vector<std::uint8_t>& terminal() const { return terminal_; }
  const AgentContext& context() const { return c_; }

 private:
  std::size_t idx(Index s, Index a) const {
    return static_cast<std::size_t>(s) * c_.num_actions + a;
  }
  double fresh_gain() const {
    return dirichlet_information_gain_sparse({}, prior_, c_.num_states) +
           gaussian_reward_information_gain(kappa_, 0.0);
  }

  AgentContext c_;
  double prior_, kappa_, noise_;
  std::vector<std::vector<std::pair<Index, double>>> counts_;
  std::vector<double> visits_, reward_sum_;
  std::vector<std::uint8_t> terminal_;
  QTable gain_;
};

void plan_sweeps(const LumpedModel& m, const QTable& reward, const QTable& bonus, SoftParams p,
                 double gamma, const std::vector<std::uint8_t>& terminal, double tolerance,
                 std::int64_t max_sweeps, QTable& q);

// Soft value iteration on a lumped model; known terminal states have value 0. Warm-started from q.
// A Q that leaves the doubles (rewards or weights too large) is an Error naming the inputs.
void plan(const LumpedModel& m, const QTable& reward, const QTable& bonus, SoftParams p,
          double gamma, const std::vector<std::uint8_t>& terminal, double tolerance,
          std::int64_t max_sweeps, QTable& q) {
  plan_sweeps(m, reward, bonus, p, gamma, terminal, tolerance, max_sweeps, q);
  if (q.allFinite()) return;
  using core::format_double;
  fail("planning on the posterior model overflowed: the planned Q is not finite (alpha = " +
       format_double(p.alpha) + ", beta = " + format_double(p.beta) +
       ", max |reward| = " + format_double(reward.cwiseAbs().maxCoeff()) +
       ", max bonus = " + format_double(bonus.size() == 0 ? 0.0 : bonus.maxCoeff()) +
       ", gamma = " + format_double(gamma) + "): the values leave a double's range");
}

void plan_sweeps(const LumpedModel& m, const QTable& reward, const QTable& bonus, SoftParams p,
                 double gamma, const std::vector<std::uint8_t>& terminal, double tolerance,
                 std::int64_t max_sweeps, QTable& q) {
  const Index S = static_cast<Index>(reward.rows()), A = static_cast<Index>(reward.cols());
  if (q.rows() != S || q.cols() != A) q = QTable::Zero(S, A);
  QTable next(S, A);
  Eigen::VectorXd v(S);
  SoftValueScratch scratch;
  for (std::int64_t sweep = 0; sweep < max_sweeps; ++sweep) {
    soft_state_value_into(q, bonus, p, v, scratch);
    for (Index s = 0; s < S; ++s)
      if (terminal[static_cast<std::size_t>(s)]) v[s] = 0.0;
    const double total_v = v.sum();
    for (std::size_t k = 0; k < m.rows.size(); ++k) {
      double listed = 0.0, listed_v = 0.0, weight = 0.0;
      for (const auto& [t, w] : m.rows[k]) {
        listed += w * v[t];
        listed_v += v[t];
        weight += w;
      }
      const auto unseen = S - static_cast<Index>(m.rows[k].size());
      double expect = listed;
      if (unseen > 0 && m.rest[k] > 0.0) expect += m.rest[k] * (total_v - listed_v) / unseen;
      weight += m.rest[k];
      next.data()[k] = reward.data()[k] + gamma * expect / weight;
    }
    const double d = sup_distance(next, q);
    q.swap(next);
    if (d <= tolerance || !std::isfinite(d)) return;  // plan() reports a Q that overflowed
  }
}

struct PlanSettings {
  double tolerance;
  std::int64_t max_sweeps;
  explicit PlanSettings(const ModelOptions& o)
      : tolerance(o.plan_tolerance), max_sweeps(o.plan_max_sweeps) {}
};

class MaxInfoSoft final : public Agent {
 public:
  MaxInfoSoft(const MaxInfoSoftOptions& o, const AgentContext& c)
      : c_(c),
        post_(o.model, c),
        plan_(o.model),
        alpha_(o.alpha),
        beta_(o.beta),
        auto_(o.beta_auto),
        polyak_(o.polyak) {
    if (auto_) {
      core::DualTemperatureOptions t;
      t.initial = o.beta_initial;
      t.learning_rate = o.beta_learning_rate;
      tuner_.emplace(t);
    }
  }
  void begin_episode(std::int64_t episode, core::Rng&) override {
    if (auto_) {
      // MaxInfoSAC's rule in tabular form: compare the gain the policy collects on the states it
      // visited with the gain a Polyak-averaged copy of the policy would collect there
      if (!visited_.empty() && target_.size() != 0) {
        double now = 0.0, slow = 0.0;
        for (Index s : visited_) {
          now += policy_.row(s).dot(post_.information_gain().row(s));
          slow += target_.row(s).dot(post_.information_gain().row(s));
        }
        tuner_->update(now / visited_.size(), slow / visited_.size());
      }
      beta_now_ = tuner_->value();
    } else {
      beta_now_ = beta_->value(episode, c_.episodes);
    }
    check_beta(episode);
    visited_.clear();
    plan(post_.mean_model(), post_.reward_mean(), post_.information_gain(), {alpha_, beta_now_},
         c_.gamma, post_.terminal(), plan_.tolerance, plan_.max_sweeps, q_);
    policy_ = soft_improvement(q_, post_.information_gain(), {alpha_, beta_now_});
    if (target_.size() == 0)
      target_ = policy_;
    else
      target_ = (1.0 - polyak_) * target_ + polyak_ * policy_;
  }
  Index act(Index s, core::Rng& rng) override {
    visited_.push_back(s);
    return sample_row(policy_.row(s).data(), c_.num_actions, rng);
  }
  void observe(Index s, Index a, double r, Index next, bool terminal) override {
    post_.observe(s, a, r, next, terminal);
  }
  double information_weight() const override { return beta_now_; }

 private:
  // β I enters the planned values as β max I / (1 − γ): one beyond a double's range is refused
  // (a scheduled β is the config's; a tuned one is a runtime failure) before it plans NaNs.
  void check_beta(std::int64_t episode) const {
    const double max_gain = post_.information_gain().maxCoeff();
    const double bound =
        (beta_now_ * max_gain + alpha_ * std::log(static_cast<double>(c_.num_actions))) /
        (1 - c_.gamma);
    if (bound <= kMaxSoftValueBound) return;
    using core::format_double;
    const std::string why =
        " at episode " + std::to_string(episode) + ", where (beta max I + alpha log A) / (1 - " +
        "gamma) = " + format_double(bound) + " (max I = " + format_double(max_gain) +
        ") overflows the planned values (at most " + format_double(kMaxSoftValueBound) + ")";
    if (auto_) fail("maxinfo-soft: the auto-tuned beta reached " + format_double(beta_now_) + why);
    usage_fail("config key 'agent.maxinfo-soft.beta': the schedule reaches " +
               format_double(beta_now_) + why + "; choose a smaller beta");
  }

  AgentContext c_;
  Posterior post_;
  PlanSettings plan_;
  double alpha_;
  std::shared_ptr<const core::Schedule> beta_;
  bool auto_;
  double polyak_;
  std::optional<core::DualTemperature> tuner_;
  double beta_now_ = 0.0;
  QTable q_;
  Policy policy_, target_;
  std::vector<Index> visited_;
};

class EpsMaxInfo final : public Agent {
 public:
  EpsMaxInfo(const EpsMaxInfoOptions& o, const AgentContext& c)
      : c_(c), post_(o.model, c), plan_(o.model), alpha_(o.alpha), explore_(o.epsilon, o.hold) {}
  void begin_episode(std::int64_t, core::Rng&) override {
    const LumpedModel m = post_.mean_model();
    plan(m, post_.reward_mean(), QTable(), {alpha_, 0.0}, c_.gamma, post_.terminal(),
         plan_.tolerance, plan_.max_sweeps, q_ext_);
    // the intrinsic policy maximises the information gain alone (reward 0, β = 1)
    plan(m, QTable::Zero(c_.num_states, c_.num_actions), post_.information_gain(), {alpha_, 1.0},
         c_.gamma, post_.terminal(), plan_.tolerance, plan_.max_sweeps, q_int_);
    pi_ext_ = soft_improvement(q_ext_, QTable(), {alpha_, 0.0});
    pi_int_ = soft_improvement(q_int_, post_.information_gain(), {alpha_, 1.0});
  }
  Index act(Index s, core::Rng& rng) override {
    ++step_;
    const bool explore = explore_.explore(step_, c_.episodes * c_.horizon, rng);
    return sample_row((explore ? pi_int_ : pi_ext_).row(s).data(), c_.num_actions, rng);
  }
  void observe(Index s, Index a, double r, Index next, bool terminal) override {
    post_.observe(s, a, r, next, terminal);
  }
  double information_weight() const override {
    return explore_.epsilon(std::max<std::int64_t>(step_, 1), c_.episodes * c_.horizon);
  }

 private:
  AgentContext c_;
  Posterior post_;
  PlanSettings plan_;
  double alpha_;
  core::ExploreDecision explore_;
  std::int64_t step_ = 0;
  QTable q_ext_, q_int_;
  Policy pi_ext_, pi_int_;
};

// Planning on a posterior model: greedy in the planned Q, the posterior updated on every
// transition.
class ModelBasedAgent : public Agent {
 public:
  Index act(Index s, core::Rng& rng) override {
    return random_argmax(q_.row(s).data(), c_.num_actions, rng);
  }
  void observe(Index s, Index a, double r, Index next, bool terminal) override {
    post_.observe(s, a, r, next, terminal);
  }

 protected:
  ModelBasedAgent(const ModelOptions& o, const AgentContext& c) : c_(c), post_(o, c), plan_(o) {}
  AgentContext c_;
  Posterior post_;
  PlanSettings plan_;
  QTable q_;
};

class Psrl final : public ModelBasedAgent {
 public:
  Psrl(const PsrlOptions& o, const AgentContext& c) : ModelBasedAgent(o.model, c) {}
  void begin_episode(std::int64_t, core::Rng& rng) override {
    plan(post_.sample_model(rng), post_.reward_sample(rng), QTable(), {0.0, 0.0}, c_.gamma,
         post_.terminal(), plan_.tolerance, plan_.max_sweeps, q_);
  }
};

class Ucbvi final : public ModelBasedAgent {
 public:
  Ucbvi(const UcbviOptions& o, const AgentContext& c)
      : ModelBasedAgent(o.model, c), scale_(o.bonus_scale), delta_(o.delta) {}
  void begin_episode(std::int64_t, core::Rng&) override {
    // UCBVI-CH's Hoeffding bonus (Azar et al. 2017) scaled by the episode length
    const double L =
        std::log(5.0 * c_.num_states * c_.num_actions * c_.episodes * c_.horizon / delta_);
    QTable reward = post_.reward_mean();
    for (Index s = 0; s < c_.num_states; ++s)
      for (Index a = 0; a < c_.num_actions; ++a)
        reward(s, a) += scale_ * c_.horizon * std::sqrt(L / std::max(1.0, post_.visits(s, a)));
    plan(post_.mean_model(), reward, QTable(), {0.0, 0.0}, c_.gamma, post_.terminal(),
         plan_.tolerance, plan_.max_sweeps, q_);
  }

 private:
  double scale_, delta_;
};

}  // namespace

namespace {

void check_context(const AgentContext& c) {
  if (c.num_states < 1 || c.num_actions < 1 || c.horizon < 1 || c.episodes < 1)
    usage_fail("make_agent: the context needs positive sizes, horizon and episodes");
}

// The params as they ran: a ~ schedule becomes the default it stands for.
YAML::Node resolve(const YAML::Node& params, const char* key,
                   const std::shared_ptr<const core::Schedule>& used) {
  YAML::Node out = YAML::Clone(params);
  if (params[key].IsDefined()) out[key] = used->to_yaml();
  return out;
}

template <class Options>
AgentSpec spec_of(const std::string& name, YAML::Node resolved, Options o) {
  return {name, std::move(resolved), [o](const AgentContext& c) { return make_agent(o, c); }};
}

// A schedule option whose ~ (null, the default) stands for `fallback`; `probability`: its values
// must lie in [0, 1].
template <class T>
void default_schedule(core::OptionSchema<T>& s, const std::string& key,
                      std::shared_ptr<const core::Schedule> T::*member, const char* fallback,
                      const std::string& over, bool probability) {
  s.option(
      {.key = key,
       .accepts = probability ? "a schedule of values in [0, 1]" : "a schedule",
       .default_yaml = "~",
       .doc = "schedule over " + over + "; ~ = " + fallback},
      [member, fallback, probability](const core::OptionsReader& r, const std::string& k, T& o) {
        o.*member = probability ? r.probability_schedule(k, fallback) : r.schedule(k, fallback);
      });
}

// A number in (lo, hi] (or [lo, hi] when closed), refused as "expected ACCEPTS".
std::function<bool(double)> within(double lo, double hi, bool closed = false) {
  return [=](double v) { return (closed ? v >= lo : v > lo) && v <= hi; };
}

// The agents that plan: alpha, their temperature (0: hard max).
template <class T>
void planner_alpha(core::OptionSchema<T>& s) {
  s.number("alpha", &T::alpha, "0.01", "entropy temperature of the planned policy (0: hard max)",
           "alpha >= 0 (0 = hard max)", within(0.0, 1e6, true));
}

// Reads agent.NAME with its schema into a spec; resolve_key names its ~ schedule, if any.
template <class Options>
AgentSpec parse_with(const core::OptionSchema<Options>& schema, const std::string& name,
                     const YAML::Node& params, const char* resolve_key,
                     std::shared_ptr<const core::Schedule> Options::*schedule) {
  const Options o = schema.parse(params, "agent." + name);
  YAML::Node resolved =
      resolve_key == nullptr ? YAML::Clone(params) : resolve(params, resolve_key, o.*schedule);
  return spec_of(name, std::move(resolved), o);
}

// The built-in agents, in the order `maxinfo tabular --help` and list_agents show them.
std::vector<AgentEntry> builtin_agents() {
  using Q = QLearningOptions;
  using S = SoftQOptions;
  using M = MaxInfoSoftOptions;
  using E = EpsMaxInfoOptions;
  using P = PsrlOptions;
  using U = UcbviOptions;
  return {
      {.info = {.name = "q-learning",
                .description = "Q-learning with epsilon-greedy actions; epsilon ~ = constant 0.1 "
                               "(per episode)",
                .options = q_learning_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with(q_learning_options(), "q-learning", params, "epsilon", &Q::epsilon);
           }},
      {.info = {.name = "soft-q",
                .description = "soft (Boltzmann) Q-learning: pi ~ exp(Q/alpha), soft TD target; "
                               "alpha ~ = constant 0.05",
                .options = soft_q_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with(soft_q_options(), "soft-q", params, "alpha", &S::alpha);
           }},
      {.info = {.name = "maxinfo-soft",
                .description = "MaxInfo soft agent: posterior-mean model, bonus = Dirichlet + "
                               "reward information gain, soft VI each episode with pi ~ "
                               "exp((Q + beta I)/alpha); beta scheduled (~ = constant 1) or "
                               "auto-tuned",
                .options = maxinfo_soft_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with(maxinfo_soft_options(), "maxinfo-soft", params, "beta", &M::beta);
           }},
      {.info = {.name = "eps-maxinfo",
                .description = "epsilon-MaxInfo: w.p. epsilon act with the policy planned for the "
                               "information gain alone, else the extrinsic one; epsilon ~ = "
                               "linear 1 -> 0.1 over 75% of the steps",
                .options = eps_maxinfo_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with(eps_maxinfo_options(), "eps-maxinfo", params, "epsilon",
                               &E::epsilon);
           }},
      {.info = {.name = "psrl",
                .description = "posterior sampling (Osband et al. 2013): plan greedily in one "
                               "posterior draw per episode",
                .options = psrl_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with<P>(psrl_options(), "psrl", params, nullptr, nullptr);
           }},
      {.info = {.name = "ucbvi",
                .description = "UCBVI-CH style optimism: empirical model + Hoeffding bonus scale "
                               "* H * sqrt(L / n)",
                .options = ucbvi_options().docs()},
       .parse =
           [](const core::OptionsReader&, const YAML::Node& params) {
             return parse_with<U>(ucbvi_options(), "ucbvi", params, nullptr, nullptr);
           }},
  };
}

// The one registry; a function-local static, so it is filled before any static registration
// (another file's `register_agent` at start-up) reaches it, whatever the initialisation order.
core::Registry<AgentEntry>& mutable_registry() {
  static core::Registry<AgentEntry> r(
      "agent", [](const AgentEntry& e) -> const std::string& { return e.info.name; },
      builtin_agents());
  return r;
}

}  // namespace

const core::OptionSchema<ModelOptions>& model_options() {
  static const core::OptionSchema<ModelOptions> schema = [] {
    using O = ModelOptions;
    core::OptionSchema<O> s;
    s.number("prior", &O::prior, "0.001",
             "Dirichlet concentration per successor state (small: sharp models)",
             "prior > 0 (Dirichlet concentration per successor)", within(0.0, 1e6))
        .number("reward_kappa", &O::reward_kappa, "1",
                "reward prior N(0, reward_noise^2 / reward_kappa)",
                "reward_kappa > 0 (prior precision in pseudo-samples)", within(0.0, 1e12))
        .number("reward_noise", &O::reward_noise, "0.3", "reward noise sd assumed by the posterior",
                "reward_noise > 0 (reward noise sd)", within(0.0, 1e12))
        .number("plan_tolerance", &O::plan_tolerance, "1.0e-6",
                "soft value iteration stops at this sup-norm step", "0 < plan_tolerance <= 1",
                within(0.0, 1.0))
        // integers through the integer reader: 2.5 or 1e3 is refused, never truncated
        .integer("plan_max_sweeps", &O::plan_max_sweeps, "5000",
                 "at most this many soft value iteration sweeps per plan", 1, 1'000'000'000);
    return s;
  }();
  return schema;
}

const core::OptionSchema<QLearningOptions>& q_learning_options() {
  static const core::OptionSchema<QLearningOptions> schema = [] {
    using O = QLearningOptions;
    core::OptionSchema<O> s;
    default_schedule(s, "epsilon", &O::epsilon, kQLearningEpsilon, "episodes", true);
    s.number("learning_rate", &O::learning_rate, "0.1", "TD step size", "0 < learning_rate <= 1",
             within(0.0, 1.0))
        .number("initial_q", &O::initial_q, "0", "every Q(s, a) at the start", "a finite number",
                within(-1e12, 1e12, true));
    return s;
  }();
  return schema;
}

const core::OptionSchema<SoftQOptions>& soft_q_options() {
  static const core::OptionSchema<SoftQOptions> schema = [] {
    using O = SoftQOptions;
    core::OptionSchema<O> s;
    default_schedule(s, "alpha", &O::alpha, kSoftQAlpha, "episodes (its values must stay > 0)",
                     false);
    s.number("learning_rate", &O::learning_rate, "0.1", "TD step size", "0 < learning_rate <= 1",
             within(0.0, 1.0));
    return s;
  }();
  return schema;
}

const core::OptionSchema<MaxInfoSoftOptions>& maxinfo_soft_options() {
  static const core::OptionSchema<MaxInfoSoftOptions> schema = [] {
    using O = MaxInfoSoftOptions;
    core::OptionSchema<O> s;
    planner_alpha(s);
    default_schedule(s, "beta", &O::beta, kMaxInfoBeta, "episodes", false);
    s.flag("beta_auto", &O::beta_auto, "false",
           "true: dual descent on log beta (MaxInfoSAC's rule)");
    // the tuner's settings, read only with beta_auto (declared before them)
    const auto tuner_option = [&s](const char* key, double O::*member, const char* def, double hi,
                                   const char* doc) {
      const std::string accepts = std::string(key) + " > 0";
      s.option({.key = key, .accepts = accepts, .default_yaml = def, .doc = doc},
               [member, accepts, hi](const core::OptionsReader& r, const std::string& k, O& o) {
                 if (o.beta_auto) o.*member = r.number(k, within(0.0, hi), accepts);
               });
    };
    tuner_option("beta_initial", &O::beta_initial, "1", 1e12, "with beta_auto: the first beta");
    tuner_option("beta_learning_rate", &O::beta_learning_rate, "0.05", 1e3,
                 "with beta_auto: the tuner's step size on log beta");
    s.number("polyak", &O::polyak, "0.05", "target policy averaging rate per episode",
             "0 < polyak <= 1", within(0.0, 1.0))
        .include(model_options(), &O::model);
    return s;
  }();
  return schema;
}

const core::OptionSchema<EpsMaxInfoOptions>& eps_maxinfo_options() {
  static const core::OptionSchema<EpsMaxInfoOptions> schema = [] {
    using O = EpsMaxInfoOptions;
    core::OptionSchema<O> s;
    planner_alpha(s);
    default_schedule(s, "epsilon", &O::epsilon, kEpsMaxInfoEpsilon, "steps", true);
    s.integer("hold", &O::hold, "1", "steps an explore decision is held (step-switch k)", 1,
              1'000'000'000'000)
        .include(model_options(), &O::model);
    return s;
  }();
  return schema;
}

const core::OptionSchema<PsrlOptions>& psrl_options() {
  static const core::OptionSchema<PsrlOptions> schema = [] {
    core::OptionSchema<PsrlOptions> s;
    s.include(model_options(), &PsrlOptions::model);
    return s;
  }();
  return schema;
}

const core::OptionSchema<UcbviOptions>& ucbvi_options() {
  static const core::OptionSchema<UcbviOptions> schema = [] {
    using O = UcbviOptions;
    core::OptionSchema<O> s;
    s.number("bonus_scale", &O::bonus_scale, "0.1", "the Hoeffding bonus's factor",
             "bonus_scale >= 0", within(0.0, 1e12, true))
        .number("delta", &O::delta, "0.1",
                "the bonus's confidence level, in L = log(5 S A T / delta)", "0 < delta <= 1",
                within(0.0, 1.0))
        .include(model_options(), &O::model);
    return s;
  }();
  return schema;
}

std::unique_ptr<Agent> make_agent(const QLearningOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<QLearning>(o, c);
}
std::unique_ptr<Agent> make_agent(const SoftQOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<SoftQLearning>(o, c);
}
std::unique_ptr<Agent> make_agent(const MaxInfoSoftOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<MaxInfoSoft>(o, c);
}
std::unique_ptr<Agent> make_agent(const EpsMaxInfoOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<EpsMaxInfo>(o, c);
}
std::unique_ptr<Agent> make_agent(const PsrlOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<Psrl>(o, c);
}
std::unique_ptr<Agent> make_agent(const UcbviOptions& o, const AgentContext& c) {
  check_context(c);
  return std::make_unique<Ucbvi>(o, c);
}

const core::Registry<AgentEntry>& agent_registry() {
  return mutable_registry();
}

bool register_agent(AgentEntry entry) {
  // The registry checks the name (empty or taken); a missing parse is the same kind of mistake.
  if (!entry.parse) fail("registering an agent: '" + entry.info.name + "' has no parse function");
  mutable_registry().add(std::move(entry));
  return true;
}

std::vector<AgentInfo> list_agents() {
  std::vector<AgentInfo> out;
  for (const AgentEntry& e : agent_registry().entries()) out.push_back(e.info);
  return out;
}

YAML::Node agent_defaults() {
  YAML::Node n(YAML::NodeType::Map);
  for (const AgentInfo& a : list_agents()) n[a.name] = core::defaults_of(a.options);
  return n;
}

AgentSpec parse_agent(const std::string& name, const YAML::Node& params) {
  const AgentEntry& e = agent_registry().get(name, "config key 'agents': ");
  return e.parse(core::OptionsReader(params, "agent." + name), params);
}

std::unique_ptr<Agent> make_agent(const std::string& name, const YAML::Node& params,
                                  const AgentContext& context) {
  return parse_agent(name, params).make(context);
}

}  // namespace maxinfo::tabular
