// Shared by the fuzz targets: a per-process scratch folder for readers that take a path, the
// split of one input into parts, and the duplicate-key oracle.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace maxinfo::fuzz {

// A scratch folder of this process, removed at exit: $TMPDIR/maxinfo-fuzz-PID.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("maxinfo-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return d;
  }();
  return dir;
}

// Writes `text` to scratch_dir()/name (replacing it) and returns the path.
inline std::filesystem::path write_scratch(const std::string& name, std::string_view text) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", p.c_str());
    std::abort();
  }
  return p;
}

// Splits the input at the first line that is exactly `marker` (without its line break):
// {before, after}; after is empty when there is no such line.
inline std::pair<std::string_view, std::string_view> split_at_line(std::string_view text,
                                                                   std::string_view marker) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::size_t end = eol == std::string_view::npos ? text.size() : eol;
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line == marker) {
      const std::size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
      return {text.substr(0, pos), text.substr(next)};
    }
    if (eol == std::string_view::npos) break;
    pos = eol + 1;
  }
  return {text, {}};
}

// The lines of `text` (without line breaks; a trailing \r is dropped; empty lines skipped).
inline std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string line(text.substr(pos, eol - pos));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) out.push_back(std::move(line));
    pos = eol + 1;
  }
  return out;
}

// The first map key that appears twice in one map anywhere in `n`, or "" if none. yaml-cpp keeps
// both entries of a duplicated key and lookups see the first, so a reader that does not check
// silently ignores the second value.
inline std::string duplicate_key(const YAML::Node& n, int depth = 0) {
  if (depth > 200) return "";
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second) return kv.first.Scalar();
      if (std::string d = duplicate_key(kv.second, depth + 1); !d.empty()) return d;
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n)
      if (std::string d = duplicate_key(e, depth + 1); !d.empty()) return d;
  }
  return "";
}

// Aborts (a finding) when YAML `text`, which the project has just accepted, holds a duplicate key.
inline void require_no_duplicate_key(std::string_view text, const char* what) {
  YAML::Node n;
  try {
    n = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    return;  // not YAML as a whole (e.g. a --set value the project parsed differently)
  }
  if (const std::string d = duplicate_key(n); !d.empty()) {
    std::fprintf(stderr, "fuzz: %s accepted YAML with the duplicate key '%s'\n", what, d.c_str());
    std::abort();
  }
}

}  // namespace maxinfo::fuzz
