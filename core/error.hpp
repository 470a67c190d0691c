#pragma once

#include <stdexcept>
#include <string>

namespace maxinfo {

// A runtime failure (I/O, numerics); the CLI prints it and exits 1.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad usage or configuration; the CLI prints it and exits 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

// Throws Error(msg); a one-liner for checks that cannot continue.
[[noreturn]] void fail(const std::string& msg);

// Throws UsageError(msg); for checks of user input.
[[noreturn]] void usage_fail(const std::string& msg);

}  // namespace maxinfo
