// ε-MaxInfoSAC (docs/theory.md §5; the official torch code's MaxInfo ε-greedy): two SAC learners
// on one replay buffer. The extrinsic learner is trained on the task reward and is the one
// evaluated; the intrinsic learner is trained on the bonus at the stored transition alone (by
// default the ensemble's information gain IG(s, a), raw, as the official code). Before each block
// of k environment steps the explore decision is drawn with probability ε(t) (default linear 1.0 →
// 0.1 at 75% of training) and held for the block; the chosen learner acts. Each update trains both
// learners and the bonus's model on one batch.

#include <torch/torch.h>

#include "maxinfo/deep/agents/eps_maxinfosac.hpp"

#include "maxinfo/core/options.hpp"
#include "maxinfo/core/schedule.hpp"
#include "maxinfo/deep/agents/archive.hpp"
#include "maxinfo/deep/agents/side_by_side.hpp"

namespace maxinfo::deep {
namespace {

constexpr char kName[] = "eps-maxinfosac";

class EpsMaxInfoSac : public Agent {
 public:
  EpsMaxInfoSac(const EpsMaxInfoSacOptions& o, std::int64_t obs_dim, std::int64_t act_dim,
                c10::Device device, std::uint64_t seed, int threads)
      : extrinsic_(obs_dim, act_dim, o.sac, device, seed),
        intrinsic_(obs_dim, act_dim, o.sac, device, core::splitmix64(seed + 2)),
        parallel_(threads >= 2 && device.is_cpu()),
        decision_(o.epsilon, o.hold_steps),
        rng_(core::make_rng(seed, {core::stream_id(core::StreamPurpose::policy)})),
        info_(o.bonus.info),
        model_(o.bonus.make(obs_dim, act_dim, device, core::splitmix64(seed + 1))) {}

  std::string name() const override { return kName; }

  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step,
                      std::int64_t horizon) override {
    const bool explore = decision_.explore(step, horizon, rng_);
    epsilon_ = decision_.epsilon(step, horizon);
    ++acted_;
    if (explore) ++explored_;
    SacLearner& who = explore ? intrinsic_ : extrinsic_;
    return to_vector(who.sample_action(to_batch_tensor(obs, who.device())));
  }

  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override {
    return to_vector(extrinsic_.deterministic_action(to_batch_tensor(obs, extrinsic_.device())));
  }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    TransitionBatch intrinsic_batch = batch;
    intrinsic_batch.reward = model_->transition_value(batch);
    // The two learners and the bonus's model share nothing but the batch: with two threads the
    // intrinsic learner trains beside the extrinsic one and the model (same operations, so the
    // same results as one thread).
    SacStepStats e, i;
    torch::Tensor model_loss;
    auto extrinsic_and_model = [&] {
      e = extrinsic_.update(batch, nullptr);
      model_loss = model_->apply(model_->gradient(batch));
    };
    side_by_side(parallel_, extrinsic_and_model,
                 [&] { i = intrinsic_.update(intrinsic_batch, nullptr); });
    if (!want_metrics) return {};
    const double explored = acted_ > 0 ? static_cast<double>(explored_) / acted_ : 0.0;
    acted_ = explored_ = 0;  // the fraction covers the steps since the last logged update
    return {scalar(e.critic_loss),
            scalar(e.actor_loss),
            e.alpha,
            scalar(e.entropy),
            scalar(e.q_mean),
            scalar(i.critic_loss),
            i.alpha,
            scalar(intrinsic_batch.reward.mean()),
            scalar(model_loss),
            epsilon_,
            explored};
  }

  // With the information gain: info_gain, ensemble_mse; each bonus names its own.
  std::vector<std::string> metric_names() const override {
    return {"critic_loss",     "actor_loss",       "alpha",
            "entropy",         "q_mean",           "intrinsic_critic_loss",
            "intrinsic_alpha", info_.value_column, info_.loss_column,
            "epsilon",         "explore_fraction"};
  }

  void save(torch::serialize::OutputArchive& archive) const override {
    extrinsic_.save(archive, "extrinsic");
    intrinsic_.save(archive, "intrinsic");
    model_->save(archive, "ensemble");  // the key from before other bonuses existed
    const auto [block, held] = decision_.state();
    write_int(archive, "explore/block", block);
    write_int(archive, "explore/decision", held ? 1 : 0);
    write_int(archive, "explore/acted", acted_);
    write_int(archive, "explore/explored", explored_);
    write_double(archive, "explore/epsilon", epsilon_);
    write_rng(archive, "explore/rng", rng_);
  }

  void load(torch::serialize::InputArchive& archive) override {
    extrinsic_.load(archive, "extrinsic");
    intrinsic_.load(archive, "intrinsic");
    model_->load(archive, "ensemble");
    decision_.restore(
        {read_int(archive, "explore/block"), read_int(archive, "explore/decision") != 0});
    acted_ = read_int(archive, "explore/acted");
    explored_ = read_int(archive, "explore/explored");
    epsilon_ = read_double(archive, "explore/epsilon");
    read_rng(archive, "explore/rng", rng_);
  }

 private:
  SacLearner extrinsic_, intrinsic_;
  bool parallel_;
  core::ExploreDecision decision_;
  core::Rng rng_;
  BonusInfo info_;
  std::unique_ptr<BonusModel> model_;
  double epsilon_ = 1.0;
  std::int64_t acted_ = 0, explored_ = 0;
};

}  // namespace

const core::OptionSchema<EpsMaxInfoSacOptions>& eps_maxinfosac_options() {
  static const core::OptionSchema<EpsMaxInfoSacOptions> schema = [] {
    core::OptionSchema<EpsMaxInfoSacOptions> s;
    s.include(sac_options(), &EpsMaxInfoSacOptions::sac)
        .probability_schedule("epsilon", &EpsMaxInfoSacOptions::epsilon,
                              "!open {type: linear, start: 1.0, end: 0.1, fraction: 0.75}",
                              "eps-maxinfosac's probability of an explore block at step t")
        .integer("hold_steps", &EpsMaxInfoSacOptions::hold_steps, "1",
                 "eps-maxinfosac's k: env steps each explore decision is held", 1);
    return s;
  }();
  return schema;
}

EpsMaxInfoSacOptions parse_eps_maxinfosac_options(const YAML::Node& agent) {
  EpsMaxInfoSacOptions o = eps_maxinfosac_options().parse(agent, "agent");
  o.bonus = parse_bonus(agent);
  return o;
}

AgentSpec agent_spec(EpsMaxInfoSacOptions options) {
  return {kName, [o = std::move(options)](std::int64_t obs_dim, std::int64_t act_dim,
                                          c10::Device device, std::uint64_t seed, int threads) {
            return std::make_unique<EpsMaxInfoSac>(o, obs_dim, act_dim, device, seed, threads);
          }};
}

AgentEntry eps_maxinfosac_entry() {
  return {.info = {.name = kName,
                   .description = "two SAC learners (extrinsic, intrinsic on the bonus) on one "
                                  "buffer; explore with prob epsilon(t), held for hold_steps"},
          .takes_bonus = true,
          .options = eps_maxinfosac_options().docs(),
          .parse = [](const YAML::Node& agent) {
            return agent_spec(parse_eps_maxinfosac_options(agent)).make;
          }};
}

}  // namespace maxinfo::deep
