#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace maxinfo::core {

// A run's results folder. Every file is written under a temporary name and renamed, so an
// interrupted run never leaves a truncated result behind.
class RunFolder {
 public:
  // Creates dir (and parents). A non-empty existing folder is refused unless force, which
  // first removes its contents. Starts the run clock.
  static RunFolder create(const std::filesystem::path& dir, bool force);
  // Opens an existing folder (for resume or replot); a missing one throws UsageError.
  static RunFolder open_existing(const std::filesystem::path& dir);

  // The folder.
  const std::filesystem::path& path() const { return path_; }
  // Restarts the clock whose start, end and wall time write_meta records.
  void start_clock();
  // Records the command line in meta.json.
  void set_command_line(std::vector<std::string> args) { command_line_ = std::move(args); }
  // Writes path()/name atomically (name.tmp, flush, rename); name is relative, without "..".
  void write_text(const std::string& name, const std::string& content) const;
  // Writes meta.json: {version, git_commit, command_line (if set), start_time, end_time,
  // wall_time_s, threads, seeds, host}, then the keys of `extra` (which win on clashes).
  void write_meta(const nlohmann::json& extra) const;

 private:
  explicit RunFolder(std::filesystem::path dir);

  std::filesystem::path path_;
  std::vector<std::string> command_line_;
  std::chrono::system_clock::time_point start_wall_;
  std::chrono::steady_clock::time_point start_steady_;
};

// A file that appears under its final name only once complete: it is written to NAME.tmp and
// renamed by commit(); destroyed without commit(), it removes the temporary.
class AtomicFile {
 public:
  // Opens final_path + ".tmp" for writing; failure throws Error.
  explicit AtomicFile(std::filesystem::path final_path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary unless committed.
  ~AtomicFile();
  // The stream to write to.
  std::ostream& stream() { return out_; }
  // Flushes, closes and renames to the final name; a write error throws Error.
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// A UTC time as ISO 8601 with second resolution, e.g. "2024-05-01T12:34:56Z".
std::string iso8601_utc(std::chrono::system_clock::time_point t);
// The current UTC time as ISO 8601.
std::string iso8601_utc_now();
// The project version this binary was built from.
std::string version();
// The git commit this binary was built from ("unknown" outside a checkout).
std::string git_commit();
// This machine's host name, recorded so timings can be traced to a machine.
std::string host_name();

}  // namespace maxinfo::core
