// Events files of a trial: every bad-input class gets its own message with file, line and column.
#include <gtest/gtest.h>

#include "csv_case.hpp"

namespace gaitcast {
namespace {

TEST(TrialIo, EventsWrongHeader) {
  CsvCase c;
  c.events = "time,side,event\n0.1,L,IC\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), c.dir.file("s01_walk_events.csv"));
  EXPECT_EQ(e->line(), 1u);
  EXPECT_EQ(e->column(), 1u);
  EXPECT_TRUE(contains(e->message(), "wrong header: expected 'time_s,side,event'")) << e->what();
  c.events = "0.1,L,IC\n1.1,L,IC\n";
  const auto missing = c.error();
  ASSERT_TRUE(missing);
  EXPECT_TRUE(contains(missing->message(), "missing header: expected 'time_s,side,event'")) << missing->what();
}

TEST(TrialIo, UnknownEventName) {
  CsvCase c;
  c.events += "1.3,L,MS\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 19u);
  EXPECT_EQ(e->column(), 7u);
  EXPECT_EQ(e->message(), "unknown event 'MS' (expected IC, FF, HO or TO)");
}

TEST(TrialIo, UnknownSide) {
  CsvCase c;
  c.events += "1.3,X,TO\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 19u);
  EXPECT_EQ(e->column(), 5u);
  EXPECT_EQ(e->message(), "unknown side 'X' (expected L or R)");
}

TEST(TrialIo, EventsOutsideTheTrial) {
  CsvCase c;
  c.events += "3.5,R,IC\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 19u);
  EXPECT_EQ(e->column(), 1u);
  EXPECT_EQ(e->message(), "event at t = 3.5 s is outside the trial's time range [0, 2.49167] s");
  c.events = test::good_events() + "-0.1,R,TO\n";
  EXPECT_TRUE(c.error());
}

TEST(TrialIo, EventsWithinHalfASampleOfTheEdgeAreClamped) {
  CsvCase c;
  c.events += "2.4950,R,TO\n";  // 0.4 dt past the last sample, printed with 4 decimals
  const Trial t = c.read();
  EXPECT_DOUBLE_EQ(t.events.back().time_s, t.time_s(t.samples() - 1));
  // The public events reader is strict unless given a slack.
  const std::string ev = c.dir.file("s01_walk_events.csv");
  EXPECT_TRUE(format_error([&] { read_events_csv(ev, 0.0, 2.49167); }));
  EXPECT_EQ(read_events_csv(ev, 0.0, 2.49167, 0.004).size(), 18u);
}

TEST(TrialIo, EventsFileRowErrors) {
  CsvCase c;
  c.events += "1.3,L\n";
  auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "wrong number of columns: expected 3 (time_s,side,event), found 2");
  c.events = test::good_events() + "soon,L,TO\n";
  e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "non-numeric value 'soon' in column 'time_s'");
}

TEST(TrialIo, UnsortedEventsAreSorted) {
  CsvCase c;
  c.events = "time_s,side,event\n2.1,L,IC\n0.6,R,IC\n1.1,L,IC\n0.1,L,IC\n1.6,R,IC\n";
  const Trial t = c.read();
  ASSERT_EQ(t.events.size(), 5u);
  EXPECT_DOUBLE_EQ(t.events.front().time_s, 0.1);
  EXPECT_DOUBLE_EQ(t.events.back().time_s, 2.1);
  EXPECT_EQ(t.events[1].leg, Leg::Right);
}

}  // namespace
}  // namespace gaitcast
