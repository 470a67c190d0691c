#include "core/run_folder.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

#include "core/error.hpp"
#include "core/parallel.hpp"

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

}  // namespace

RunFolder::RunFolder(fs::path dir) : path_(std::move(dir)) {
  start_clock();
}

RunFolder RunFolder::create(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw UsageError("output path '" + dir.string() + "' exists and is not a folder");
    }
    if (!fs::is_empty(dir, ec)) {
      if (!force) {
        throw UsageError("output folder '" + dir.string() +
                         "' is not empty; pass --force to overwrite");
      }
      // Guard against the one mistake --force must never turn into a disaster.
      if (fs::weakly_canonical(dir) == fs::weakly_canonical(dir).root_path()) {
        throw UsageError("refusing to clear '" + dir.string() + "': it is a filesystem root");
      }
      for (const auto& entry : fs::directory_iterator(dir)) {
        fs::remove_all(entry.path(), ec);
        if (ec) fail("cannot remove '" + entry.path().string() + "': " + ec.message());
      }
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("cannot create output folder '" + dir.string() + "': " + ec.message());
  return RunFolder(dir);
}

RunFolder RunFolder::open_existing(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw UsageError("run folder '" + dir.string() + "' does not exist or is not a folder");
  }
  return RunFolder(dir);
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
  if (!extra.is_null()) {
    if (!extra.is_object()) fail("write_meta: extra must be a JSON object");
    meta.update(extra);
  }
  write_text("meta.json", meta.dump(2) + "\n");
}

AtomicFile::AtomicFile(fs::path final_path)
    : final_path_(std::move(final_path)), tmp_path_(tmp_name(final_path_)) {
  out_.open(tmp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) fail("cannot write '" + tmp_path_.string() + "': " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_path_, ec);  // best effort: a destructor must not throw
}

void AtomicFile::commit() {
  if (committed_) fail("AtomicFile: '" + final_path_.string() + "' committed twice");
  out_.flush();
  const bool ok = out_.good();
  out_.close();
  if (!ok || out_.fail()) {
    std::error_code ec;
    fs::remove(tmp_path_, ec);
    fail("error writing '" + tmp_path_.string() + "'");
  }
  rename_or_fail(tmp_path_, final_path_);
  committed_ = true;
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
