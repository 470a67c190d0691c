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
// Contract: no partial file is ever left under a result's name, and an existing folder is
// replaced only with force and only once the new run succeeded (RunFolderTest.*,
// CliReliability.ForceReplacesOnlyTheRunsOwnFilesAndOnlyAfterTheNewRunSucceeded).
class RunFolder {
 public:
  // Creates dir (and parents). A non-empty existing folder is refused unless force; with force
  // it must be a maxinfo run folder (a meta.json naming a command), and the new run is written
  // to a sibling staging folder that commit() moves into dir, so the old results are replaced
  // only once the new run has succeeded. A symlink to nothing is refused (nothing is created at
  // its target). `claimed`: the caller has just created dir, empty, for this run (so created()
  // is true although dir existed). Starts the run clock.
  static RunFolder create(const std::filesystem::path& dir, bool force, bool claimed = false);
  // Opens an existing folder (for resume or replot); a missing one throws UsageError.
  static RunFolder open_existing(const std::filesystem::path& dir);

  // The folder the run writes to (the staging folder of a forced run until commit()).
  const std::filesystem::path& path() const { return path_; }
  // The folder the results end up in (path() once committed).
  const std::filesystem::path& target() const { return target_; }
  // Whether the run is writing to a staging folder beside an existing run it will replace.
  bool staged() const { return path_ != target_; }
  // Whether this run made path() (false for an empty folder that existed before: a failed run
  // may empty that one, but not remove it).
  bool created() const { return created_; }
  // Moves a staged run into target(): files of the old run (its meta.json "files") that the
  // new run does not write are removed, the new ones renamed over the old, meta.json last;
  // files that no maxinfo run wrote stay. A no-op when not staged.
  void commit();
  // Restarts the clock whose start, end and wall time write_meta records.
  void start_clock();
  // Records the command line in meta.json.
  void set_command_line(std::vector<std::string> args) { command_line_ = std::move(args); }
  // Writes path()/name atomically (name.tmp, flush, rename); name is relative, without "..".
  void write_text(const std::string& name, const std::string& content) const;
  // Writes meta.json: {version, git_commit, command_line (if set), start_time, end_time,
  // wall_time_s, threads, seeds, host, complete: false, files}, then the keys of `extra` (which
  // win on clashes). `files` lists the folder's entries (top level, meta.json and *.tmp aside):
  // what --force may remove later.
  void write_meta(const nlohmann::json& extra) const;

 private:
  RunFolder(std::filesystem::path dir, std::filesystem::path target, bool created);

  std::filesystem::path path_;
  std::filesystem::path target_;
  bool created_ = true;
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
  int signal_slot_ = -1;  // the temporary's slot in core/signals (removed if a signal ends us)
};

// Why a write to file failed, for messages: strerror(err) when err != 0, else what its
// filesystem suggests ("No space left on device", "Read-only file system"), else "write error".
std::string write_error_reason(const std::filesystem::path& file, int err);

// Whether dir holds a maxinfo run: a meta.json that parses and names the command that wrote it.
bool is_run_folder(const std::filesystem::path& dir);
// The top-level entries a run folder's meta.json lists as its own ("files"); empty if none.
std::vector<std::string> run_folder_files(const std::filesystem::path& dir);
// Whether any finished CSV (not *.csv.tmp) lies in dir or below it.
bool has_finished_csv(const std::filesystem::path& dir);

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
