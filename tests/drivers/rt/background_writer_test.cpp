#include "drivers/rt/background_writer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hil::rt {
namespace {

using namespace std::chrono_literals;

struct Row {
  long k = 0;
  double value = 0.0;
};

TEST(BackgroundWriter, WritesEveryRecordInOrderAndDrainsOnFinish) {
  std::vector<long> seen;  // only the writer thread touches it until finish()
  int batches = 0;
  BackgroundWriter<Row> w(64, [&](const Row& r) { seen.push_back(r.k); }, [&] { ++batches; }, 1ms);
  for (long k = 0; k < 10000; ++k) {
    while (!w.push(Row{k, 0.5 * k})) {
      // This producer may wait (a real-time loop would not); the refused
      // attempts are counted in dropped(), which is not checked here.
      std::this_thread::sleep_for(50us);
    }
  }
  w.finish();
  ASSERT_EQ(seen.size(), 10000u);
  for (long k = 0; k < 10000; ++k) ASSERT_EQ(seen[k], k);
  EXPECT_EQ(w.written(), 10000u);
  EXPECT_GE(batches, 1);
  EXPECT_FALSE(w.failed());
}

TEST(BackgroundWriter, AFullRingDropsAndCountsInsteadOfWaiting) {
  std::atomic<bool> release{false};
  std::vector<long> seen;
  BackgroundWriter<Row> w(
      4,
      [&](const Row& r) {
        while (!release.load()) std::this_thread::sleep_for(1ms);  // a stalled file system
        seen.push_back(r.k);
      },
      {}, 1ms);
  long accepted = 0;
  for (long k = 0; k < 100; ++k) accepted += w.push(Row{k, 0.0}) ? 1 : 0;
  // The writer holds at most one record in the sink and the ring four more.
  EXPECT_LE(accepted, 5);
  EXPECT_GE(accepted, 4);
  EXPECT_EQ(w.dropped(), static_cast<std::uint64_t>(100 - accepted));
  release = true;
  w.finish();
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(accepted));
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_LT(seen[i - 1], seen[i]);
}

TEST(BackgroundWriter, AThrowingSinkFailsAndCountsTheRestAsDropped) {
  std::vector<long> seen;
  BackgroundWriter<Row> w(
      128,
      [&](const Row& r) {
        if (r.k == 3) throw std::runtime_error("disk full");
        seen.push_back(r.k);
      },
      {}, 1ms);
  for (long k = 0; k < 10; ++k) ASSERT_TRUE(w.push(Row{k, 0.0}));
  w.finish();
  EXPECT_TRUE(w.failed());
  EXPECT_EQ(seen, (std::vector<long>{0, 1, 2}));
  EXPECT_EQ(w.dropped(), 7u);  // the failing one and the six after it
}

TEST(BackgroundWriter, PushAfterFinishIsDroppedAndFinishIsIdempotent) {
  int n = 0;
  BackgroundWriter<Row> w(8, [&](const Row&) { ++n; });
  EXPECT_TRUE(w.push(Row{}));
  w.finish();
  w.finish();
  EXPECT_FALSE(w.push(Row{}));
  EXPECT_EQ(n, 1);
  EXPECT_EQ(w.dropped(), 1u);
}

TEST(BackgroundWriter, RejectsAUselessConfiguration) {
  EXPECT_THROW(BackgroundWriter<Row>(1, [](const Row&) {}), hil::Error);
  EXPECT_THROW(BackgroundWriter<Row>(8, BackgroundWriter<Row>::Sink{}), hil::Error);
}

}  // namespace
}  // namespace hil::rt
