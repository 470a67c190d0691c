// `maxinfo sweep plan|run|cell|submit|status|resubmit|collect`: a grid of variants x seeds run
// as one run folder per cell, locally (child processes) or as a Slurm job array, and collected
// into compare's report (docs/sweeps.md).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "experiments/slurm.hpp"
#include "experiments/sweep.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/progress.hpp"
#include "maxinfo/core/signals.hpp"

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

const Experiment& experiment_named(const ExperimentRegistry& registry, const std::string& name) {
  for (const Experiment& e : registry)
    if (e.name == name) return e;
  usage_fail("unknown experiment '" + name + "'");
}

// The experiment a command must run in this process: in the binary without libtorch a deep
// sweep's plan and cells continue in maxinfo-deep (handoff execs, keeping the command line).
const Experiment& runnable(const ExperimentRegistry& registry, const std::string& name) {
  const Experiment& e = experiment_named(registry, name);
  if (e.handoff) e.handoff();
  return e;
}

fs::path self_binary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot locate the maxinfo binary (/proc/self/exe): " + ec.message());
  // maxinfo-deep runs sweeps too, but cells start fastest from maxinfo (no libtorch to load);
  // a deep cell hands itself over.
  const fs::path light = self.parent_path() / "maxinfo";
  return fs::exists(light) ? light : self;
}

std::size_t parse_cell_id(const SweepPlan& plan, const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= 9 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (plan.cells.empty()) usage_fail("cell '" + text + "': the sweep has no cells");
  const std::size_t id =
      digits ? static_cast<std::size_t>(*core::parse_uint64(text)) : plan.cells.size();
  if (id >= plan.cells.size())
    usage_fail("cell '" + text + "': expected an id in [0, " +
               std::to_string(plan.cells.size() - 1) + "] (the sweep has " +
               std::to_string(plan.cells.size()) + " cells)");
  return id;
}

