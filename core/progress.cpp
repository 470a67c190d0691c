#include "maxinfo/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace maxinfo::core {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<std::int64_t>(std::llround(seconds));
  const std::int64_t h = total / 3600, m = (total / 60) % 60, s = total % 60;
  std::array<char, 48> buf{};
  if (h > 0) {
    std::snprintf(buf.data(), buf.size(), "%lld:%02lld:%02lld", static_cast<long long>(h),
                  static_cast<long long>(m), static_cast<long long>(s));
  } else {
    std::snprintf(buf.data(), buf.size(), "%lld:%02lld", static_cast<long long>(m),
                  static_cast<long long>(s));
  }
  return buf.data();
}

namespace {

Progress::Mode resolve(Progress::Mode mode, bool quiet, const std::ostream& out) {
  if (quiet) return Progress::Mode::silent;
  if (mode != Progress::Mode::automatic) return mode;
  const bool terminal = &out == &std::cerr && isatty(fileno(stderr)) == 1;
  return terminal ? Progress::Mode::bar : Progress::Mode::lines;
}

std::string fixed1(double x) {
  std::array<char, 48> buf{};
  std::snprintf(buf.data(), buf.size(), "%.1f", x);
  return buf.data();
}

}  // namespace

Progress::Progress(std::string label, std::int64_t total, bool quiet, std::ostream& out, Mode mode,
                   double line_interval_s)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      mode_(resolve(mode, quiet, out)),
      start_(std::chrono::steady_clock::now()) {
  const double interval_s = mode_ == Mode::bar ? 0.1 : std::max(0.0, line_interval_s);
  interval_ns_ = static_cast<std::int64_t>(interval_s * 1e9);
  // The first line waits one interval (a quick job prints only its final line); the bar shows
  // at once.
  next_print_ns_.store(mode_ == Mode::bar ? 0 : interval_ns_);
}

Progress::~Progress() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == Mode::bar && drawn_ && !finished_) out_ << '\n' << std::flush;
}

void Progress::advance(std::int64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (mode_ == Mode::silent) return;
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::steady_clock::now() - start_)
                                  .count();
  if (now_ns < next_print_ns_.load(std::memory_order_relaxed)) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || now_ns < next_print_ns_.load(std::memory_order_relaxed)) return;
  next_print_ns_.store(now_ns + interval_ns_, std::memory_order_relaxed);
  print_locked(false);
}

void Progress::set_status(std::string s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  status_ = std::move(s);
}

void Progress::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (mode_ != Mode::silent) print_locked(true);
}

std::string Progress::stats_text(std::int64_t done, double elapsed, bool with_pct) const {
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  std::string s = std::to_string(done);
  if (total_ > 0) {
    s += "/" + std::to_string(total_);
    if (with_pct) s += " (" + percent(done) + ")";
  }
  s += " " + fixed1(rate) + "/s";
  if (total_ > 0) {
    const double left = static_cast<double>(std::max<std::int64_t>(total_ - done, 0));
    s += " ETA " + format_duration(rate > 0 ? left / rate : -1.0);
  }
  return s;
}

std::string Progress::percent(std::int64_t done) const {
  const double frac = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  return std::to_string(static_cast<int>(frac * 100.0)) + "%";
}

void Progress::print_locked(bool final) {
  const std::int64_t done = done_.load(std::memory_order_relaxed);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac =
      total_ > 0 ? std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0)
                 : 0.0;
  const std::string status = status_.empty() ? "" : " " + status_;
  if (mode_ == Mode::bar) {
    std::string line = "\r" + label_ + " ";
    if (total_ > 0) {
      constexpr int width = 30;
      const int filled = static_cast<int>(frac * width);
      std::string bar(width, ' ');
      for (int i = 0; i < filled; ++i) bar[i] = '=';
      if (filled < width) bar[filled] = '>';
      line += "[" + bar + "] " + percent(done) + " ";
    }
    line += stats_text(done, elapsed, false) + status + "\x1b[K";
    if (final) line += " (" + format_duration(elapsed) + ")\n";
    out_ << line << std::flush;
    drawn_ = true;
    return;
  }
  std::string line = label_ + ": ";
  if (final) {
    line += "done " + std::to_string(done) + (total_ > 0 ? "/" + std::to_string(total_) : "") +
            " in " + format_duration(elapsed) + " (" +
            fixed1(elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0) + "/s)" + status;
  } else {
    line += stats_text(done, elapsed, true) + status;
  }
  out_ << line << '\n' << std::flush;
}

}  // namespace maxinfo::core
