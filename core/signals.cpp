#include "maxinfo/core/signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>

namespace maxinfo::core {
namespace {

// Fixed slots, so the handler walks plain memory (no allocation, no locks).
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<bool> ready{false};
  char path[kPathMax];
};
std::array<Slot, kSlots> g_slots;
std::atomic<int> g_graceful{0};
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_installed{false};

// The handler runs on this stack, never at the interrupted code's stack pointer: oneDNN's JIT
// sgemm kernels (Debian's libdnnl 2.6, AVX-512) use rsp as a data register, so a signal frame
// pushed at rsp would land in whatever buffer rsp points at, typically the heap (a crash seconds
// later in free; docs/reliability.md). 256 KiB holds the kernel's frame with the full register
// state (about 11 KiB with AMX), the handler, and the dynamic linker's first-call resolver.
constexpr std::size_t kAltStackBytes = 256 * 1024;
alignas(64) std::array<char, kAltStackBytes> g_alt_stack;

sigset_t stop_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&set, sig);
  return set;
}

void remove_temporaries() {
  for (Slot& s : g_slots)
    if (s.ready.load()) ::unlink(s.path);
}

void die_by(int sig) {
  remove_temporaries();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

extern "C" void on_signal(int sig) {
  if (g_graceful.load() > 0 && g_stop_signal.load() == 0) {
    g_stop_signal.store(sig);
    static const char msg[] =
        "\nmaxinfo: stopping at the next safe point (a checkpoint); signal again to stop now\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    return;
  }
  die_by(sig);
}

}  // namespace

void install_signal_handlers() {
  if (g_installed.exchange(true)) return;
  stack_t ss{};
  ss.ss_sp = g_alt_stack.data();
  ss.ss_size = g_alt_stack.size();
  const bool alt = ::sigaltstack(&ss, nullptr) == 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sa.sa_mask = stop_signal_set();  // one handler at a time
  sa.sa_flags = SA_RESTART | (alt ? SA_ONSTACK : 0);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaction(sig, &sa, nullptr);
  // A process started from a thread that blocked them (a worker) inherits that mask.
  ::pthread_sigmask(SIG_UNBLOCK, &sa.sa_mask, nullptr);
}

void block_stop_signals_in_this_thread() {
  const sigset_t set = stop_signal_set();
  ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

GracefulStop::GracefulStop() {
  g_graceful.fetch_add(1);
}

GracefulStop::~GracefulStop() {
  g_graceful.fetch_sub(1);
}

int stop_signal() {
  return g_stop_signal.load();
}

void clear_stop_signal() {
  g_stop_signal.store(0);
}

int register_temporary(const std::filesystem::path& path) {
  const std::string p = path.string();
  if (p.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, p.c_str(), p.size() + 1);
      g_slots[i].ready.store(true);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_slots[slot].ready.store(false);
  g_slots[slot].used.store(false);
}

}  // namespace maxinfo::core