// state/ID.lock, held (flock) while a process runs the cell: a second runner of the same cell is
// refused, and status sees a live runner on this host.
class CellLock {
 public:
  CellLock(const fs::path& dir, std::size_t id) {
    std::error_code ec;
    fs::create_directories(dir / "state", ec);
    if (ec) throw_write_error("to the sweep folder: cannot create", dir / "state", ec.value());
    path_ = dir / "state" / (std::to_string(id) + ".lock");
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw_write_error("the cell's lock", path_, errno);
    // A few tries: cell_locked_elsewhere (status, another sweep run) holds a shared lock for a
    // moment to look, which must not make this runner give the cell up.
    for (int tries = 0; tries < 30 && !held_; ++tries) {
      held_ = ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
      if (!held_) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  CellLock(const CellLock&) = delete;
  CellLock& operator=(const CellLock&) = delete;
  ~CellLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  bool held() const { return held_; }

 private:
  fs::path path_;
  int fd_ = -1;
  bool held_ = false;
};

bool cell_locked_elsewhere(const fs::path& dir, std::size_t id) {
  const fs::path p = dir / "state" / (std::to_string(id) + ".lock");
  if (!fs::exists(p)) return false;
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return busy;
}

fs::path failure_file(const fs::path& dir, std::size_t id) {
  return dir / "state" / (std::to_string(id) + ".failed");
}

// state/ID.failed, reserved while the cell runs: its space is taken when the cell starts, so a
// failure that filled the disk still records why. Written in place and renamed, so a .failed
// file is always whole.
class FailureRecord {
 public:
  static constexpr std::size_t kSize = 4096;
  FailureRecord(const fs::path& dir, std::size_t id)
      : final_(failure_file(dir, id)), reserved_(final_.string() + ".reserved") {
    fd_ = ::open(reserved_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ >= 0 && ::posix_fallocate(fd_, 0, static_cast<off_t>(kSize)) != 0) {
      // no reservation (the disk is full already): the record is written as a plain file
    }
  }
  FailureRecord(const FailureRecord&) = delete;
  FailureRecord& operator=(const FailureRecord&) = delete;
  ~FailureRecord() {
    if (fd_ >= 0) ::close(fd_);
    std::error_code ec;
    fs::remove(reserved_, ec);
  }
  // Records text (cut to kSize bytes) as the cell's failure.
  void write(const std::string& text) {
    const std::string t = text.substr(0, kSize);
    if (fd_ >= 0 && ::pwrite(fd_, t.data(), t.size(), 0) == static_cast<ssize_t>(t.size()) &&
        ::ftruncate(fd_, static_cast<off_t>(t.size())) == 0 && ::close(fd_) == 0) {
      fd_ = -1;
      std::error_code ec;
      fs::rename(reserved_, final_, ec);
      if (!ec) return;
    }
    std::ofstream(final_) << t;
  }

 private:
  fs::path final_, reserved_;
  int fd_ = -1;
};

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

// ---- plan ----------------------------------------------------------------------------------

struct PlanOptions {
  std::string file, out;
  bool force = false, quiet = false;
  std::vector<std::string> command_line;
};

// "40 CPU-seconds", "12 CPU-minutes", "1.1 CPU-hours".
std::string format_cpu_time(double seconds) {
  std::ostringstream s;
  if (seconds < 90) {
    s << std::setprecision(2) << std::max(seconds, 0.01) << " CPU-seconds";
  } else if (seconds < 5400) {
    s << std::setprecision(2) << seconds / 60.0 << " CPU-minutes";
  } else {
    s << std::setprecision(seconds < 36000 ? 2 : 3) << seconds / 3600.0 << " CPU-hours";
  }
  return s.str();
}

int run_plan(const PlanOptions& o, const ExperimentRegistry& registry) {
  SweepSpec spec = read_sweep_file(o.file);
  const Experiment& experiment = runnable(registry, spec.experiment);
  const SweepPlan plan = expand_sweep(std::move(spec), experiment.defaults());
  const std::string text = YAML::Dump(plan_to_yaml(plan)) + "\n";
  const fs::path dir = o.out;
  if (fs::exists(dir / "sweep.yaml") && !o.force) {
    std::ifstream in(dir / "sweep.yaml");
    const std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (old != text) {
      usage_fail("--out " + dir.string() + " holds another sweep (" + read_plan(dir).spec.origin +
                 "); give another --out, or --force to replace it and delete its cells");
    }
    std::size_t done = 0;
    for (const SweepCell& c : plan.cells)
      done += cell_folder_state(dir, c) == CellFolderState::done ? 1 : 0;
    std::cout << "already planned: " << plan.cells.size() << " cells, " << done
              << " done; nothing changed (" << dir.string() << ")\n";
    return 0;
  }
  double cpu_seconds = 0.0;
  bool estimated = static_cast<bool>(experiment.estimate_cpu_seconds);
  if (estimated)
    for (const SweepCell& c : plan.cells)
      cpu_seconds += experiment.estimate_cpu_seconds(cell_config(plan, c, experiment.defaults()));
  core::RunFolder folder = core::RunFolder::create(dir, o.force);
  folder.set_command_line(o.command_line);
  run_in_folder(folder, [&] {
    for (const SweepCell& c : plan.cells) fs::create_directories(folder.path() / c.folder);
    folder.write_text("sweep.yaml", text);
    folder.write_meta({{"command", "sweep plan"},
                       {"complete", true},
                       {"sweep_file", fs::absolute(o.file).string()},
                       {"cells", plan.cells.size()},
                       {"estimated_cpu_hours", estimated ? cpu_seconds / 3600.0 : -1.0}});
  });
  // The old sweep's run state (what sweep run, cell, submit and collect wrote after its plan, so
  // not in its meta.json files) belongs to cells that are gone: a stale failure marker or job id
  // would misreport the new cells.
  if (o.force)
    for (const char* owned : {"logs", "state", "slurm", "report"})
      fs::remove_all(folder.target() / owned);
  std::cout << plan.cells.size() << " cells (" << plan.variants.size() << " variants x "
            << plan.spec.seeds.size() << " seeds) of `maxinfo " << plan.spec.command << "` in "
            << folder.target().string() << "\n";
  if (estimated) {
    std::cout << "estimated CPU time: " << format_cpu_time(cpu_seconds)
              << " (an estimate from rates measured on the 2-core reference machine, "
                 "docs/performance.md; yours may differ)\n";
  }
  if (!o.quiet)
    std::cout << "next: maxinfo sweep run " << folder.target().string()
              << " (here), or maxinfo sweep submit " << folder.target().string() << " (Slurm)\n";
  return 0;
}

// ---- cell ----------------------------------------------------------------------------------

struct CellOptions {
  std::string dir, id;
  std::size_t threads = 0;
  bool threads_given = false, quiet = false;
};

int run_cell(const CellOptions& o, const ExperimentRegistry& registry) {
  const SweepPlan plan = read_plan(o.dir);
  const SweepCell& cell = plan.cells[parse_cell_id(plan, o.id)];
  const fs::path dir = o.dir;
  if (cell_folder_state(dir, cell) == CellFolderState::done) {
    std::cout << "cell " << cell.id << ": complete (" << (dir / cell.folder).string() << ")\n";
    return 0;
  }
  const Experiment& experiment = runnable(registry, plan.spec.experiment);
  CellLock lock(dir, cell.id);
  if (!lock.held())
    throw Error("cell " + std::to_string(cell.id) + " is being run by another process (" +
                (dir / "state" / (std::to_string(cell.id) + ".lock")).string() + " is locked)");
  const std::size_t threads =
      o.threads_given ? o.threads : static_cast<std::size_t>(plan.spec.resources.cpus);
  const std::string label =
      "cell " + std::to_string(cell.id) + "/" + std::to_string(plan.cells.size()) + " (" +
      plan.variants[cell.variant].label + ", seed " + std::to_string(cell.seed) + ")";
  // This attempt's reason, or none: a failure record of an earlier attempt would be shown as
  // this one's if it were killed.
  std::error_code stale;
  fs::remove(failure_file(dir, cell.id), stale);
  FailureRecord record(dir, cell.id);
  try {
    run_cell_here(dir, plan, cell, experiment, {threads, o.quiet, label});
  } catch (const std::exception& e) {
    record.write(std::string(e.what()) + "\n" + core::iso8601_utc_now() + "\n");
    throw;
  }
  std::error_code ec;
  fs::remove(failure_file(dir, cell.id), ec);
  std::cout << "cell " << cell.id << ": done (" << (dir / cell.folder).string() << ")\n";
  return 0;
}

// ---- status --------------------------------------------------------------------------------

enum class CellState { pending, running, done, failed, missing };
const char* state_name(CellState s) {
  switch (s) {
    case CellState::pending:
      return "pending";
    case CellState::running:
      return "running";
    case CellState::done:
      return "done";
    case CellState::failed:
      return "failed";
    case CellState::missing:
      return "missing";
  }
  return "?";
}

nlohmann::json read_jobs(const fs::path& dir) {
  std::ifstream in(dir / "slurm" / "jobs.json");
  if (!in) return nlohmann::json::array();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error((dir / "slurm" / "jobs.json").string() + ": damaged (" + e.what() + ")");
  }
}

struct CellStatus {
  CellState state = CellState::missing;
  std::string job;     // the Slurm job (array) that last held the cell, "" if none
  std::string detail;  // why it failed, where known
};

std::vector<CellStatus> cell_states(const fs::path& dir, const SweepPlan& plan, std::string* note) {
  std::vector<CellStatus> out(plan.cells.size());
  const nlohmann::json jobs = read_jobs(dir);
  std::map<std::size_t, std::string> queue;  // cell -> Slurm state
  const bool have_squeue = !find_on_path("squeue").empty();
  if (!jobs.empty() && !have_squeue && note)
    *note = "squeue is not on PATH: Slurm's pending and running states are unknown here";
  for (const auto& job : jobs) {  // later submissions override earlier ones
    const std::string id = job.at("job_id").get<std::string>();
    for (std::size_t c : job.at("cells").get<std::vector<std::size_t>>())
      if (c < out.size()) out[c].job = id;
    if (!have_squeue) continue;
    try {
      for (const auto& [task, state] : squeue_array_states(id)) queue[task] = state;
    } catch (const Error& e) {
      // status still shows what the folders say; resubmit (no note) must not guess, so it fails
      if (note == nullptr) throw;
      *note = std::string(e.what()) + "; Slurm's pending and running states are unknown here";
    }
  }
  for (const SweepCell& c : plan.cells) {
    CellStatus& s = out[c.id];
    const CellFolderState f = cell_folder_state(dir, c);
    if (f == CellFolderState::done) {
      s.state = CellState::done;
    } else if (auto q = queue.find(c.id); q != queue.end()) {
      const std::string& st = q->second;
      s.state = st == "RUNNING" || st == "COMPLETING" || st == "CONFIGURING" ? CellState::running
                                                                             : CellState::pending;
      if (s.state == CellState::pending && st != "PENDING") s.detail = st;
    } else if (cell_locked_elsewhere(dir, c.id)) {
      s.state = CellState::running;
    } else if (f == CellFolderState::started || fs::exists(failure_file(dir, c.id))) {
      s.state = CellState::failed;
      if (fs::exists(failure_file(dir, c.id))) s.detail = first_line(failure_file(dir, c.id));
      const fs::path result = dir / c.folder / kCellResultFile;
      if (s.detail.empty() && fs::exists(result))
        s.detail = "damaged " + std::string(kCellResultFile) + ": " + cell_result_problem(result);
      if (s.detail.empty() && !s.job.empty() && have_squeue) {
        const std::string st = scontrol_task_state(s.job, c.id);
        s.detail = st.empty() ? "stopped without finishing" : "Slurm: " + st;
      }
      if (s.detail.empty()) s.detail = "stopped without finishing";
    } else {
      s.state = CellState::missing;
    }
  }
  return out;
}

int run_status(const std::string& dir_text, bool all) {
  const fs::path dir = dir_text;
  const SweepPlan plan = read_plan(dir);
  std::string note;
  const std::vector<CellStatus> st = cell_states(dir, plan, &note);
  std::map<CellState, std::size_t> counts;
  for (const CellStatus& s : st) ++counts[s.state];
  std::size_t wv = 7;
  for (const SweepVariant& v : plan.variants) wv = std::max(wv, v.label.size());
  std::cout << "sweep " << dir.string() << ": `maxinfo " << plan.spec.command << "`, "
            << plan.cells.size() << " cells\n";
  std::cout << std::left << std::setw(6) << "cell" << std::setw(9) << "state"
            << std::setw(static_cast<int>(wv) + 2) << "variant" << std::setw(22) << "seed"
            << "slurm job / detail\n";
  std::size_t shown = 0;
  for (const SweepCell& c : plan.cells) {
    const CellStatus& s = st[c.id];
    if (!all && s.state == CellState::done && plan.cells.size() > 20) continue;
    ++shown;
    std::string extra = s.job.empty() ? "" : s.job + "_" + std::to_string(c.id);
    if (!s.detail.empty()) extra += (extra.empty() ? "" : ": ") + s.detail;
    std::cout << std::left << std::setw(6) << c.id << std::setw(9) << state_name(s.state)
              << std::setw(static_cast<int>(wv) + 2) << plan.variants[c.variant].label
              << std::setw(22) << c.seed << extra << "\n";
  }
  if (shown < plan.cells.size())
    std::cout << "(" << plan.cells.size() - shown << " done cells not listed; --all lists them)\n";
  std::cout << "counts:";
  for (CellState s : {CellState::done, CellState::running, CellState::pending, CellState::failed,
                      CellState::missing})
    std::cout << " " << state_name(s) << " " << counts[s];
  std::cout << "\n";
  if (!note.empty()) std::cout << "note: " << note << "\n";
  if (counts[CellState::failed] + counts[CellState::missing] > 0)
    std::cout << "continue: maxinfo sweep resubmit " << dir.string()
              << " (Slurm) or maxinfo sweep run " << dir.string() << " (here)\n";
  return 0;
}

// ---- run (local backend) -------------------------------------------------------------------

struct RunOptions {
  std::string dir;
  std::size_t jobs = 0;
  bool quiet = false;
};

// The local backend's state: the cells still to run, those running here (pid -> cell), those
// another process holds (a second sweep run, a sweep cell, the cells of a killed sweep run:
// waited for, not failed; once it lets go, a done cell counts and any other is run here).
struct LocalSweepRun {
  const RunOptions& o;
  fs::path dir;
  const SweepPlan& plan;
  std::size_t cpus, jobs;
  core::Progress& progress;
  std::string binary = self_binary().string();
  std::deque<std::size_t> queue{};
  std::map<int, std::size_t> children{};  // pid -> cell
  std::vector<std::size_t> elsewhere{}, failed{};
  std::map<std::size_t, int> killed_by{};  // cells ended by a signal: its number
  std::size_t run_elsewhere = 0;
  int stop = 0;

