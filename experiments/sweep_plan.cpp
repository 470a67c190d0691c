// The plan stage: a SweepSpec expanded into variants and cells (each value checked, the seeds
// fixed), a cell's resolved config, and sweep.yaml written and read back (checked again).
#include "experiments/sweep_plan.hpp"

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/options.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

std::string cell_folder_name(std::size_t id, std::size_t n) {
  std::size_t width = 3;
  for (std::size_t m = n > 0 ? n - 1 : 0; m >= 1000; m /= 10) ++width;
  std::ostringstream s;
  s << "cells/" << std::setw(static_cast<int>(width)) << std::setfill('0') << id;
  return s.str();
}

void apply_base(core::Config& cfg, const SweepSpec& spec) {
  for (const auto& layer : spec.base) cfg.merge_node(layer.config, layer.origin);
  for (const std::string& s : spec.sets) cfg.set(s);
}

// A count or index written by plan: plain decimal digits, at most 9 of them.
std::size_t plain_index(const std::string& text, const std::string& where) {
  const bool digits =
      !text.empty() && text.size() <= 9 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || core::is_non_decimal_integer(text))
    usage_fail(where + " = '" + text + "': expected a non-negative integer" +
               (digits ? core::kPlainDecimalNote : ""));
  return static_cast<std::size_t>(*core::parse_uint64(text));
}

// The number of grid points, refused (naming each axis) when the grid times the seeds is over
// kMaxSweepCells: each factor is checked against the limit before any product, so the count can
// neither allocate a huge plan nor wrap round to a small one.
std::size_t grid_size(const SweepSpec& spec) {
  const std::size_t n_seeds =
      spec.seeds.empty() ? static_cast<std::size_t>(std::max<std::int64_t>(1, spec.replicates))
                         : spec.seeds.size();
  std::size_t n = 1;
  bool too_many = n_seeds > kMaxSweepCells;
  for (const SweepAxis& a : spec.axes) {
    if (a.points.size() > kMaxSweepCells || n > kMaxSweepCells / a.points.size())
      too_many = true;
    else
      n *= a.points.size();
  }
  if (!too_many && n <= kMaxSweepCells / n_seeds) return n;
  std::string grid;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    if (k == 6) {
      grid += " x ... (" + std::to_string(spec.axes.size() - 6) + " more keys)";
      break;
    }
    const SweepAxis& a = spec.axes[k];
    grid += (k ? " x " : "") + a.keys.front() + (a.keys.size() > 1 ? " (zip)" : "") + " (" +
            std::to_string(a.points.size()) + " values)";
  }
  usage_fail(spec.origin + ": the grid " + grid + " x " + std::to_string(n_seeds) +
             " seeds is more than " + std::to_string(kMaxSweepCells) + " cells; at most " +
             std::to_string(kMaxSweepCells) + " cells (Slurm's default MaxArraySize is 1001)");
}

// The grid's variants in order (the last axis fastest), labelled KEY=VALUE, ... or by 'labels'.
std::vector<SweepVariant> grid_variants(const SweepSpec& spec, std::size_t n) {
  std::vector<SweepVariant> variants;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    SweepVariant v;
    for (std::size_t k = spec.axes.size(); k-- > 0;) {
      const SweepAxis& a = spec.axes[k];
      const std::vector<std::string>& point = a.points[rest % a.points.size()];
      rest /= a.points.size();
      for (std::size_t j = a.keys.size(); j-- > 0;)
        v.sets.insert(v.sets.begin(), a.keys[j] + "=" + point[j]);
    }
    for (const auto& s : v.sets) v.label += (v.label.empty() ? "" : ", ") + s;
    variants.push_back(std::move(v));
  }
  if (!spec.labels.empty()) {
    if (spec.labels.size() != variants.size())
      usage_fail(spec.origin + ": key 'labels' has " + std::to_string(spec.labels.size()) +
                 " names for " + std::to_string(variants.size()) + " variants");
    for (std::size_t i = 0; i < variants.size(); ++i) variants[i].label = spec.labels[i];
  }
  return variants;
}

// The cells' seeds: the listed ones, or `replicates` seeds from the base's seed on.
std::vector<std::uint64_t> sweep_seeds(const SweepSpec& spec, const YAML::Node& defaults) {
  std::vector<std::uint64_t> seeds = spec.seeds;
  if (seeds.empty()) {
    core::Config cfg{YAML::Clone(defaults)};
    apply_base(cfg, spec);
    const std::uint64_t base_seed = core::OptionsReader(cfg.root(), "").unsigned_integer("seed");
    const std::int64_t r = std::max<std::int64_t>(1, spec.replicates);
    if (base_seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(r - 1))
      usage_fail(spec.origin + ": key 'replicates' = '" + std::to_string(r) + "' from seed " +
                 std::to_string(base_seed) +
                 ": expected seed + replicates - 1 at most 18446744073709551615 (the seeds "
                 "would wrap round to 0); give a smaller seed or list the seeds with seeds: [..]");
    for (std::int64_t k = 0; k < r; ++k) seeds.push_back(base_seed + static_cast<std::uint64_t>(k));
  }
  return seeds;
}

