// The id content filter (common/dds/id_filter.hpp): expression parsing, LIKE, reading the id
// from real serialized payloads of every filtered type (and refusing unreadable ones, which
// the filter then passes on to deserialization to be counted), filtered readers over loopback
// (domain 156) that receive exactly their subjects' samples, and refused expressions (157).
#include <gtest/gtest.h>

#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <gaitcastPubSubTypes.h>

#include "dds/id_filter.hpp"
#include "dds/reader.hpp"
#include "dds/topic.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace gaitcast::dds {
namespace {

using namespace std::chrono_literals;

IdFilterSpec parse_ok(const std::string& expression, const std::vector<std::string>& parameters = {}) {
  std::string error;
  auto spec = parse_id_filter(expression, parameters, error);
  EXPECT_TRUE(spec.has_value()) << expression << ": " << error;
  return spec.value_or(IdFilterSpec{});
}

std::string parse_error(const std::string& expression, const std::vector<std::string>& parameters = {}) {
  std::string error;
  auto spec = parse_id_filter(expression, parameters, error);
  EXPECT_FALSE(spec.has_value()) << expression;
  return error;
}

TEST(IdFilterExpression, TheFormsGaitcastUsesParse) {
  const auto one = parse_ok("client_id = %0", {"'c1'"});
  EXPECT_EQ(one.field, "client_id");
  EXPECT_EQ(one.equals, std::vector<std::string>{"c1"});
  EXPECT_TRUE(one.matches("c1"));
  EXPECT_FALSE(one.matches("c10"));
  EXPECT_FALSE(one.matches(""));

  const auto shard = parse_ok("subject_id = 'a' OR subject_id = 'b' or subject_id='c'");
  EXPECT_EQ(shard.equals, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(shard.matches("b"));
  EXPECT_FALSE(shard.matches("d"));

  const auto pattern = parse_ok("subject_id LIKE 'lab1_%'");
  EXPECT_EQ(pattern.patterns, std::vector<std::string>{"lab1_%"});
  EXPECT_TRUE(pattern.matches("lab1_s07"));
  EXPECT_FALSE(pattern.matches("lab2_s07"));

  const auto mixed = parse_ok("subject_id like %1 OR subject_id = %0", {"'x'", "'s%'"});
  EXPECT_TRUE(mixed.matches("x"));
  EXPECT_TRUE(mixed.matches("s1"));
  EXPECT_FALSE(mixed.matches("y"));
}

TEST(IdFilterExpression, AnythingElseIsRefusedWithAReason) {
  EXPECT_NE(parse_error("").find("field name"), std::string::npos);
  EXPECT_NE(parse_error("seq > 5").find("unexpected character '>'"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = 'a' AND subject_id = 'b'").find("OR"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = 'a' OR client_id = 'b'").find("same field"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = 'a").find("unterminated"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = %2", {"'a'"}).find("not given"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = %0", {"a"}).find("single-quoted"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = %", {}).find("parameter index"), std::string::npos);
  EXPECT_NE(parse_error("subject_id = 'a' OR").find("field name"), std::string::npos);
  EXPECT_NE(parse_error("subject_id 'a'").find("'=' or LIKE"), std::string::npos);
}

TEST(IdFilterLike, WildcardsBehaveLikeSql) {
  EXPECT_TRUE(like_match("%", ""));
  EXPECT_TRUE(like_match("%", "anything"));
  EXPECT_TRUE(like_match("", ""));
  EXPECT_FALSE(like_match("", "a"));
  EXPECT_TRUE(like_match("a_c", "abc"));
  EXPECT_FALSE(like_match("a_c", "ac"));
  EXPECT_TRUE(like_match("a%c", "ac"));
  EXPECT_TRUE(like_match("a%c", "abbbc"));
  EXPECT_FALSE(like_match("a%c", "abbbd"));
  EXPECT_TRUE(like_match("%b%", "abc"));
  EXPECT_TRUE(like_match("%%a", "ba"));
  EXPECT_TRUE(like_match("s0%1", "s0101"));  // needs backtracking past the first '1'
  EXPECT_FALSE(like_match("abc", "ab"));
}

template <class P>
std::optional<std::string_view> id_in_payload(const typename P::type& sample, std::vector<std::uint8_t>& buffer) {
  P type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(
      const_cast<typename P::type*>(&sample))());
  EXPECT_TRUE(type.serialize(const_cast<typename P::type*>(&sample), &payload));
  buffer.assign(payload.data, payload.data + payload.length);
  return leading_string(buffer.data(), buffer.size());
}

// The table in id_filter.cpp against the generated serializers: if a filtered type no longer
// starts with its id (IDL reordered), this fails.
TEST(IdFilterPayload, EveryFilteredTypeStartsWithItsId) {
  std::vector<std::uint8_t> buf;
  msg::JointState js;
  js.subject_id("subj-js");
  EXPECT_EQ(id_in_payload<msg::JointStatePubSubType>(js, buf), "subj-js");
  EXPECT_EQ(id_field_of("gaitcast::msg::JointState"), "subject_id");
  msg::SensedGaitEvent se;
  se.subject_id("subj-se");
  se.source_id("not-this");
  EXPECT_EQ(id_in_payload<msg::SensedGaitEventPubSubType>(se, buf), "subj-se");
  EXPECT_EQ(id_field_of("gaitcast::msg::SensedGaitEvent"), "subject_id");
  msg::GaitState gs;
  gs.subject_id("subj-gs");
  EXPECT_EQ(id_in_payload<msg::GaitStatePubSubType>(gs, buf), "subj-gs");
  EXPECT_EQ(id_field_of("gaitcast::msg::GaitState"), "subject_id");
  msg::GaitEvents ge;
  ge.subject_id("subj-ge");
  EXPECT_EQ(id_in_payload<msg::GaitEventsPubSubType>(ge, buf), "subj-ge");
  EXPECT_EQ(id_field_of("gaitcast::msg::GaitEvents"), "subject_id");
  msg::HorizonRequest rq;
  rq.client_id("client-rq");
  rq.subject_id("not-this");
  EXPECT_EQ(id_in_payload<msg::HorizonRequestPubSubType>(rq, buf), "client-rq");
  EXPECT_EQ(id_field_of("gaitcast::msg::HorizonRequest"), "client_id");
  msg::HorizonReply rp;
  rp.client_id("client-rp");
  EXPECT_EQ(id_in_payload<msg::HorizonReplyPubSubType>(rp, buf), "client-rp");
  EXPECT_EQ(id_field_of("gaitcast::msg::HorizonReply"), "client_id");
  msg::JointState empty;
  EXPECT_EQ(id_in_payload<msg::JointStatePubSubType>(empty, buf), "");
  EXPECT_FALSE(id_field_of("gaitcast::msg::ServiceStatus"));
}

TEST(IdFilterPayload, UnreadablePayloadsAreNotRecognised) {
  // CDR_LE, length 3 ("ab\0").
  const std::vector<std::uint8_t> good{0, 1, 0, 0, 3, 0, 0, 0, 'a', 'b', 0};
  EXPECT_EQ(leading_string(good.data(), good.size()), "ab");
  const std::vector<std::uint8_t> big_endian{0, 0, 0, 0, 0, 0, 0, 3, 'a', 'b', 0};
  EXPECT_EQ(leading_string(big_endian.data(), big_endian.size()), "ab");
  EXPECT_FALSE(leading_string(good.data(), good.size() - 1));  // truncated
  const std::vector<std::uint8_t> huge{0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 'a'};
  EXPECT_FALSE(leading_string(huge.data(), huge.size()));
  const std::vector<std::uint8_t> appendable{0, 0x09, 0, 0, 3, 0, 0, 0, 'a', 'b', 0};  // D_CDR2_LE
  EXPECT_FALSE(leading_string(appendable.data(), appendable.size()));
  EXPECT_FALSE(leading_string(good.data(), 4));
  EXPECT_FALSE(leading_string(nullptr, 0));
}

// Two filtered readers (one by list, one by LIKE) and one writer of six subjects over real
// loopback transports: each reader gets exactly its subjects, every sample of them.
TEST(IdFilterDds, FilteredReadersReceiveExactlyTheirSubjects) {
  test::disable_intraprocess_delivery();
  auto pub = test::make_participant(156, "idfilter-pub");
  auto sub = test::make_participant(156, "idfilter-sub");
  Topic<msg::JointStatePubSubType> pub_topic(pub, "gaitcast/test/idfilter");
  Topic<msg::JointStatePubSubType> sub_topic(sub, "gaitcast/test/idfilter");
  std::mutex mutex;
  std::multiset<std::string> listed, matched;
  auto collect_into = [&mutex](std::multiset<std::string>& ids) {
    return [&mutex, &ids](msg::JointState&& s, const fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex);
      ids.insert(s.subject_id().to_string());
    };
  };
  Reader<msg::JointStatePubSubType> by_list(
      sub_topic.filtered("gaitcast/test/idfilter/list", "subject_id = %0 OR subject_id = 'b2'", {"'a1'"}),
      StreamKind::kEstimate, collect_into(listed));
  Reader<msg::JointStatePubSubType> by_pattern(sub_topic.filtered("gaitcast/test/idfilter/like", "subject_id LIKE 'c%'", {}),
                                               StreamKind::kEstimate, collect_into(matched));
  Writer<msg::JointStatePubSubType> writer(pub_topic, StreamKind::kEstimate);
  ASSERT_TRUE(writer.wait_for_readers(2, 10s));
  const std::vector<std::string> ids{"a1", "a10", "b2", "c3", "cc4", "d5"};
  constexpr int kRounds = 5;
  for (int r = 1; r <= kRounds; ++r) {
    for (const auto& id : ids) {
      msg::JointState s;
      s.subject_id(id);
      s.seq(static_cast<std::uint64_t>(r));
      ASSERT_EQ(writer.write(s), WriteStatus::kOk);
    }
  }
  ASSERT_TRUE(test::wait_until(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return listed.size() >= 2 * kRounds && matched.size() >= 2 * kRounds;
      },
      5s));
  std::this_thread::sleep_for(200ms);  // anything that should not arrive has had its chance
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(listed, (std::multiset<std::string>{"a1", "a1", "a1", "a1", "a1", "b2", "b2", "b2", "b2", "b2"}));
  EXPECT_EQ(matched, (std::multiset<std::string>{"c3", "c3", "c3", "c3", "c3", "cc4", "cc4", "cc4", "cc4", "cc4"}));
  EXPECT_EQ(sub_topic.deserialize_failures(), 0u);
}

TEST(IdFilterDds, AnExpressionOutsideTheSubsetOrOnAnotherFieldThrows) {
  auto p = test::make_participant(157, "idfilter-bad");
  Topic<msg::JointStatePubSubType> joints(p, "gaitcast/test/idfilter-bad");
  Topic<msg::ServiceStatusPubSubType> statuses(p, "gaitcast/test/idfilter-status");
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const DdsError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { joints.filtered("f1", "seq > 3", {}); }).find("unexpected character"), std::string::npos);
  EXPECT_NE(message([&] { joints.filtered("f2", "client_id = 'x'", {}); }).find("subject_id only"), std::string::npos);
  EXPECT_NE(message([&] { statuses.filtered("f3", "service = 'x'", {}); }).find("no id field"), std::string::npos);
  // A good one still works on the same participant afterwards.
  EXPECT_EQ(message([&] { joints.filtered("f4", "subject_id = 'x'", {}); }), "no exception");
}

}  // namespace
}  // namespace gaitcast::dds