  // Whether cell id has its result.
  bool is_done(std::size_t id) const {
    return cell_folder_state(dir, plan.cells[id]) == CellFolderState::done;
  }
  // Waits for cell id, which another process holds (said once).
  void wait_elsewhere(std::size_t id) {
    if (std::find(elsewhere.begin(), elsewhere.end(), id) != elsewhere.end()) return;
    elsewhere.push_back(id);
    if (!o.quiet)
      std::cerr << "cell " << id << ": running elsewhere (another process holds "
                << (dir / "state" / (std::to_string(id) + ".lock")).string()
                << "); waiting for it\n";
  }
  // Cells another process let go of: counted when done, queued again otherwise.
  void recheck_elsewhere() {
    for (auto it = elsewhere.begin(); stop == 0 && it != elsewhere.end();) {
      if (cell_locked_elsewhere(dir, *it)) {
        ++it;
        continue;
      }
      if (is_done(*it)) {
        ++run_elsewhere;
        progress.advance();
      } else {
        queue.push_front(*it);
      }
      it = elsewhere.erase(it);
    }
  }
  // Starts queued cells up to `jobs` at a time, each a `maxinfo sweep cell` with its own log.
  void start_cells() {
    while (stop == 0 && !queue.empty() && children.size() < jobs) {
      const std::size_t id = queue.front();
      queue.pop_front();
      if (cell_locked_elsewhere(dir, id)) {
        wait_elsewhere(id);
        continue;
      }
      const fs::path log = dir / "logs" / ("cell-" + std::to_string(id) + ".log");
      const int pid = spawn_logged({binary, "sweep", "cell", dir.string(), std::to_string(id),
                                    "--threads", std::to_string(cpus), "--quiet"},
                                   log);
      children[pid] = id;
    }
  }
  // Reaps one ended cell, or sleeps a moment when none has ended.
  void reap_one() {
    int status = 0;
    const pid_t pid = children.empty() ? 0 : ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      // ~100 wakeups per second while cells run here; 10 while only waiting for others
      std::this_thread::sleep_for(std::chrono::milliseconds(children.empty() ? 100 : 10));
      return;
    }
    const auto it = children.find(pid);
    if (it == children.end()) return;
    const std::size_t id = it->second;
    children.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok && stop == 0) {
      // refused because another process took the cell first: its outcome is that process's
      if (is_done(id)) {
        ++run_elsewhere;
      } else if (cell_locked_elsewhere(dir, id)) {
        wait_elsewhere(id);
        return;
      } else {
        failed.push_back(id);
        // a cell killed (SIGKILL, the OOM killer, a crash) recorded no reason of its own
        if (WIFSIGNALED(status)) killed_by[id] = WTERMSIG(status);
      }
    }
    progress.advance();
  }
  // Runs until every cell has ended; a signal to this process is passed on to every running
  // cell (a deep cell checkpoints), and the run stops once they have.
  void run() {
    core::GracefulStop graceful;
    while (!queue.empty() || !children.empty() || !elsewhere.empty()) {
      if (stop == 0 && core::stop_signal() != 0) {
        stop = core::stop_signal();
        for (const auto& [pid, cell] : children) ::kill(pid, stop);
      }
      if (stop != 0 && children.empty()) break;
      recheck_elsewhere();
      start_cells();
      reap_one();
    }
  }
  // The error listing the failed cells with the reason each recorded (state/ID.failed).
  Error failed_cells_error(std::size_t unfinished) const {
    std::vector<std::size_t> ids = failed;
    std::sort(ids.begin(), ids.end());
    std::string list, reasons;
    for (std::size_t id : ids) {
      list += (list.empty() ? "" : ", ") + std::to_string(id);
      // the reason the cell recorded, also when its log could not take it
      const auto killed = killed_by.find(id);
      const std::string why = killed != killed_by.end()
                                  ? "killed by signal " + std::to_string(killed->second)
                                  : first_line(failure_file(dir, id));
      if (!why.empty()) reasons += "\n  cell " + std::to_string(id) + ": " + why;
    }
    return Error(std::to_string(ids.size()) + " of " + std::to_string(unfinished) +
                 " cells failed (" + list + "); their logs: " + (dir / "logs").string() +
                 "/cell-ID.log. Rerun them with maxinfo sweep run " + dir.string() + reasons);
  }
};

