#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <mutex>
#include <ostream>
#include <string>

namespace maxinfo::core {

// "m:ss" below an hour, else "h:mm:ss"; "?" for a negative or non-finite duration.
std::string format_duration(double seconds);

// Progress of long work on stderr: a redrawn bar with rate and ETA on a terminal, a plain line
// every few seconds otherwise (logs stay readable), nothing when quiet. advance() may be called
// from any thread.
class Progress {
 public:
  // automatic: bar if `out` is std::cerr and stderr is a terminal, else lines.
  enum class Mode { automatic, bar, lines, silent };

  // total <= 0 means unknown (no percentage or ETA). quiet forces silent whatever the mode.
  // line_interval_s is the time between lines in lines mode (the bar redraws at most 10/s).
  Progress(std::string label, std::int64_t total, bool quiet, std::ostream& out = std::cerr,
           Mode mode = Mode::automatic, double line_interval_s = 5.0);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // Ends an unfinished bar's line so later output starts on a fresh line.
  ~Progress();

  // Counts n more units done, printing if the interval has passed.
  void advance(std::int64_t n = 1);
  // Sets the text shown after the rate (e.g. the current best value).
  void set_status(std::string s);
  // Prints the final state once; later calls do nothing.
  void finish();
  // The units done so far.
  std::int64_t done() const { return done_.load(std::memory_order_relaxed); }
  // The mode in use after resolving automatic and quiet.
  Mode mode() const { return mode_; }

 private:
  void print_locked(bool final);
  std::string stats_text(std::int64_t done, double elapsed, bool with_pct) const;
  std::string percent(std::int64_t done) const;

  std::string label_;
  std::int64_t total_;
  std::ostream& out_;
  Mode mode_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t interval_ns_;
  std::atomic<std::int64_t> done_{0};
  std::atomic<std::int64_t> next_print_ns_{0};  // since start_
  std::mutex mutex_;
  std::string status_;
  bool finished_ = false;
  bool drawn_ = false;
};

}  // namespace maxinfo::core
