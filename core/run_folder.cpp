#include "maxinfo/core/run_folder.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/signals.hpp"

#ifndef MAXINFO_VERSION
#define MAXINFO_VERSION "unknown"
#endif
#ifndef MAXINFO_GIT_COMMIT
#define MAXINFO_GIT_COMMIT "unknown"
#endif

namespace maxinfo::core {

namespace fs = std::filesystem;

namespace {

fs::path tmp_name(const fs::path& p) {
  fs::path t = p;
  t += ".tmp";
  return t;
}

void rename_or_fail(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    fail("cannot rename '" + from.string() + "' to '" + to.string() + "': " + ec.message());
  }
}

// The reason a buffered write most likely failed when the stream kept no errno: a full
// filesystem or a read-only one; 0 when neither.
int likely_write_errno(const fs::path& file) {
  struct statvfs st {};
  if (::statvfs(file.parent_path().empty() ? "." : file.parent_path().c_str(), &st) != 0) return 0;
  if (st.f_flag & ST_RDONLY) return EROFS;
  if (st.f_bavail == 0) return ENOSPC;
  return 0;
}

}  // namespace

RunFolder::RunFolder(fs::path dir, fs::path target, bool created)
    : path_(std::move(dir)), target_(std::move(target)), created_(created) {
  start_clock();
}

namespace {

// The sibling a forced run writes to before it replaces dir: beside dir's real location (so
// the final renames stay on one filesystem), named after it and this process.
fs::path staging_path(const fs::path& dir) {
  const fs::path real = fs::weakly_canonical(dir);
  return real.parent_path() /
         ("." + real.filename().string() + ".maxinfo-new-" + std::to_string(::getpid()));
}

// A name from meta.json's "files" that stays inside the folder.
bool is_plain_entry(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos;
}

nlohmann::json read_meta(const fs::path& dir) {
  std::ifstream in(dir / "meta.json");
  if (!in) return nlohmann::json();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nlohmann::json();
  }
}

}  // namespace

RunFolder RunFolder::create(const fs::path& dir, bool force, bool claimed) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);  // follows a symlink to its target
  if (!fs::exists(status) && fs::is_symlink(fs::symlink_status(dir, ec))) {
    throw UsageError("output path '" + dir.string() + "' is a symlink to '" +
                     fs::read_symlink(dir, ec).string() +
                     "', which does not exist; create the folder it points to, or pick another "
                     "--out");
  }
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) {
      throw UsageError("output path '" + dir.string() + "' exists and is not a folder");
    }
    if (!fs::is_empty(dir, ec)) {
      if (!force) {
        throw UsageError("output folder '" + dir.string() +
                         "' is not empty; pass --force to overwrite");
      }
      if (fs::weakly_canonical(dir) == fs::weakly_canonical(dir).root_path()) {
        throw UsageError("refusing to clear '" + dir.string() + "': it is a filesystem root");
      }
      if (!is_run_folder(dir)) {
        throw UsageError("--force: '" + dir.string() +
                         "' is not a maxinfo run folder (no meta.json naming the command that "
                         "wrote it); --force replaces only a run's own files, so remove the "
                         "folder yourself or pick another --out");
      }
      const fs::path stage = staging_path(dir);
      fs::remove_all(stage, ec);  // a leftover of this pid's own earlier attempt
      fs::create_directories(stage, ec);
      if (ec) {
        throw UsageError("cannot create the staging folder '" + stage.string() + "' beside '" +
                         dir.string() + "': " + ec.message());
      }
      return RunFolder(stage, dir, true);
    }
    return RunFolder(dir, dir, claimed);  // an empty folder: the run writes into it
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("cannot create output folder '" + dir.string() + "': " + ec.message());
  return RunFolder(dir, dir, true);
}

RunFolder RunFolder::open_existing(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw UsageError("run folder '" + dir.string() + "' does not exist or is not a folder");
  }
  return RunFolder(dir, dir, false);
}

void RunFolder::commit() {
  if (!staged()) return;
  std::vector<std::string> fresh;
  for (const auto& e : fs::directory_iterator(path_)) {
    const std::string name = e.path().filename().string();
    if (name != "meta.json") fresh.push_back(name);
  }
  const std::vector<std::string> old = run_folder_files(target_);
  // First mark the old folder as mid-replacement, listing both runs' files, so a kill during
  // the renames leaves a folder that says it is incomplete and that --force can still clear.
  nlohmann::json marker = read_meta(target_);
  if (!marker.is_object()) marker = nlohmann::json::object();
  std::vector<std::string> both = old;
  both.insert(both.end(), fresh.begin(), fresh.end());
  marker["complete"] = false;
  marker["files"] = both;
  {
    AtomicFile f(target_ / "meta.json");
    f.stream() << marker.dump(2) << "\n";
    f.commit();
  }
  std::error_code ec;
  for (const std::string& name : old) {
    if (!is_plain_entry(name) || name == "meta.json") continue;
    if (std::find(fresh.begin(), fresh.end(), name) != fresh.end()) continue;
    fs::remove_all(target_ / name, ec);
    if (ec) fail("cannot remove '" + (target_ / name).string() + "': " + ec.message());
  }
  // Temporaries a killed earlier run left under the name of one of the runs' files go too.
  for (const auto& e : fs::directory_iterator(target_, ec)) {
    if (e.path().extension() != ".tmp") continue;
    const std::string stem = e.path().stem().string();
    if (std::find(both.begin(), both.end(), stem) != both.end() || stem == "meta.json")
      fs::remove(e.path(), ec);
  }
  for (const std::string& name : fresh) {
    const fs::path to = target_ / name;
    if (fs::is_directory(fs::symlink_status(to, ec))) fs::remove_all(to, ec);
    rename_or_fail(path_ / name, to);
  }
  if (fs::exists(path_ / "meta.json")) rename_or_fail(path_ / "meta.json", target_ / "meta.json");
  fs::remove(path_, ec);
  path_ = target_;
}