int run_local(const RunOptions& o) {
  const fs::path dir = fs::absolute(o.dir);
  const SweepPlan plan = read_plan(dir);
  std::vector<std::size_t> unfinished;
  for (const SweepCell& c : plan.cells)
    if (cell_folder_state(dir, c) != CellFolderState::done) unfinished.push_back(c.id);
  const std::size_t cpus = static_cast<std::size_t>(plan.spec.resources.cpus);
  const std::size_t jobs =
      o.jobs > 0 ? o.jobs : std::max<std::size_t>(1, core::default_threads() / cpus);
  if (!o.quiet)
    std::cerr << plan.cells.size() << " cells, " << plan.cells.size() - unfinished.size()
              << " already done; running " << unfinished.size() << " with " << jobs
              << " at a time (" << cpus << " thread" << (cpus == 1 ? "" : "s") << " each; logs in "
              << (dir / "logs").string() << ")\n";
  {
    std::error_code ec;
    fs::create_directories(dir / "logs", ec);
    if (ec) throw_write_error("to the sweep folder: cannot create", dir / "logs", ec.value());
  }
  core::Progress progress("sweep run", static_cast<std::int64_t>(unfinished.size()), o.quiet);
  LocalSweepRun run{
      .o = o, .dir = dir, .plan = plan, .cpus = cpus, .jobs = jobs, .progress = progress};
  run.queue.assign(unfinished.begin(), unfinished.end());
  run.run();
  progress.finish();
  if (run.stop != 0)
    throw Interrupted("sweep run stopped by signal " + std::to_string(run.stop) +
                          "; the running cells were passed it. Continue with maxinfo sweep run " +
                          dir.string(),
                      run.stop);
  if (!run.failed.empty()) throw run.failed_cells_error(unfinished.size());
  if (!o.quiet)
    std::cout << "all " << plan.cells.size() << " cells done; collect with maxinfo sweep collect "
              << dir.string() << "\n";
  if (!o.quiet && run.run_elsewhere > 0)
    std::cout << "(" << run.run_elsewhere << " of them were run by another process)\n";
  return 0;
}

