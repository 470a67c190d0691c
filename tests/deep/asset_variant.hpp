#pragma once

// Test helper: one of deep/assets' MJCF files with one piece of text replaced, for the tests of
// how a task treats a model that differs from ours (a missing name, another timestep).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace maxinfo::deep {

// The whole text of the file at p.
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// deep/assets/asset with its first `from` replaced by `to` (a test failure when from is absent),
// written to out; returns out as a string.
inline std::string asset_variant(const std::string& asset, const std::string& from,
                                 const std::string& to, const std::filesystem::path& out) {
  std::string text = read_text(std::filesystem::path(MAXINFO_TEST_ASSET_DIR) / asset);
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  std::ofstream(out) << text;
  return out.string();
}

}  // namespace maxinfo::deep
