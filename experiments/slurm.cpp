// Child processes and Slurm's standard commands (experiments/slurm.hpp).
#include "experiments/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "maxinfo/core/error.hpp"

extern char** environ;

namespace maxinfo::experiments {
namespace fs = std::filesystem;
namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string find_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p.string();
  }
  return "";
}

ProcessResult run_capture(const std::vector<std::string>& argv) {
  ProcessResult r;
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0)
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  pid_t pid = 0;
  std::vector<char*> args = c_argv(argv);
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    r.exit_code = 127;
    r.err = "cannot run " + argv[0] + ": " + std::strerror(rc);
    return r;
  }
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = exit_code_of(status);
  return r;
}

void throw_write_error(const std::string& what, const fs::path& path, int err) {
  const std::string msg = "cannot write " + what + " " + path.string() + ": " + std::strerror(err);
  if (err == EROFS || err == EACCES || err == EPERM) throw UsageError(msg);
  throw Error(msg);
}

const std::string& check_sbatch_token(const std::string& value, const std::string& where,
                                      bool allow_empty) {
  if (value.empty() && allow_empty) return value;
  for (char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f)
      usage_fail(where + " = '" + value +
                 "': expected one token (no space, tab, line break or other control "
                 "character), got " +
                 (c == '\n'  ? "a line break"
                  : c == ' ' ? "a space"
                             : "a control character"));
  }
  if (value.empty()) usage_fail(where + " = '': expected one token, got an empty value");
  return value;
}