// ---- submit and resubmit (Slurm) -----------------------------------------------------------

struct SubmitOptions {
  std::string dir, partition, account, time, mem;
  std::int64_t cpus = 0;  // 0: the sweep's resources.cpus
  std::string cpus_text;
  std::int64_t max_running = 0;
  std::string max_running_text;
  std::vector<std::string> sbatch_args;
  bool dry_run = false, force = false;
  bool failed = false, missing = false;  // resubmit
};

std::string need_sbatch() {
  const std::string sbatch = find_on_path("sbatch");
  if (sbatch.empty())
    usage_fail(
        "sbatch is not on PATH: submit from a Slurm login node (Debian: apt-get install "
        "slurm-wlm for the client commands), or run the cells here with maxinfo sweep run DIR");
  return sbatch;
}

// Submits script for cells; records the job in slurm/jobs.json only once sbatch accepted it.
std::string submit_cells(const fs::path& dir, const std::vector<std::size_t>& cells,
                         std::int64_t max_running) {
  const std::string sbatch = need_sbatch();
  std::string array = array_ranges(cells);
  if (max_running > 0) array += "%" + std::to_string(max_running);
  const ProcessResult r = run_capture(
      {sbatch, "--parsable", "--array=" + array, (dir / "slurm" / "sweep.sbatch").string()});
  if (r.exit_code != 0) {
    std::cerr << r.err;
    throw Error("sbatch refused the job array (exit " + std::to_string(r.exit_code) +
                "); nothing was recorded as submitted");
  }
  std::string job = r.out.substr(0, r.out.find_first_of(";\n"));
  if (job.empty() ||
      !std::all_of(job.begin(), job.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw Error("sbatch printed no job id (stdout '" + r.out + "'); nothing was recorded");
  nlohmann::json jobs = read_jobs(dir);
  jobs.push_back({{"job_id", job},
                  {"cells", cells},
                  {"array", array},
                  {"max_running", max_running},
                  {"submitted", core::iso8601_utc_now()}});
  core::AtomicFile f(dir / "slurm" / "jobs.json");
  f.stream() << jobs.dump(2) << "\n";
  f.commit();
  return job;
}

// Writes DIR/slurm/sweep.sbatch (executable) and creates DIR/slurm/logs for the tasks' logs.
void write_job_script(const fs::path& dir, const std::string& script) {
  std::error_code ec;
  fs::create_directories(dir / "slurm" / "logs", ec);
  if (ec)
    throw_write_error("to the sweep folder: cannot create", dir / "slurm" / "logs", ec.value());
  const fs::path file = dir / "slurm" / "sweep.sbatch";
  const int fd = ::open((file.string() + ".tmp").c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error("the job script", file, errno);
  ::close(fd);
  core::AtomicFile f(file);
  f.stream() << script;
  f.commit();
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  if (ec) throw_write_error("the job script", file, ec.value());
}

int run_submit(const SubmitOptions& o) {
  const fs::path dir = fs::absolute(o.dir);
  const SweepPlan plan = read_plan(dir);
  if (!o.dry_run) need_sbatch();
  if (!read_jobs(dir).empty() && !o.force && !o.dry_run)
    usage_fail("sweep " + dir.string() +
               " was submitted already (slurm/jobs.json); use "
               "maxinfo sweep resubmit for failed or missing cells, or --force to submit again");
  SbatchOptions s;
  // the folder's name as one token (a space in it would end --job-name's value)
  s.job_name = "maxinfo-" + dir.filename().string();
  for (char& c : s.job_name)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) c = '_';
  s.cells = plan.cells.size();
  s.max_running = o.max_running;
  s.cpus = o.cpus > 0 ? o.cpus : plan.spec.resources.cpus;
  s.mem = o.mem.empty() ? plan.spec.resources.mem : o.mem;
  s.time = o.time.empty() ? plan.spec.resources.time : o.time;
  s.partition = o.partition;
  s.account = o.account;
  s.extra = o.sbatch_args;
  // every value is checked (one token each) before anything is written
  const std::string script = sbatch_script(s, self_binary(), dir);
  write_job_script(dir, script);
  std::vector<std::size_t> unfinished;
  for (const SweepCell& c : plan.cells)
    if (cell_folder_state(dir, c) != CellFolderState::done) unfinished.push_back(c.id);
  if (o.dry_run && unfinished.empty()) {
    std::cout << "wrote " << (dir / "slurm" / "sweep.sbatch").string()
              << " (not submitted: --dry-run); every cell is done, so there is nothing to submit\n";
    return 0;
  }
  if (o.dry_run) {
    std::cout << "wrote " << (dir / "slurm" / "sweep.sbatch").string() << " (not submitted: "
              << "--dry-run); submit with\n  sbatch --array=" << array_ranges(unfinished)
              << (o.max_running > 0 ? "%" + std::to_string(o.max_running) : "") << " "
              << (dir / "slurm" / "sweep.sbatch").string() << "\n";
    return 0;
  }
  if (unfinished.empty()) {
    std::cout << "every cell is done; nothing to submit\n";
    return 0;
  }
  const std::string job = submit_cells(dir, unfinished, o.max_running);
  std::cout << "submitted job array " << job << ": " << unfinished.size() << " cells ("
            << array_ranges(unfinished) << "); watch with maxinfo sweep status " << dir.string()
            << "\n";
  return 0;
}

int run_resubmit(const SubmitOptions& o) {
  const fs::path dir = fs::absolute(o.dir);
  const SweepPlan plan = read_plan(dir);
  if (!fs::exists(dir / "slurm" / "sweep.sbatch"))
    usage_fail("sweep " + dir.string() +
               " has no slurm/sweep.sbatch: submit it first with "
               "maxinfo sweep submit " +
               dir.string());
  if (!o.dry_run) need_sbatch();
  const bool failed = o.failed || !o.missing, missing = o.missing || !o.failed;
  const std::vector<CellStatus> st = cell_states(dir, plan, nullptr);
  std::vector<std::size_t> cells;
  for (const SweepCell& c : plan.cells)
    if ((failed && st[c.id].state == CellState::failed) ||
        (missing && st[c.id].state == CellState::missing))
      cells.push_back(c.id);
  if (cells.empty()) {
    std::cout << "no "
              << (failed && missing ? "failed or missing"
                  : failed          ? "failed"
                                    : "missing")
              << " cells; nothing to resubmit\n";
    return 0;
  }
  std::int64_t max_running = o.max_running;
  if (max_running == 0) {
    const nlohmann::json jobs = read_jobs(dir);
    if (!jobs.empty()) max_running = jobs.back().value("max_running", std::int64_t{0});
  }
  if (o.dry_run) {
    std::cout << "would resubmit " << cells.size()
              << " cells: sbatch --array=" << array_ranges(cells) << " "
              << (dir / "slurm" / "sweep.sbatch").string() << "\n";
    return 0;
  }
  const std::string job = submit_cells(dir, cells, max_running);
  std::cout << "resubmitted " << cells.size() << " cells (" << array_ranges(cells)
            << ") as job array " << job << "\n";
  return 0;
}

// ---- collect -------------------------------------------------------------------------------

// p made absolute with its symlinks resolved (as far as it exists), without a trailing slash.
fs::path real_path(const fs::path& p) {
  fs::path r = fs::weakly_canonical(fs::absolute(p)).lexically_normal();
  if (!r.has_filename() && r.has_parent_path() && r != r.root_path()) r = r.parent_path();
  return r;
}

// Whether inner is outer or lies below it (both from real_path).
bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

struct CollectOptions {
  std::string dir, out;
  std::vector<std::string> with;
  std::size_t resamples = 2000;
  std::uint64_t bootstrap_seed = 0;
  bool force = false, quiet = false;
  std::vector<std::string> command_line;
};

// A deep sweep's runs are also aggregated across tasks (with the --with sweeps' runs).
std::optional<CollectAggregate> collect_aggregate(const CollectOptions& o, const SweepPlan& plan) {
  if (plan.spec.experiment != "deep") {
    if (!o.with.empty())
      usage_fail("--with: only a deep sweep is aggregated across tasks; '" + o.dir + "' is a " +
                 plan.spec.command + " sweep");
    return std::nullopt;
  }
  CollectAggregate aggregate{{.resamples = o.resamples, .seed = o.bootstrap_seed, .normalize = {}},
                             {}};
  for (const std::string& w : o.with) {
    if (read_plan(w).spec.experiment != "deep")
      usage_fail("--with '" + w + "': expected a deep sweep folder (its runs join the " +
                 "aggregate), got a " + read_plan(w).spec.command + " sweep");
    aggregate.with.emplace_back(w);
  }
  return aggregate;
}

int run_collect(const CollectOptions& o) {
  const fs::path dir = o.dir;
  const SweepPlan plan = read_plan(dir);
  const std::optional<CollectAggregate> aggregate = collect_aggregate(o, plan);
  const fs::path out = o.out.empty() ? dir / "report" : fs::path(o.out);
  // The report never overlaps the sweep: --force replaces the files a report folder lists, and
  // the sweep folder's own list holds cells/ and sweep.yaml. Only DIR/report lies inside.
  if (!o.out.empty()) {
    const fs::path sweep_real = real_path(dir), out_real = real_path(out);
    if (out_real != sweep_real / "report") {
      const char* where = out_real == sweep_real            ? "the sweep folder itself"
                          : is_within(out_real, sweep_real) ? "inside the sweep folder"
                          : is_within(sweep_real, out_real) ? "a folder that holds the sweep"
                                                            : nullptr;
      if (where != nullptr)
        usage_fail("--out '" + o.out + "': expected a folder outside the sweep folder " +
                   dir.string() + " (or its report/), got " + where);
    }
  }
  // A report collect wrote earlier is derived data: collecting again replaces it.
  bool force = o.force;
  if (fs::exists(out / "meta.json")) {
    std::ifstream in(out / "meta.json");
    try {
      force = force || nlohmann::json::parse(in).value("command", "") == "sweep collect";
    } catch (const nlohmann::json::exception&) {
    }
  }
  core::RunFolder report = core::RunFolder::create(out, force);
  report.set_command_line(o.command_line);
  // Marked as collect's report from the start, so an interrupted collect leaves a folder that
  // the next collect replaces and `maxinfo plot` redraws.
  const nlohmann::json incomplete = {
      {"command", "sweep collect"}, {"complete", false}, {"sweep", fs::absolute(dir).string()}};
  CollectSummary sum;
  run_in_folder(report, [&] {
    report.write_meta(incomplete);
    sum = collect_sweep(dir, plan, report, o.quiet, aggregate ? &*aggregate : nullptr);
    report.write_meta({{"command", "sweep collect"},
                       {"complete", true},
                       {"sweep", fs::absolute(dir).string()},
                       {"cells_done", sum.cells_done},
                       {"cells_planned", sum.cells_planned}});
  });
  std::cout << "report: " << report.target().string()
            << " (compare.csv, curves.csv, cells.csv, comparison.png/svg)\n";
  return 0;
}

}  // namespace

namespace {

// `maxinfo sweep plan`.
void add_sweep_plan(CLI::App& sweep, CommandRunner& runner, const ExperimentRegistry& registry,
                    const std::vector<std::string>& command_line) {
  auto o = std::make_shared<PlanOptions>();
  o->command_line = command_line;
  auto* cmd = sweep.add_subcommand(
      "plan", "Expand a sweep file into DIR: sweep.yaml, one folder per cell, a CPU estimate");
  cmd->add_option("FILE", o->file, "Sweep file (YAML)")
      ->required()
      ->check(regular_file_validator("sweep file"));
  cmd->add_option("--out", o->out, "The sweep folder")
      ->required()
      ->check(non_empty_validator("--out", "a folder"));
  cmd->add_flag("--force", o->force, "Replace a sweep folder planned from another file");
  cmd->add_flag("--quiet", o->quiet, "No hints");
  cmd->callback(
      [o, &runner, &registry] { runner = [o, &registry] { return run_plan(*o, registry); }; });
}

// `maxinfo sweep run`.
void add_sweep_run(CLI::App& sweep, CommandRunner& runner, const ExperimentRegistry& /*registry*/,
                   const std::vector<std::string>& /*command_line*/) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = sweep.add_subcommand(
      "run", "Run the cells here as separate processes, N at a time (done cells are skipped)");
  cmd->add_option("DIR", o->dir, "The sweep folder (from sweep plan)")->required();
  cmd->add_option("--jobs,-j", o->jobs,
                  "Cells at a time (default: cores / resources.cpus, at least 1)")
      ->check(CLI::Range(std::size_t{1}, kMaxThreads));
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->callback([o, &runner] { runner = [o] { return run_local(*o); }; });
}

// `maxinfo sweep cell`.
void add_sweep_cell(CLI::App& sweep, CommandRunner& runner, const ExperimentRegistry& registry,
                    const std::vector<std::string>& /*command_line*/) {
  auto o = std::make_shared<CellOptions>();
  auto* cmd = sweep.add_subcommand(
      "cell", "Run one cell in this process (what each Slurm task and sweep run call)");
  cmd->add_option("DIR", o->dir, "The sweep folder")->required();
  cmd->add_option("ID", o->id, "The cell id (0-based, as in sweep status)")->required();
  add_threads_option(*cmd, o->threads, "Worker threads (default: resources.cpus)")
      ->each([o](const std::string&) { o->threads_given = true; });
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->callback(
      [o, &runner, &registry] { runner = [o, &registry] { return run_cell(*o, registry); }; });
}

// `maxinfo sweep submit`.
void add_sweep_submit(CLI::App& sweep, CommandRunner& runner,
                      const ExperimentRegistry& /*registry*/,
                      const std::vector<std::string>& /*command_line*/) {
  auto o = std::make_shared<SubmitOptions>();
  auto* cmd = sweep.add_subcommand(
      "submit", "Write DIR/slurm/sweep.sbatch (a job array, one task per cell) and sbatch it");
  cmd->add_option("DIR", o->dir, "The sweep folder")->required();
  cmd->add_option("--partition", o->partition, "Slurm partition (default: the site's)")
      ->each([](const std::string& v) { check_sbatch_token(v, "--partition"); });
  cmd->add_option("--account", o->account, "Slurm account (default: the site's)")
      ->each([](const std::string& v) { check_sbatch_token(v, "--account"); });
  cmd->add_option("--time", o->time, "Time limit per cell (default: resources.time)")
      ->each([](const std::string& v) { check_slurm_time(v, "--time"); });
  cmd->add_option("--cpus-per-task", o->cpus_text, "CPUs per cell (default: resources.cpus)")
      ->each([o](const std::string& v) { o->cpus = parse_cpus(v, "--cpus-per-task"); });
  cmd->add_option("--mem", o->mem, "Memory per cell, e.g. 4G (default: resources.mem)")
      ->each([](const std::string& v) { check_slurm_memory(v, "--mem"); });
  cmd->add_option("--max-running", o->max_running_text, "At most K cells at once (%K)")
      ->each([o](const std::string& v) { o->max_running = parse_cpus(v, "--max-running"); });
  cmd->add_option("--sbatch-arg", o->sbatch_args,
                  "Another #SBATCH line, e.g. --sbatch-arg=--qos=short (repeatable; one token "
                  "each)")
      ->each([](const std::string& v) { check_sbatch_token(v, "--sbatch-arg"); });
  cmd->add_flag("--dry-run", o->dry_run, "Write the script only");
  cmd->add_flag("--force", o->force, "Submit again although the sweep was submitted");
  cmd->callback([o, &runner] { runner = [o] { return run_submit(*o); }; });
}

// `maxinfo sweep status`.
void add_sweep_status(CLI::App& sweep, CommandRunner& runner,
                      const ExperimentRegistry& /*registry*/,
                      const std::vector<std::string>& /*command_line*/) {
  auto* cmd = sweep.add_subcommand(
      "status", "Cells by state (pending, running, done, failed, missing), with counts");
  auto dir = std::make_shared<std::string>();
  auto all = std::make_shared<bool>(false);
  cmd->add_option("DIR", *dir, "The sweep folder")->required();
  cmd->add_flag("--all", *all, "List done cells too (listed anyway up to 20 cells)");
  cmd->callback([dir, all, &runner] { runner = [dir, all] { return run_status(*dir, *all); }; });
}

// `maxinfo sweep resubmit`.
void add_sweep_resubmit(CLI::App& sweep, CommandRunner& runner,
                        const ExperimentRegistry& /*registry*/,
                        const std::vector<std::string>& /*command_line*/) {
  auto o = std::make_shared<SubmitOptions>();
  auto* cmd = sweep.add_subcommand("resubmit",
                                   "Submit the failed and/or missing cells again (default: both)");
  cmd->add_option("DIR", o->dir, "The sweep folder")->required();
  cmd->add_flag("--failed", o->failed, "Only the failed cells");
  cmd->add_flag("--missing", o->missing, "Only the missing cells (never started)");
  cmd->add_option("--max-running", o->max_running_text, "At most K at once (default: as submitted)")
      ->each([o](const std::string& v) { o->max_running = parse_cpus(v, "--max-running"); });
  cmd->add_flag("--dry-run", o->dry_run, "Say what would be submitted");
  cmd->callback([o, &runner] { runner = [o] { return run_resubmit(*o); }; });
}

// `maxinfo sweep collect`.
void add_sweep_collect(CLI::App& sweep, CommandRunner& runner,
                       const ExperimentRegistry& /*registry*/,
                       const std::vector<std::string>& command_line) {
  auto o = std::make_shared<CollectOptions>();
  o->command_line = command_line;
  auto* cmd = sweep.add_subcommand(
      "collect", "Pool the done cells into compare's report (works on a partial sweep)");
  cmd->add_option("DIR", o->dir, "The sweep folder")->required();
  cmd->add_option("--out", o->out, "Report folder (default: DIR/report)")
      ->check(non_empty_validator("--out", "a folder"));
  cmd->add_flag("--force", o->force, "Overwrite a non-empty --out that is a run folder");
  cmd->add_flag("--quiet", o->quiet, "No ranking table");
  cmd->add_option("--with", o->with,
                  "Another deep sweep folder whose runs join the aggregate across tasks "
                  "(repeatable; the per-variant tables stay DIR's)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--bootstrap", o->resamples,
                  "Resamples of the aggregate's stratified bootstrap intervals")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->default_val(2000);
  cmd->add_option("--bootstrap-seed", o->bootstrap_seed, "Seed of the aggregate's bootstrap")
      ->default_val(0);
  cmd->callback([o, &runner] { runner = [o] { return run_collect(*o); }; });
}

}  // namespace