void RunFolder::start_clock() {
  start_wall_ = std::chrono::system_clock::now();
  start_steady_ = std::chrono::steady_clock::now();
}

void RunFolder::write_text(const std::string& name, const std::string& content) const {
  const fs::path rel(name);
  if (name.empty() || rel.is_absolute()) fail("write_text: '" + name + "' is not a relative name");
  for (const auto& part : rel) {
    if (part == "..") fail("write_text: '" + name + "' leaves the run folder");
  }
  const fs::path final_path = path_ / rel;
  if (rel.has_parent_path()) fs::create_directories(final_path.parent_path());
  AtomicFile file(final_path);
  file.stream() << content;
  file.commit();
}

void RunFolder::write_meta(const nlohmann::json& extra) const {
  const auto end_wall = std::chrono::system_clock::now();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_steady_).count();
  nlohmann::json meta = {
      {"version", version()},
      {"git_commit", git_commit()},
      {"start_time", iso8601_utc(start_wall_)},
      {"end_time", iso8601_utc(end_wall)},
      {"wall_time_s", wall_s},
      {"threads", default_threads()},
      {"seeds", nlohmann::json::object()},
      {"host", host_name()},
  };
  if (!command_line_.empty()) meta["command_line"] = command_line_;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path_)) {
    const std::string name = e.path().filename().string();
    if (name != "meta.json" && e.path().extension() != ".tmp") files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  meta["files"] = files;
  if (!extra.is_null()) {
    if (!extra.is_object()) fail("write_meta: extra must be a JSON object");
    meta.update(extra);
  }
  write_text("meta.json", meta.dump(2) + "\n");
}

AtomicFile::AtomicFile(fs::path final_path)
    : final_path_(std::move(final_path)), tmp_path_(tmp_name(final_path_)) {
  // Registered before it exists, so a signal between open and registration cannot miss it.
  signal_slot_ = register_temporary(tmp_path_);
  out_.open(tmp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    unregister_temporary(signal_slot_);
    fail("cannot write '" + tmp_path_.string() + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  unregister_temporary(signal_slot_);
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_path_, ec);  // best effort: a destructor must not throw
}

void AtomicFile::commit() {
  if (committed_) fail("AtomicFile: '" + final_path_.string() + "' committed twice");
  errno = 0;
  out_.flush();
  bool ok = out_.good();
  int err = errno;
  out_.close();
  if (ok && out_.fail()) {
    ok = false;
    err = errno;
  }
  if (!ok) {
    const std::string reason = write_error_reason(tmp_path_, err);  // before space is freed
    std::error_code ec;
    fs::remove(tmp_path_, ec);
    fail("cannot write '" + final_path_.string() + "': " + reason + "; nothing was replaced");
  }
  rename_or_fail(tmp_path_, final_path_);
  unregister_temporary(signal_slot_);
  signal_slot_ = -1;
  committed_ = true;
}

std::string write_error_reason(const fs::path& file, int err) {
  if (err == 0) err = likely_write_errno(file);
  return err != 0 ? std::strerror(err) : "write error";
}

bool is_run_folder(const fs::path& dir) {
  const nlohmann::json meta = read_meta(dir);
  return meta.is_object() && meta.contains("command") && meta["command"].is_string();
}

std::vector<std::string> run_folder_files(const fs::path& dir) {
  const nlohmann::json meta = read_meta(dir);
  std::vector<std::string> files;
  if (!meta.is_object() || !meta.contains("files") || !meta["files"].is_array()) return files;
  for (const auto& f : meta["files"])
    if (f.is_string() && is_plain_entry(f.get<std::string>()))
      files.push_back(f.get<std::string>());
  return files;
}

bool has_finished_csv(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->path().extension() == ".csv" && it->is_regular_file(ec)) return true;
  }
  return false;
}

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  std::array<char, 32> buf{};
  const std::size_t n = std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return std::string(buf.data(), n);
}

std::string iso8601_utc_now() {
  return iso8601_utc(std::chrono::system_clock::now());
}

std::string version() {
  return MAXINFO_VERSION;
}

std::string git_commit() {
  return MAXINFO_GIT_COMMIT;
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return std::string(buf.data());
}

}  // namespace maxinfo::core
