#include <gtest/gtest.h>

#include "vocabulary/gait_types.hpp"

namespace gaitcast {

TEST(GaitTypes, ChannelLayoutMatchesEq27) {
  EXPECT_EQ(channel(Leg::Left, Joint::Hip), 0);
  EXPECT_EQ(channel(Leg::Left, Joint::Ankle), 2);
  EXPECT_EQ(channel(Leg::Right, Joint::Hip), 3);
  EXPECT_EQ(channel(Leg::Right, Joint::Ankle), 5);
  EXPECT_STREQ(channel_name(4), "knee_r");
  EXPECT_STREQ(channel_name(6), "?");
}

TEST(GaitTypes, ParsesSidesAndEventsCaseInsensitively) {
  EXPECT_EQ(parse_leg("L"), Leg::Left);
  EXPECT_EQ(parse_leg("right"), Leg::Right);
  EXPECT_FALSE(parse_leg("X").has_value());
  EXPECT_EQ(parse_event("ho"), GaitEvent::HO);
  EXPECT_FALSE(parse_event("MS").has_value());
  EXPECT_EQ(model_event_index(GaitEvent::FF), 0);
  EXPECT_EQ(model_event_index(GaitEvent::TO), 2);
}

}  // namespace gaitcast
