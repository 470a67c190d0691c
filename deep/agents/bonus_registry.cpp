#include <torch/torch.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/registry.hpp"
#include "maxinfo/deep/agents/archive.hpp"
#include "maxinfo/deep/agents/bonus.hpp"

namespace maxinfo::deep {

// The built-in bonuses' entries, each in its own file (bonus_*.cpp).
BonusEntry information_gain_entry();
BonusEntry disagreement_entry();
BonusEntry curiosity_entry();
BonusEntry rnd_entry();
BonusEntry rnd_disagreement_entry();

std::pair<torch::Tensor, torch::Tensor> BonusModel::value_pair(const torch::Tensor& obs,
                                                               const torch::Tensor& action,
                                                               const torch::Tensor& other_action) {
  torch::Tensor other;
  {
    torch::NoGradGuard no_grad;
    other = value(obs, other_action);
  }
  return {value(obs, action), other};
}

torch::Tensor BonusModel::transition_value(const TransitionBatch& batch) {
  torch::NoGradGuard no_grad;
  return value(batch.obs, batch.action);
}

torch::Tensor ModuleBonus::apply(const BonusStep& step) {
  if (step.stats.size() != normalizers_.size())
    fail("ModuleBonus::apply: the step carries the wrong number of statistics");
  for (std::size_t i = 0; i < normalizers_.size(); ++i) normalizers_[i]->assign(step.stats[i]);
  optimizer_->step();
  return step.loss;
}

void ModuleBonus::save(torch::serialize::OutputArchive& archive, const std::string& key) const {
  write_trainable(archive, key, *module_, *optimizer_);
}

void ModuleBonus::load(torch::serialize::InputArchive& archive, const std::string& key) {
  read_trainable(archive, key, *module_, *optimizer_);
}

namespace {

constexpr char kDefaultBonus[] = "information-gain";

// core::checked_entry with this registry's noun.
BonusEntry checked(BonusEntry entry) {
  return core::checked_entry(std::move(entry), "bonus");
}

// Every bonus; a function-local static, as the agents' registry.
core::Registry<BonusEntry>& registry() {
  static core::Registry<BonusEntry> r(
      "bonus", [](const BonusEntry& e) -> const std::string& { return e.info.name; },
      {checked(information_gain_entry()), checked(disagreement_entry()), checked(curiosity_entry()),
       checked(rnd_entry()), checked(rnd_disagreement_entry())});
  return r;
}

}  // namespace

bool register_bonus(BonusEntry entry) {
  registry().add(checked(std::move(entry)));
  return true;
}

const BonusEntry* find_bonus(const std::string& name) {
  return registry().find(name);
}

std::vector<BonusInfo> bonus_infos() {
  std::vector<BonusInfo> infos;
  for (const BonusEntry& e : registry().entries()) infos.push_back(e.info);
  return infos;
}

std::vector<core::OptionDoc> bonus_options() {
  // A null default, so that an agent taking no bonus can tell a bonus was asked of it.
  std::vector<core::OptionDoc> all = {
      {.key = "bonus",
       .accepts = "a registered bonus (maxinfo list bonuses)",
       .default_yaml = "~",
       .doc = "the exploration bonus u; ~ is information-gain (the paper's); only agents that "
              "take a bonus read it"}};
  for (const BonusEntry& e : registry().entries()) all = core::join_options(all, e.options);
  return all;
}

BonusSpec parse_bonus(const YAML::Node& agent) {
  const YAML::Node n = agent["bonus"];
  std::string name = kDefaultBonus;
  if (n && !n.IsNull()) {
    if (!n.IsScalar())
      throw UsageError(
          "config key 'agent.bonus': expected a bonus name (maxinfo list bonuses), "
          "got a " +
          std::string(n.IsMap() ? "map" : "list"));
    name = n.Scalar();
  }
  const BonusEntry& entry = registry().get(name, "config key 'agent.bonus': ");
  return {entry.info, entry.parse(agent)};
}

}  // namespace maxinfo::deep