// Every value of every axis is checked once, set in turn on one resolved base: no varied key
// lies inside another (check_sweep_axes), so whether a cell's sets apply depends on each set alone,
// and a grid of 1000 cells costs its 2 x 32 values, not 1000 resolved configs.
void check_axis_values(const SweepSpec& spec, const YAML::Node& defaults) {
  core::Config cfg{YAML::Clone(defaults)};
  apply_base(cfg, spec);
  for (const SweepAxis& a : spec.axes)
    for (const std::vector<std::string>& point : a.points)
      for (std::size_t j = 0; j < a.keys.size(); ++j)
        cfg.set(a.keys[j] + "=" + point[j],
                spec.vary_flag.empty() ? spec.origin + " vary" : spec.vary_flag);
}

}  // namespace

SweepPlan expand_sweep(SweepSpec spec, const YAML::Node& defaults) {
  check_sweep_axes(spec.axes, spec.origin);
  SweepPlan plan;
  plan.variants = grid_variants(spec, grid_size(spec));
  // Every variant resolves (unknown keys, wrong types) before anything runs; its seed is the
  // base's unless the spec lists seeds.
  const std::vector<std::uint64_t> seeds = sweep_seeds(spec, defaults);
  check_axis_values(spec, defaults);
  const std::size_t n_cells = plan.variants.size() * seeds.size();
  if (n_cells > kMaxSweepCells)
    usage_fail(spec.origin + ": " + std::to_string(plan.variants.size()) + " variants x " +
               std::to_string(seeds.size()) + " seeds = " + std::to_string(n_cells) +
               " cells; at most " + std::to_string(kMaxSweepCells));
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    for (std::uint64_t s : seeds) {
      const std::size_t id = plan.cells.size();
      plan.cells.push_back({id, v, s, cell_folder_name(id, n_cells)});
    }
  spec.seeds = seeds;
  spec.replicates = 0;
  plan.spec = std::move(spec);
  return plan;
}

core::Config cell_config(const SweepPlan& plan, const SweepCell& cell, YAML::Node defaults) {
  core::Config cfg{std::move(defaults)};
  apply_base(cfg, plan.spec);
  for (const std::string& s : plan.variants.at(cell.variant).sets)
    cfg.set(s, plan.spec.vary_flag.empty() ? plan.spec.origin + " vary" : plan.spec.vary_flag);
  cfg.set("seed=" + std::to_string(cell.seed));
  return cfg;
}

namespace {

// The spec's normalize: ranges into sweep.yaml y, as [LOW, HIGH] per task.
void add_normalize_yaml(const SweepSpec& spec, YAML::Node& y) {
  for (const auto& [task, r] : spec.normalize) {
    YAML::Node range(YAML::NodeType::Sequence);
    range.SetStyle(YAML::EmitterStyle::Flow);
    range.push_back(core::format_double(r.low));
    range.push_back(core::format_double(r.high));
    y["normalize"][task] = range;
  }
}

}  // namespace

YAML::Node plan_to_yaml(const SweepPlan& plan) {
  YAML::Node y(YAML::NodeType::Map);
  y["format"] = "maxinfo sweep 1";
  y["command"] = plan.spec.command;
  y["experiment"] = plan.spec.experiment;
  y["origin"] = plan.spec.origin;
  YAML::Node base(YAML::NodeType::Sequence);
  for (const auto& layer : plan.spec.base) {
    YAML::Node l(YAML::NodeType::Map);
    l["origin"] = layer.origin;
    l["config"] = YAML::Clone(layer.config);
    base.push_back(l);
  }
  y["base"] = base;
  YAML::Node sets(YAML::NodeType::Sequence);
  for (const auto& s : plan.spec.sets) sets.push_back(s);
  y["sets"] = sets;
  YAML::Node axes(YAML::NodeType::Sequence);
  for (const SweepAxis& a : plan.spec.axes) {
    YAML::Node an(YAML::NodeType::Map);
    for (const auto& k : a.keys) an["keys"].push_back(k);
    for (const auto& p : a.points) {
      YAML::Node pn(YAML::NodeType::Sequence);
      for (const auto& v : p) pn.push_back(v);
      an["points"].push_back(pn);
    }
    axes.push_back(an);
  }
  y["axes"] = axes;
  YAML::Node seeds(YAML::NodeType::Sequence);
  for (std::uint64_t s : plan.spec.seeds) seeds.push_back(std::to_string(s));
  y["seeds"] = seeds;
  y["resources"]["cpus"] = plan.spec.resources.cpus;
  y["resources"]["mem"] = plan.spec.resources.mem;
  y["resources"]["time"] = plan.spec.resources.time;
  add_normalize_yaml(plan.spec, y);
  YAML::Node variants(YAML::NodeType::Sequence);
  for (const SweepVariant& v : plan.variants) {
    YAML::Node vn(YAML::NodeType::Map);
    vn["label"] = v.label;
    for (const auto& s : v.sets) vn["sets"].push_back(s);
    variants.push_back(vn);
  }
  y["variants"] = variants;
  YAML::Node cells(YAML::NodeType::Sequence);
  for (const SweepCell& c : plan.cells) {
    YAML::Node cn(YAML::NodeType::Map);
    cn["id"] = c.id;
    cn["variant"] = c.variant;
    cn["seed"] = std::to_string(c.seed);
    cn["folder"] = c.folder;
    cells.push_back(cn);
  }
  y["cells"] = cells;
  return y;
}

