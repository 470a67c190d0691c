#include "maxinfo/core/files.hpp"

#include <system_error>

#include "maxinfo/core/error.hpp"

namespace maxinfo::core {

namespace {

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

// A lookup error as the user should read it.
std::string reason(const std::error_code& ec) {
  if (ec == std::errc::too_many_symbolic_link_levels)
    return "too many levels of symbolic links (a symlink loop)";
  if (ec == std::errc::not_a_directory) return "a part of the path is a file, not a directory";
  if (ec == std::errc::permission_denied) return "permission denied";
  return ec.message();
}

}  // namespace

void require_regular_file(const std::filesystem::path& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    throw UsageError(what + " " + quoted(path) + " does not exist");
  if (ec) throw UsageError(what + " " + quoted(path) + ": " + reason(ec));
  switch (st.type()) {
    case fs::file_type::regular:
      return;
    case fs::file_type::directory:
      throw UsageError(what + " " + quoted(path) + " is a directory, not a file");
    case fs::file_type::fifo:
      throw UsageError(what + " " + quoted(path) + " is not a regular file (it is a FIFO)");
    case fs::file_type::socket:
      throw UsageError(what + " " + quoted(path) + " is not a regular file (it is a socket)");
    case fs::file_type::block:
    case fs::file_type::character:
      throw UsageError(what + " " + quoted(path) + " is not a regular file (it is a device)");
    default:
      throw UsageError(what + " " + quoted(path) + " is not a regular file");
  }
}

void require_resolvable_path(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) return;
  if (ec) throw UsageError(what + " " + quoted(path) + ": " + reason(ec));
}

}  // namespace maxinfo::core
