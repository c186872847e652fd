#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "app/thread_policy.h"

using slosh::app::threads_for_free_cores;

TEST(ThreadPolicy, TakesTheCoresLeftFree) {
  EXPECT_EQ(threads_for_free_cores(2, 0.0), 2);
  EXPECT_EQ(threads_for_free_cores(2, 0.4), 2);
  EXPECT_EQ(threads_for_free_cores(2, 0.9), 1);
  EXPECT_EQ(threads_for_free_cores(8, 3.2), 5);
}

TEST(ThreadPolicy, KeepsOneThreadOnABusyMachine) {
  EXPECT_EQ(threads_for_free_cores(2, 2.0), 1);
  EXPECT_EQ(threads_for_free_cores(2, 9.5), 1);
  EXPECT_EQ(threads_for_free_cores(1, 0.0), 1);
}

TEST(ThreadPolicy, NeverMoreThanTheCores) {
  EXPECT_EQ(threads_for_free_cores(4, -1.0), 4);  // a bogus negative load
  EXPECT_EQ(threads_for_free_cores(0, 0.0), 1);
}

// a core kept busy by this process while it samples counts as busy (at least most of it), and the
// figure never exceeds the machine's cores
TEST(ThreadPolicy, SeesABusyCore) {
  std::atomic<bool> stop{false};
  std::thread spin([&] {
    volatile double x = 0;
    while (!stop) x = x + 1;
  });
  const double busy = slosh::app::busy_cores_now();
  stop = true;
  spin.join();
  EXPECT_GE(busy, 0.7);
  EXPECT_LE(busy, std::thread::hardware_concurrency() + 1e-9);
}
