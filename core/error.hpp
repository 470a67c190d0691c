#pragma once

#include <stdexcept>
#include <string>

namespace maxinfo {

// A runtime failure (I/O, numerics); the CLI prints it and exits 1.
class Error : public std::runtime_error {
 public:
  // std::runtime_error's constructors: what() returns the message given.
  using std::runtime_error::runtime_error;
};

// Bad usage or configuration; the CLI prints it and exits 2.
class UsageError : public Error {
 public:
  // Error's constructors: what() returns the message given.
  using Error::Error;
};

// A signal stopped the command (Ctrl-C, SIGTERM, SIGUSR1); the CLI prints it and exits
// 128 + the signal's number, as a shell reports a process the signal ended.
class Interrupted : public Error {
 public:
  // msg is what() prints; signal_number is the signal that stopped the command (SIGINT = 2).
  explicit Interrupted(const std::string& msg, int signal_number = 2)
      : Error(msg), signal_number_(signal_number) {}
  // The signal's number (SIGINT = 2 unless told otherwise).
  int signal_number() const { return signal_number_; }

 private:
  int signal_number_;
};

// Throws Error(msg); a one-liner for checks that cannot continue.
[[noreturn]] void fail(const std::string& msg);

// Throws UsageError(msg); for checks of user input.
[[noreturn]] void usage_fail(const std::string& msg);

}  // namespace maxinfo