namespace {

// sweep.yaml's spec: command, base layers, sets, axes, seeds and resources (checked again).
SweepSpec spec_from_plan_yaml(const YAML::Node& y, const fs::path& file) {
  SweepSpec spec;
  spec.command = y["command"].Scalar();
  spec.experiment = y["experiment"].Scalar();
  spec.origin = y["origin"].Scalar();
  for (const YAML::Node& l : y["base"])
    spec.base.push_back({YAML::Clone(l["config"]), l["origin"].Scalar()});
  for (const YAML::Node& s : y["sets"]) spec.sets.push_back(s.Scalar());
  for (const YAML::Node& a : y["axes"]) {
    SweepAxis axis;
    for (const YAML::Node& k : a["keys"]) axis.keys.push_back(k.Scalar());
    for (const YAML::Node& p : a["points"]) {
      std::vector<std::string> point;
      for (const YAML::Node& v : p) point.push_back(v.Scalar());
      axis.points.push_back(std::move(point));
    }
    spec.axes.push_back(std::move(axis));
  }
  for (const YAML::Node& s : y["seeds"])
    spec.seeds.push_back(parse_seed_text(s.Scalar(), file.string() + " key 'seeds'"));
  spec.resources.cpus =
      parse_cpus(y["resources"]["cpus"].Scalar(), file.string() + " key 'resources.cpus'");
  if (!y["resources"]["time"].Scalar().empty())
    check_slurm_time(y["resources"]["time"].Scalar(), file.string() + " key 'resources.time'");
  if (!y["resources"]["mem"].Scalar().empty())
    check_slurm_memory(y["resources"]["mem"].Scalar(), file.string() + " key 'resources.mem'");
  spec.resources.mem = y["resources"]["mem"].Scalar();
  spec.resources.time = y["resources"]["time"].Scalar();
  if (const YAML::Node n = y["normalize"]) spec.normalize = parse_normalize(n, file.string());
  return spec;
}

// sweep.yaml's variants and cells; a cell whose id, variant or folder is not the plan's is
// refused, so a damaged file never points a cell (which a rerun clears) anywhere else.
void grid_from_plan_yaml(const YAML::Node& y, const fs::path& file, SweepPlan& plan) {
  for (const YAML::Node& v : y["variants"]) {
    SweepVariant variant{v["label"].Scalar(), {}};
    for (const YAML::Node& s : v["sets"]) variant.sets.push_back(s.Scalar());
    plan.variants.push_back(std::move(variant));
  }
  const std::size_t n_cells = y["cells"].size();
  if (n_cells == 0 || n_cells > kMaxSweepCells || plan.variants.empty())
    usage_fail(file.string() + ": damaged sweep.yaml: it lists " + std::to_string(n_cells) +
               " cells and " + std::to_string(plan.variants.size()) +
               " variants (a plan has 1 to " + std::to_string(kMaxSweepCells) +
               " cells); plan it again with maxinfo sweep plan FILE --out DIR --force");
  for (const YAML::Node& c : y["cells"]) {
    const std::string where = file.string() + " cell " + std::to_string(plan.cells.size());
    const std::size_t id = plain_index(c["id"].Scalar(), where + " key 'id'");
    const std::size_t variant = plain_index(c["variant"].Scalar(), where + " key 'variant'");
    plan.cells.push_back({id, variant, parse_seed_text(c["seed"].Scalar(), where + " key 'seed'"),
                          c["folder"].Scalar()});
    if (id != plan.cells.size() - 1 || variant >= plan.variants.size() ||
        plan.cells.back().folder != cell_folder_name(id, n_cells))
      usage_fail(file.string() + ": cell " + std::to_string(plan.cells.size() - 1) +
                 " is inconsistent (id, variant or folder)");
  }
}

}  // namespace

SweepPlan read_plan(const fs::path& dir) {
  const fs::path file = dir / "sweep.yaml";
  if (!fs::exists(file))
    usage_fail("'" + dir.string() +
               "' is not a sweep folder (no sweep.yaml; make one with "
               "maxinfo sweep plan FILE --out DIR)");
  const YAML::Node y = core::load_yaml_file(file.string(), "sweep.yaml");
  SweepPlan plan;
  try {
    if (!y["format"] || y["format"].Scalar() != "maxinfo sweep 1")
      usage_fail(file.string() + ": not a sweep.yaml this maxinfo wrote (format)");
    plan.spec = spec_from_plan_yaml(y, file);
    grid_from_plan_yaml(y, file, plan);
  } catch (const YAML::Exception& e) {
    usage_fail(file.string() + ": damaged sweep.yaml (" + e.msg + ")");
  } catch (const std::logic_error& e) {
    usage_fail(file.string() + ": damaged sweep.yaml (" + e.what() + ")");
  }
  return plan;
}

}  // namespace maxinfo::experiments
