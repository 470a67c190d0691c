// One cell of a sweep: where its folder stands, running it here (a deep cell resumes), and its
// result file sweep_result.json (written when it finishes, validated whenever it is read).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "experiments/experiment.hpp"
#include "experiments/sweep_plan.hpp"

namespace maxinfo::experiments {

/// Points per curve a cell keeps for collect (evenly spaced, and the last).
inline constexpr std::size_t kCellCurvePoints = 250;

/// Where a cell stands, from its folder (no scheduler involved).
enum class CellFolderState { done, started, empty };
/// done: its sweep_result.json is in place and valid (cell_result_problem); started: it has
/// files (a run began, or its result is damaged); empty.
CellFolderState cell_folder_state(const std::filesystem::path& sweep_dir, const SweepCell& cell);

/// The file in a finished cell's folder that collect reads: its curves (thinned) and scores.
inline constexpr const char* kCellResultFile = "sweep_result.json";
/// Why the cell result in `file` cannot be used, "" when it can: "missing", not valid JSON, or a
/// field collect reads absent or of the wrong type (each score's mean must be a finite number).
std::string cell_result_problem(const std::filesystem::path& file);
/// Writes kCellResultFile of a finished cell from what its experiment returned.
void write_cell_result(const std::filesystem::path& cell_dir, const ExperimentOutput& out);

/// Runs one cell in this process: skipped when done; a deep cell that has begun resumes
/// (experiment.resume: every seed from its checkpoint) when its config.yaml is the plan's config
/// for the cell; any other unfinished cell (and a deep one whose config.yaml differs: a note on
/// stderr names the key) is cleared and run from the start. Returns true if it ran (false: it was
/// already done).
bool run_cell_here(const std::filesystem::path& sweep_dir, const SweepPlan& plan,
                   const SweepCell& cell, const Experiment& experiment, const RunContext& ctx);

}  // namespace maxinfo::experiments
