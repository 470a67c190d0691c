// Stop signals (core/signals.hpp): the handler runs on its own stack and worker threads never
// take a signal, so code that uses rsp as a data register (oneDNN's JIT sgemm kernels) is never
// written over by a signal frame.
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "maxinfo/core/parallel.hpp"
#include "maxinfo/core/signals.hpp"

namespace maxinfo::core {
namespace {

#if defined(__x86_64__) && defined(__GNUC__)
// Spins with rsp pointing at `top` (inside a heap buffer), as oneDNN's AVX-512 sgemm kernels
// run, until *done is non-zero; then restores rsp. Nothing here touches the stack meanwhile.
__attribute__((noinline)) void spin_with_stack_pointer_at(char* top, const volatile int* done) {
  asm volatile(
      "mov %%rsp, %%r12\n\t"
      "mov %0, %%rsp\n\t"
      "1:\n\t"
      "pause\n\t"
      "cmpl $0, (%1)\n\t"
      "je 1b\n\t"
      "mov %%r12, %%rsp\n\t"
      : "+r"(top)
      : "r"(done)
      : "r12", "memory", "cc");
}

TEST(StopSignals, TheHandlerNeverWritesAtTheInterruptedStackPointer) {
  install_signal_handlers();
  clear_stop_signal();          // the tests of this binary may share one process
  const GracefulStop graceful;  // the signal is recorded, not fatal
  std::vector<unsigned char> heap(1 << 20, 0xA5);
  char* top = reinterpret_cast<char*>(heap.data()) + heap.size() / 2;
  top -= reinterpret_cast<std::uintptr_t>(top) % 64;
  static volatile int done = 0;
  done = 0;
  const pthread_t target = pthread_self();
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pthread_kill(target, SIGUSR1);
    // The target runs on a core, so the signal is delivered long before this.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done = 1;
  });
  spin_with_stack_pointer_at(top, &done);
  sender.join();
  EXPECT_EQ(stop_signal(), SIGUSR1);
  const auto changed =
      std::count_if(heap.begin(), heap.end(), [](unsigned char b) { return b != 0xA5; });
  // Without the alternate stack the kernel's frame (about 1-3 KiB of saved registers) lands here.
  EXPECT_EQ(changed, 0) << "the signal frame was written at the interrupted stack pointer";
}
#endif

bool stop_signals_blocked_here() {
  sigset_t now;
  pthread_sigmask(SIG_BLOCK, nullptr, &now);
  return sigismember(&now, SIGINT) == 1 && sigismember(&now, SIGTERM) == 1 &&
         sigismember(&now, SIGUSR1) == 1;
}

TEST(StopSignals, ParallelForWorkersBlockThemAndTheCallingThreadKeepsThem) {
  install_signal_handlers();
  const pthread_t caller = pthread_self();
  std::vector<int> on_caller(64, -1), blocked(64, -1);
  parallel_for(64, 4, [&](std::size_t i) {
    on_caller[i] = pthread_equal(pthread_self(), caller) ? 1 : 0;
    blocked[i] = stop_signals_blocked_here() ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  int workers = 0;
  for (std::size_t i = 0; i < 64; ++i) {
    EXPECT_EQ(blocked[i], on_caller[i] == 1 ? 0 : 1) << "task " << i;
    workers += on_caller[i] == 0;
  }
  EXPECT_GT(workers, 0);
  EXPECT_FALSE(stop_signals_blocked_here());
}

TEST(StopSignals, ASignalSentToTheProcessIsHandledWhileWorkersCompute) {
  install_signal_handlers();
  clear_stop_signal();  // the tests of this binary may share one process
  const GracefulStop graceful;
  std::atomic<bool> sent{false};
  parallel_for(2, 2, [&](std::size_t) {
    if (!sent.exchange(true)) ::kill(::getpid(), SIGTERM);
    const auto start = std::chrono::steady_clock::now();
    while (stop_signal() == 0 &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
    }
  });
  EXPECT_EQ(stop_signal(), SIGTERM);
}

}  // namespace
}  // namespace maxinfo::core
