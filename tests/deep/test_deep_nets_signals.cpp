// Stop signals during the deep module's matrix products (core/signals.hpp): oneDNN's AVX-512
// sgemm kernels run with rsp pointing into their buffers, so a handler that ran at rsp wrote its
// frame into the heap (a crash seconds later in free, or wrong numbers). Each try forks a child
// that multiplies 256 x 256 matrices until a SIGTERM arrives and then checks every product and
// the heap. It runs on the product path the environment selects (oneDNN, or MAXINFO_SGEMM=torch).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "maxinfo/core/signals.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {
namespace {

constexpr std::int64_t kN = 256;

// The child: products until the stop signal, then more, each compared with the first; the
// heap is exercised after the stop so a damaged chunk is found. Exit 0 when all is well.
[[noreturn]] void multiply_until_stopped(int ready_fd) {
  core::install_signal_handlers();
  const core::GracefulStop graceful;
  std::vector<float> a(kN * kN), b(kN * kN), c0(kN * kN), c(kN * kN);
  for (std::int64_t i = 0; i < kN * kN; ++i) {
    a[i] = static_cast<float>(i % 17) - 8.0f;
    b[i] = static_cast<float>(i % 13) - 6.0f;
  }
  sgemm(false, false, kN, kN, kN, 1.0f, a.data(), kN, b.data(), kN, 0.0f, c0.data(), kN);
  const char byte = 1;
  if (::write(ready_fd, &byte, 1) != 1) ::_exit(4);
  const auto start = std::chrono::steady_clock::now();
  int after = 0;
  while (after < 200) {
    if (core::stop_signal() != 0) ++after;
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(20)) ::_exit(5);
    sgemm(false, false, kN, kN, kN, 1.0f, a.data(), kN, b.data(), kN, 0.0f, c.data(), kN);
    if (std::memcmp(c.data(), c0.data(), c.size() * sizeof(float)) != 0) ::_exit(3);
    std::vector<std::vector<float>> churn;
    for (int j = 0; j < 16; ++j) churn.emplace_back(64 + 97 * j, 1.0f);
  }
  ::_exit(core::stop_signal() == SIGTERM ? 0 : 6);
}

TEST(DeepNetsSignals, AStopSignalDuringProductsChangesNoNumberAndNoHeap) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(0, 20000);
  int tries = 100;  // MAXINFO_SIGNAL_TRIES sets another number (hundreds, by hand)
  if (const char* env = std::getenv("MAXINFO_SIGNAL_TRIES")) tries = std::atoi(env);
  for (int t = 0; t < tries; ++t) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      multiply_until_stopped(fds[1]);
    }
    ::close(fds[1]);
    char byte = 0;
    ASSERT_EQ(::read(fds[0], &byte, 1), 1) << "try " << t << ": the child did not start";
    ::close(fds[0]);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(pid, SIGTERM);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "try " << t << " (" << sgemm_path(c10::Device(c10::kCPU))
                                   << "): ended by signal " << WTERMSIG(status);
    // 3: a product changed; 5: no stop within 20 s; 6: the wrong signal was recorded.
    ASSERT_EQ(WEXITSTATUS(status), 0) << "try " << t;
  }
}

}  // namespace
}  // namespace maxinfo::deep
