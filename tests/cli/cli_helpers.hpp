// Running the maxinfo binary from tests: exit code and captured output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace maxinfo::testing {

// A small `maxinfo bandit` run (T = 100, 3 replicates, 60 arms) that tests extend with flags.
inline const std::string kSmallBandit = "bandit --quiet -T 100 -R 3 --set arms.count=60 ";

struct CommandOutput {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs a shell command line and captures its output (stdout and stderr) and exit code.
inline CommandOutput run_shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CommandOutput out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.output.append(buf, n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

/// Runs `ENV maxinfo ARGS` through the shell (ENV: e.g. "PATH=/x", may be empty) and captures
/// its output and exit code.
inline CommandOutput run_maxinfo_env(const std::string& env, const std::string& args) {
  return run_shell(env + " " + std::string(MAXINFO_BINARY) + " " + args);
}

/// Runs `maxinfo ARGS` through the shell and captures its output and exit code.
inline CommandOutput run_maxinfo(const std::string& args) {
  return run_maxinfo_env("", args);
}

/// A fresh empty folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("maxinfo-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child = "") const {
    return (child.empty() ? path_ : path_ / child).string();
  }

 private:
  std::filesystem::path path_;
};

/// The whole text of a file.
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The pid a background command wrote to pid_file (`... & echo $! > FILE`), waiting up to 2 s
/// for it; 0 if none came.
inline pid_t read_pid(const std::filesystem::path& pid_file) {
  pid_t pid = 0;
  for (int i = 0; i < 200 && pid == 0; ++i) {
    std::ifstream(pid_file) >> pid;
    if (pid == 0) ::usleep(10000);
  }
  return pid;
}

/// A run folder's meta.json, or an empty object when it has none.
inline nlohmann::json meta_of(const std::filesystem::path& dir) {
  std::ifstream in(dir / "meta.json");
  return in ? nlohmann::json::parse(in) : nlohmann::json::object();
}

}  // namespace maxinfo::testing