void add_sweep_command(CLI::App& app, CommandRunner& runner, const ExperimentRegistry& registry,
                       const std::vector<std::string>& command_line) {
  auto* sweep = app.add_subcommand(
      "sweep", "Grids of variants x seeds as one run folder per cell, here or on Slurm");
  sweep->require_subcommand(1);
  sweep->footer(
      "A sweep file names the experiment (command: bandit | tabular run | deep train), its base\n"
      "config (config: FILE and/or base: {...}), the grid (vary: {KEY: [V1, V2]}, zip: for paired\n"
      "lists), the seeds (seeds: [0, 1, 2] or replicates: N) and per-cell resources ({cpus, mem,\n"
      "time}). Each (variant, seed) cell is an ordinary run folder, equal to the direct run.\n"
      "Ready files: experiments/sweeps/. Docs: docs/sweeps.md\n"
      "  maxinfo sweep plan experiments/sweeps/smoke.yaml --out runs/smoke\n"
      "  maxinfo sweep run runs/smoke            # here, --jobs N at a time\n"
      "  maxinfo sweep submit runs/smoke --partition gpu --time 02:00:00   # Slurm job array\n"
      "  maxinfo sweep status runs/smoke; maxinfo sweep collect runs/smoke");
  add_sweep_plan(*sweep, runner, registry, command_line);
  add_sweep_run(*sweep, runner, registry, command_line);
  add_sweep_cell(*sweep, runner, registry, command_line);
  add_sweep_submit(*sweep, runner, registry, command_line);
  add_sweep_status(*sweep, runner, registry, command_line);
  add_sweep_resubmit(*sweep, runner, registry, command_line);
  add_sweep_collect(*sweep, runner, registry, command_line);
}

}  // namespace maxinfo::experiments
