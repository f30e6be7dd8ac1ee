// read() and write() of the CAN backend run in the 1 kHz tick: no heap. Every malloc and
// operator new made by the loop's thread is counted (the emulator's thread may allocate).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "emulated_arm.hpp"

namespace {
std::atomic<long> g_allocations{0};
thread_local bool t_counting = false;  // constant-initialised: safe inside malloc

void count() {
  if (t_counting) ++g_allocations;
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t size) {
  if (void* p = malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, std::size_t) noexcept { free(p); }
void operator delete[](void* p, std::size_t) noexcept { free(p); }

namespace crisp::can {
namespace {

TEST(CanNoAllocation, ReadAndWriteOverTenThousandTicks) {
  const CanConfig config = test::testArmConfig();
  auto emulated = test::emulatedTestArm(config);
  loop::Backend& backend = *emulated;
  backend.start({});
  loop::BackendState state;
  VectorX tau = VectorX::Zero(7);
  const VectorX home = test::testArmHome();
  // The counter must see this thread's allocations at all.
  t_counting = true;
  {
    volatile auto* probe = new int(1);
    delete probe;
  }
  ASSERT_EQ(g_allocations.load(), 1);
  g_allocations = 0;
  const int ticks = 10000;
  int failures = 0;
  for (int k = 0; k < ticks; ++k) {
    if (backend.read(state) != loop::BackendStatus::kOk) ++failures;
    for (int j = 0; j < 7; ++j) tau[j] = 50.0 * (home[j] - state.q[j]) - 5.0 * state.qd[j];
    if (backend.write(tau) != loop::BackendStatus::kOk) ++failures;
  }
  t_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in " << ticks << " ticks";
  EXPECT_EQ(failures, 0) << backend.lastError();
  EXPECT_EQ(emulated->can().statistics(0).replies, static_cast<std::uint64_t>(ticks - 1));
  backend.stop();
}

}  // namespace
}  // namespace crisp::can
