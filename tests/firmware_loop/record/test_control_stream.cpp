// The control stream of episodes (record::ControlStream): every tick's row between two ticks,
// rows no longer needed dropped, a gap in the ticks counted as lost rows, on the recorder's
// side of the loop's control ring.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "crisp/record/control_stream.hpp"

namespace crisp::record {
namespace {

loop::TickRecord row(std::uint64_t tick) {
  loop::TickRecord r;
  r.tick = tick;
  r.t = static_cast<double>(tick) * 1e-3;
  r.q[0] = 0.5 * static_cast<double>(tick);
  return r;
}

std::vector<std::uint64_t> ticksOf(const std::vector<loop::TickRecord>& rows) {
  std::vector<std::uint64_t> ticks;
  for (const loop::TickRecord& r : rows) ticks.push_back(r.tick);
  return ticks;
}

TEST(ControlStream, TakesEveryRowOfASpanAndDropsTheRowsBefore) {
  loop::SpscRing<loop::TickRecord> ring(64);
  ControlStream stream(ring);
  for (std::uint64_t t = 0; t < 20; ++t) ASSERT_TRUE(ring.push(row(t)));
  std::vector<loop::TickRecord> rows;
  EXPECT_EQ(stream.take(5, 9, rows), 0u);
  EXPECT_EQ(ticksOf(rows), (std::vector<std::uint64_t>{5, 6, 7, 8, 9}));
  EXPECT_EQ(rows[2].q[0], 3.5);
  // Rows up to 9 are gone: a span from 8 finds only 10 on.
  rows.clear();
  stream.take(8, 12, rows);
  EXPECT_EQ(ticksOf(rows), (std::vector<std::uint64_t>{10, 11, 12}));
  // keepFrom drops what comes before it.
  stream.keepFrom(18);
  rows.clear();
  stream.take(13, 19, rows);
  EXPECT_EQ(ticksOf(rows), (std::vector<std::uint64_t>{18, 19}));
  EXPECT_EQ(stream.rowsLost(), 0u);  // the ring lost none: rows dropped on purpose are not lost
}

TEST(ControlStream, AGapInTheTicksIsCountedAsLostRows) {
  loop::SpscRing<loop::TickRecord> ring(64);
  ControlStream stream(ring);
  for (std::uint64_t t : {0, 1, 2, 6, 7, 10}) ASSERT_TRUE(ring.push(row(t)));
  std::vector<loop::TickRecord> rows;
  EXPECT_EQ(stream.take(0, 10, rows), 5u);  // 3, 4, 5, 8, 9
  EXPECT_EQ(stream.rowsLost(), 5u);
}

TEST(ControlStream, AFullRingsDropsAreLostRowsEvenWithoutALaterRow) {
  loop::SpscRing<loop::TickRecord> ring(4);
  ControlStream stream(ring);
  for (std::uint64_t t = 0; t < 6; ++t) ring.push(row(t));  // 4 and 5 dropped
  EXPECT_EQ(ring.drops(), 2u);
  stream.stop();
  EXPECT_EQ(stream.rowsLost(), 2u);
}

TEST(ControlStream, ItsThreadDrainsTheRingWhileNobodyTakes) {
  loop::SpscRing<loop::TickRecord> ring(8);
  ControlStream stream(ring);
  stream.start();
  // 200 rows through a ring of 8: only the stream's own thread keeps it from filling.
  for (std::uint64_t t = 0; t < 200; ++t) {
    while (ring.full()) std::this_thread::sleep_for(std::chrono::microseconds(200));
    ASSERT_TRUE(ring.push(row(t)));
  }
  stream.stop();
  std::vector<loop::TickRecord> rows;
  EXPECT_EQ(stream.take(0, 199, rows), 0u);
  EXPECT_EQ(rows.size(), 200u);
  EXPECT_EQ(stream.rowsLost(), 0u);
}

}  // namespace
}  // namespace crisp::record
