// The plan of a sweep: a spec expanded into variants (the grid) and cells (variant x seed), each
// cell's resolved config, and the plan file sweep.yaml that run, submit and collect read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "experiments/sweep_file.hpp"
#include "maxinfo/core/config.hpp"

namespace maxinfo::experiments {

/// One point of the grid: its KEY=VALUE assignments and a label built from them.
struct SweepVariant {
  std::string label;
  std::vector<std::string> sets;
};

/// One (variant, seed) pair; its run folder is cells/<folder> of the sweep folder.
struct SweepCell {
  std::size_t id = 0;
  std::size_t variant = 0;
  std::uint64_t seed = 0;
  std::string folder;  // relative to the sweep folder, e.g. "cells/007"
};

/// A spec with its variants and cells expanded (variants in grid order, the last axis fastest;
/// cells variant-major, seeds in the listed order).
struct SweepPlan {
  SweepSpec spec;
  std::vector<SweepVariant> variants;
  std::vector<SweepCell> cells;
};

/// The most cells one sweep may hold (Slurm's default MaxArraySize is 1001: ids 0..1000).
inline constexpr std::size_t kMaxSweepCells = 1000;

/// Expands a spec against the experiment's config defaults: every axis is checked (non-empty,
/// no key twice, no `seed`: seeds are listed), every variant's config resolved (unknown keys
/// and wrong types throw UsageError), the seeds fixed.
SweepPlan expand_sweep(SweepSpec spec, const YAML::Node& defaults);

/// A cell's resolved config: defaults, base, the spec's sets, the variant's sets, its seed.
core::Config cell_config(const SweepPlan& plan, const SweepCell& cell, YAML::Node defaults);

/// sweep.yaml of a planned sweep folder (everything needed to run and collect it).
YAML::Node plan_to_yaml(const SweepPlan& plan);
/// Reads DIR/sweep.yaml; a folder without one throws UsageError ("not a sweep folder").
SweepPlan read_plan(const std::filesystem::path& dir);

}  // namespace maxinfo::experiments
