#include <gtest/gtest.h>

#include <thread>

#include "hil/rt/spsc_queue.hpp"

namespace {

TEST(SpscQueue, FifoOrderAndDropsWhenFull) {
  hil::rt::SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_EQ(q.drops(), 1u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_TRUE(q.try_push(5));
  ASSERT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 5);
}

// Two threads, a small queue so it is full and empty often: every value arrives once, in order.
// Run under ThreadSanitizer in CI.
TEST(SpscQueue, ConcurrentProducerConsumerKeepsOrder) {
  struct Item {
    uint64_t seq;
    uint64_t check;
  };
  hil::rt::SpscQueue<Item, 64> q;
  constexpr uint64_t kItems = 500'000;
  std::thread producer([&] {
    for (uint64_t i = 0; i < kItems;) {
      if (q.try_push(Item{i, i * 2654435761u})) ++i;
    }
  });
  uint64_t expected = 0;
  Item item{};
  while (expected < kItems) {
    if (q.try_pop(item)) {
      ASSERT_EQ(item.seq, expected);
      ASSERT_EQ(item.check, expected * 2654435761u);
      ++expected;
    }
  }
  producer.join();
  EXPECT_FALSE(q.try_pop(item));
}

}  // namespace