int spawn_logged(const std::vector<std::string>& argv, const fs::path& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw_write_error("the log", log, errno);
  // Room for the child's last words: space past the end is taken now, while there is some, so
  // an error that a full disk caused still reaches the log (best effort: not every filesystem
  // can reserve).
  struct stat st {};
  if (::fstat(fd, &st) == 0 && ::fallocate(fd, FALLOC_FL_KEEP_SIZE, st.st_size, 64 * 1024) != 0) {
    // no reservation: the log still works until the disk is full
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd, 1);
  posix_spawn_file_actions_adddup2(&fa, fd, 2);
  // Its own process group: a terminal's Ctrl-C reaches only the parent, which passes it on
  // once (a second SIGINT would end a deep cell before its checkpoint).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  std::vector<char*> args = c_argv(argv);
  const int rc = posix_spawn(&pid, args[0], &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(fd);
  if (rc != 0) throw Error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

namespace {

// An #SBATCH value as sbatch reads it: sbatch splits those lines at whitespace, except inside
// double quotes, where \" and \\ stand for themselves. Plain values stay as they are.
std::string sbatch_value(const std::string& v) {
  if (v.find_first_of(" \t\"\\") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string sbatch_script(const SbatchOptions& o, const fs::path& maxinfo_binary,
                          const fs::path& sweep_dir) {
  check_sbatch_token(o.job_name, "the job name (maxinfo- and the sweep folder's name)");
  check_sbatch_token(o.mem, "--mem", true);
  check_sbatch_token(o.time, "--time", true);
  check_sbatch_token(o.partition, "--partition", true);
  check_sbatch_token(o.account, "--account", true);
  for (const std::string& e : o.extra) check_sbatch_token(e, "--sbatch-arg");
  for (const fs::path& p : {sweep_dir, maxinfo_binary})
    for (char c : p.string())
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        usage_fail("the path '" + p.string() +
                   "' holds a line break or another control character, which a job script "
                   "cannot hold safely; rename the folder");
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# maxinfo sweep: one array task per cell (cell id = SLURM_ARRAY_TASK_ID); written by\n"
    << "# `maxinfo sweep submit`, safe to edit. Resubmit chosen cells with\n"
    << "#   sbatch --array=3,7 " << (sweep_dir / "slurm" / "sweep.sbatch").string() << "\n"
    << "#SBATCH --job-name=" << o.job_name << "\n"
    << "#SBATCH --array=0-" << (o.cells == 0 ? 0 : o.cells - 1);
  if (o.max_running > 0) s << "%" << o.max_running;
  s << "\n"
    << "#SBATCH --output=" << sbatch_value((sweep_dir / "slurm" / "logs" / "%A_%a.out").string())
    << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --cpus-per-task=" << o.cpus << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  s << "# USR1 two minutes before the time limit: the cell checkpoints and the task requeues\n"
    << "#SBATCH --signal=B:USR1@120\n"
    << "#SBATCH --requeue\n";
  for (const std::string& e : o.extra) s << "#SBATCH " << e << "\n";
  s << "set -u\n"
    << "cell=\"${SLURM_ARRAY_TASK_ID:?not a job-array task}\"\n"
    << "echo \"maxinfo sweep cell $cell on $(hostname), job ${SLURM_JOB_ID:-?}, "
       "restart ${SLURM_RESTART_COUNT:-0}\"\n"
    << shell_quote(maxinfo_binary.string()) << " sweep cell " << shell_quote(sweep_dir.string())
    << " \"$cell\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" &\n"
    << "pid=$!\n"
    << "# Slurm signals this shell; the cell stops at its next safe point (a deep cell\n"
    << "# checkpoints), then the task goes back to the queue and resumes there.\n"
    << "forward() { kill -\"$1\" \"$pid\" 2>/dev/null; }\n"
    << "trap 'forward USR1' USR1  # scancel's TERM reaches the cell itself\n"
    << "while true; do\n"
    << "  wait \"$pid\"; rc=$?\n"
    << "  kill -0 \"$pid\" 2>/dev/null || break  # wait returns early when a trap runs\n"
    << "done\n"
    << "if [ \"$rc\" -eq 138 ]; then  # 128 + SIGUSR1: stopped at a checkpoint before the limit\n"
    << "  echo \"cell $cell stopped at a checkpoint (exit $rc); requeueing\"\n"
    << "  # this task only: SLURM_JOB_ID of the array's last task names the whole array\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "fi\n"
    << "exit \"$rc\"\n";
  return s.str();
}

std::map<std::size_t, std::string> squeue_array_states(const std::string& job_id) {
  std::map<std::size_t, std::string> states;
  const ProcessResult r = run_capture({"squeue", "-h", "-r", "-j", job_id, "-o", "%i|%T"});
  if (r.exit_code == 127) throw Error("cannot run squeue: " + r.err);
  if (r.exit_code != 0) {
    // A job Slurm has forgotten is "Invalid job id": nothing of it is queued any more.
    if (r.err.find("Invalid job id") != std::string::npos) return states;
    throw Error("squeue -j " + job_id + " failed (exit " + std::to_string(r.exit_code) +
                "): " + r.err);
  }
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto bar = line.find('|');
    const auto us = line.find('_');
    if (bar == std::string::npos || us == std::string::npos || us > bar) continue;
    const std::string task = line.substr(us + 1, bar - us - 1);
    const std::string state = line.substr(bar + 1);
    if (!task.empty() && task.front() == '[') {
      // a pending range: [4-7%2] or [1,3,5-6]
      std::string body = task.substr(1, task.find_first_of("%]") - 1);
      std::stringstream parts(body);
      std::string part;
      while (std::getline(parts, part, ',')) {
        const auto dash = part.find('-');
        try {
          const std::size_t lo = std::stoul(part.substr(0, dash));
          const std::size_t hi = dash == std::string::npos ? lo : std::stoul(part.substr(dash + 1));
          for (std::size_t t = lo; t <= hi; ++t) states[t] = state;
        } catch (const std::exception&) {
        }
      }
    } else {
      try {
        states[std::stoul(task)] = state;
      } catch (const std::exception&) {
      }
    }
  }
  return states;
}

std::string scontrol_task_state(const std::string& job_id, std::size_t task) {
  const ProcessResult r =
      run_capture({"scontrol", "show", "job", "-o", job_id + "_" + std::to_string(task)});
  if (r.exit_code != 0) return "";
  const auto at = r.out.find("JobState=");
  if (at == std::string::npos) return "";
  const auto end = r.out.find_first_of(" \n", at);
  return r.out.substr(at + 9, end == std::string::npos ? std::string::npos : end - at - 9);
}

std::string array_ranges(const std::vector<std::size_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(ids[i]);
    if (j > i) out += "-" + std::to_string(ids[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace maxinfo::experiments
