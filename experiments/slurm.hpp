// What `maxinfo sweep` needs from the outside world: child processes, and Slurm through its
// standard commands (sbatch, squeue, scontrol); no scheduler of our own.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace maxinfo::experiments {

/// A finished child process: its exit code (128 + N if signal N ended it) and its output.
struct ProcessResult {
  int exit_code = 0;
  std::string out, err;
};

/// The full path of `name` on PATH, or "" when it is not there.
std::string find_on_path(const std::string& name);
/// Runs argv (argv[0] looked up on PATH) to completion, capturing stdout and stderr; a program
/// that cannot be started gives exit code 127 and the reason in err.
ProcessResult run_capture(const std::vector<std::string>& argv);
/// Starts argv (a path) in its own process group with stdout and stderr appended to log;
/// returns its pid. The log is opened here, with room reserved past its end, so a child that
/// fills the disk can still log why it stopped; a log that cannot be opened throws
/// (throw_write_error naming it), a program that cannot be started throws Error naming it.
int spawn_logged(const std::vector<std::string>& argv, const std::filesystem::path& log);

/// Throws for a write to `path` that failed with errno `err`: UsageError (exit 2) when the place
/// cannot be written at all (read-only filesystem, no permission), else Error; the message is
/// "cannot write WHAT PATH: REASON".
[[noreturn]] void throw_write_error(const std::string& what, const std::filesystem::path& path,
                                    int err);

/// value as one #SBATCH token, or UsageError "WHERE = 'VALUE': expected one token ...": a
/// space, a tab, a line break or any other control character would end the token, or the line
/// (the rest then runs as shell), so none is allowed; `allow_empty` passes "".
const std::string& check_sbatch_token(const std::string& value, const std::string& where,
                                      bool allow_empty = false);

/// The #SBATCH settings of a sweep's job-array script.
struct SbatchOptions {
  std::string job_name;
  std::size_t cells = 0;         // --array=0-(cells-1)
  std::int64_t max_running = 0;  // %K (0: no limit)
  std::int64_t cpus = 1;
  std::string mem, time, partition, account;
  std::vector<std::string> extra;  // --sbatch-arg values, one #SBATCH line each
};
/// The job-array script (every value checked with check_sbatch_token, the folder's path for
/// control characters: UsageError): each task runs `maxinfo sweep cell DIR $SLURM_ARRAY_TASK_ID`
/// with
/// --threads from SLURM_CPUS_PER_TASK; on USR1 (sent 120 s before the time limit) it passes
/// the signal on, and a cell that stopped at a checkpoint (exit 138) requeues its task.
std::string sbatch_script(const SbatchOptions& o, const std::filesystem::path& maxinfo_binary,
                          const std::filesystem::path& sweep_dir);

/// Slurm's view of a job array's tasks: task id → state (PENDING, RUNNING, ...), from
/// `squeue -h -r -j ID -o %i|%T`; tasks squeue no longer lists are absent. A pending range
/// ("123_[4-7%2]") is expanded. Throws Error naming the command if squeue cannot be run.
std::map<std::size_t, std::string> squeue_array_states(const std::string& job_id);
/// Slurm's state of one finished array task (COMPLETED, FAILED, CANCELLED, TIMEOUT, ...) from
/// `scontrol show job -o ID_TASK`, or "" when Slurm no longer knows it.
std::string scontrol_task_state(const std::string& job_id, std::size_t task);

/// "0-3,5,7-8" for sorted ids (sbatch's --array list).
std::string array_ranges(const std::vector<std::size_t>& ids);

}  // namespace maxinfo::experiments
