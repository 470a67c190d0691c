// Checks on the paths users give: input files and output folders.
#pragma once

#include <filesystem>
#include <string>

namespace maxinfo::core {

// Throws UsageError unless `path` names an existing regular file (a symlink to one is fine):
// the message names `what` (e.g. "config file"), the path, and whether it does not exist, is a
// directory, is another kind of file (FIFO, socket, device) or is a symlink loop.
void require_regular_file(const std::filesystem::path& path, const std::string& what);

// Throws UsageError when `path` cannot be looked up for a reason other than not existing yet
// (a symlink loop, a file where a folder is expected, no permission), naming `what` and the
// path; a path that does not exist yet passes.
void require_resolvable_path(const std::filesystem::path& path, const std::string& what);

}  // namespace maxinfo::core
