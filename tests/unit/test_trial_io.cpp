// Trial reading/writing: every bad-input class gets its own message with file, line and column.
#include <gtest/gtest.h>

#include <random>

#include "data/trial_io.hpp"
#include "csv_case.hpp"

namespace gaitcast {
namespace {

TEST(TrialIo, ReadsValidCsvInRadiansWithUniformTime) {
  CsvCase c;
  const Trial t = c.read();
  EXPECT_EQ(t.subject_id, "s01");
  EXPECT_EQ(t.trial_name, "s01_walk");
  EXPECT_EQ(t.samples(), 300);
  EXPECT_NEAR(t.rate_hz, 120.0, 1e-3);
  EXPECT_DOUBLE_EQ(t.time_s(0), 0.0);
  EXPECT_NEAR(t.time_s(299), 299 / 120.0, 1e-5);
  EXPECT_NEAR(t.time_s(150) - t.time_s(149), t.dt(), 1e-12);  // stored on the uniform grid
  EXPECT_NEAR(t.angles_rad(0, channel(Leg::Left, Joint::Knee)), (30 + 30 * std::sin(1.0)) * kDegToRad, 1e-6);
  ASSERT_EQ(t.events.size(), 17u);
  for (std::size_t i = 1; i < t.events.size(); ++i) EXPECT_LE(t.events[i - 1].time_s, t.events[i].time_s);
  EXPECT_EQ(t.events.front().leg, Leg::Left);
  EXPECT_EQ(t.events.front().event, GaitEvent::IC);
}

TEST(TrialIo, AcceptsCrlfBomBlankLinesTrailingCommaAndPlusSign) {
  CsvCase c;
  c.rows[10].insert(0, "+");
  std::string text = "\xEF\xBB\xBF" + std::string(test::kHeader) + ",\r\n\r\n";
  for (auto& r : c.rows) text += r + ",\r\n";
  text += "   \r\n";
  c.dir.write("s01_walk.csv", text);
  c.dir.write("s01_walk_events.csv", c.events);
  const Trial t = read_trial(c.dir.file("s01_walk.csv"));
  EXPECT_EQ(t.samples(), 300);
  EXPECT_EQ(parse_trial_csv(test::join_rows(c.rows), c.events, "x_y.csv", "x_y_events.csv").samples(), 300);
}

TEST(TrialIo, MissingAnglesFile) {
  TempFolder dir;
  const auto e = format_error([&] { read_trial(dir.file("nope_01.csv")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), dir.file("nope_01.csv"));
  EXPECT_EQ(e->line(), 0u);
  EXPECT_EQ(e->column(), 0u);
  EXPECT_EQ(e->message(), "angles file not found");
  EXPECT_EQ(std::string(e->what()), dir.file("nope_01.csv") + ":0:0: angles file not found");
}

TEST(TrialIo, MissingEventsFile) {
  TempFolder dir;
  dir.write("s01_walk.csv", test::join_rows(test::angle_rows()));
  const auto e = format_error([&] { read_trial(dir.file("s01_walk.csv")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), dir.file("s01_walk_events.csv"));
  EXPECT_EQ(e->message(), "events file not found");
}

TEST(TrialIo, EmptyFileNamesExpectedHeader) {
  CsvCase c;
  c.rows.clear();
  c.header = "";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 1u);
  EXPECT_EQ(e->message(), std::string("empty file: expected header '") + test::kHeader + "'");
}

TEST(TrialIo, MissingHeader) {
  CsvCase c;
  c.header = "";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 1u);
  EXPECT_EQ(e->column(), 1u);
  EXPECT_TRUE(contains(e->message(), std::string("missing header: expected '") + test::kHeader + "'")) << e->what();
}

TEST(TrialIo, WrongHeaderPointsAtTheFirstWrongName) {
  CsvCase c;
  c.header = "time_s,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_x";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 1u);
  EXPECT_EQ(e->column(), col_of(c.header, "ankle_x"));
  EXPECT_TRUE(contains(e->message(), std::string("wrong header: expected '") + test::kHeader + "'")) << e->what();
  c.header = "time_s,hip_l,knee_l";  // too few names: column just past the end
  const auto short_header = c.error();
  ASSERT_TRUE(short_header);
  EXPECT_EQ(short_header->column(), c.header.size() + 1);
}

TEST(TrialIo, WrongColumnCount) {
  CsvCase c;
  c.rows[5] = "0.0416667,1,2,3,4,5";
  auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(5));
  EXPECT_EQ(e->column(), c.rows[5].size() + 1);
  EXPECT_EQ(e->message(), "wrong number of columns: expected 7, found 6");
  c.rows[5] = "0.0416667,1,2,3,4,5,6,7";
  e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->column(), col_of(c.rows[5], ",7") + 1);
  EXPECT_EQ(e->message(), "wrong number of columns: expected 7, found 8");
}

TEST(TrialIo, NonNumericCell) {
  CsvCase c;
  c.rows[7] = "0.0583333,1, 2x ,3,4,5,6";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(7));
  EXPECT_EQ(e->column(), col_of(c.rows[7], "2x"));
  EXPECT_EQ(e->message(), "non-numeric value '2x' in column 'knee_l'");
}

TEST(TrialIo, EmptyCell) {
  CsvCase c;
  c.rows[3] = "0.025,1,2,3,,5,6";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->column(), col_of(c.rows[3], ",,") + 1);
  EXPECT_EQ(e->message(), "empty cell in column 'hip_r'");
}

TEST(TrialIo, NanAndInfCells) {
  for (const std::string bad : {"nan", "NaN", "-inf", "Infinity"}) {
    CsvCase c;
    c.rows[9] = "0.075,1,2,3,4,5," + bad;
    const auto e = c.error();
    ASSERT_TRUE(e) << bad;
    EXPECT_EQ(e->line(), row_line(9));
    EXPECT_EQ(e->column(), c.rows[9].size() - bad.size() + 1);
    EXPECT_EQ(e->message(), "non-finite value '" + bad + "' (NaN/Inf) in column 'ankle_r'");
  }
}

TEST(TrialIo, HugeNumberIsOutOfRangeNotUb) {
  CsvCase c;
  c.rows[2] = "0.0166667,1e999,2,3,4,5,6";
  auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->column(), col_of(c.rows[2], "1e999"));
  EXPECT_EQ(e->message(), "value '1e999' out of the range of double in column 'hip_l'");
  c.rows[2] = "0.0166667," + std::string(5000, '9') + ",2,3,4,5,6";  // long but finite (1e5000 overflows)
  e = c.error();
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->message(), "out of the range of double")) << e->what();
  EXPECT_TRUE(contains(e->message(), "...")) << "long cells are truncated in messages";
}

TEST(TrialIo, NonIncreasingTime) {
  CsvCase c;
  c.rows[20] = c.rows[19];
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(20));
  EXPECT_EQ(e->column(), 1u);
  EXPECT_TRUE(contains(e->message(), "time not increasing")) << e->what();
  EXPECT_TRUE(contains(e->message(), "on line " + std::to_string(row_line(19)))) << e->what();
}

TEST(TrialIo, NonUniformTime) {
  CsvCase c;
  c.rows.erase(c.rows.begin() + 100);  // a dropped sample: one interval is 2 dt
  auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(100));
  EXPECT_EQ(e->column(), 1u);
  EXPECT_TRUE(contains(e->message(), "non-uniform time: interval 0.016667 s before this sample differs from the "
                                    "median interval 0.008333 s by 100"))
      << e->what();

  CsvCase jitter;  // 1 % jitter on one sample: far above print precision and tolerance
  jitter.rows[50].replace(0, jitter.rows[50].find(','), test::g6(50 / 120.0 + 0.01 / 120.0));
  e = jitter.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(50));
  TrialReadOptions lax;
  lax.uniform_time_tolerance = 0.05;
  EXPECT_NO_THROW(jitter.read(lax));
}

TEST(TrialIo, SixSignificantDigitTimesOfALongTrialAreUniform) {
  // 30 s at 150 Hz printed with %g: after 10 s the times have 4 decimals (29.9933), so single
  // intervals are off by up to 1.5 % of dt. This is print precision, not jitter.
  TempFolder dir;
  dir.write("long_01.csv", test::join_rows(test::angle_rows(4500, 150.0)));
  dir.write("long_01_events.csv", "time_s,side,event\n1,L,IC\n2,L,IC\n29.9933,R,IC\n");
  const Trial t = read_trial(dir.file("long_01.csv"));
  EXPECT_NEAR(t.rate_hz, 150.0, 1e-3);
  EXPECT_DOUBLE_EQ(t.events.back().time_s, t.time_s(4499));
}

TEST(TrialIo, FixedDecimalTimesAreUniform) {
  // "%.4f" at 120 Hz: intervals alternate 0.0083/0.0084 (1.2 % apart), all within print precision.
  CsvCase c;
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    char t[32];
    std::snprintf(t, sizeof t, "%.4f", i / 120.0);
    c.rows[i].replace(0, c.rows[i].find(','), t);
  }
  EXPECT_NEAR(c.read().rate_hz, 120.0, 0.01);
}

TEST(TrialIo, TrialShorterThanMinDuration) {
  CsvCase c;
  c.rows.resize(30);  // 0.24 s
  c.events = "time_s,side,event\n0.01,L,IC\n0.2,L,IC\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), row_line(29));
  EXPECT_TRUE(contains(e->message(), "trial too short: 0.241667 s (30 samples), need at least min_duration_s = 0.5 s"))
      << e->what();
  c.rows.resize(1);
  const auto one = c.error();
  ASSERT_TRUE(one);
  EXPECT_TRUE(contains(one->message(), "trial too short: 1 sample(s)")) << one->what();
}

TEST(TrialIo, TrialWithoutAFullStride) {
  CsvCase c;
  c.events = "time_s,side,event\n0.1,L,IC\n0.7,L,TO\n0.6,R,IC\n";
  const auto e = c.error();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), c.dir.file("s01_walk_events.csv"));
  EXPECT_EQ(e->line(), 4u);
  EXPECT_EQ(e->message(), "trial too short for one stride: need two IC events on one leg, found 1 left and 1 right");
  TrialReadOptions opt;
  opt.require_full_stride = false;
  EXPECT_EQ(c.read(opt).events.size(), 3u);
}

TEST(TrialIo, UnsupportedExtension) {
  const auto e = format_error([] { read_trial("/tmp/s01_walk.txt"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "unsupported file extension '.txt' (expected .csv, .mot or .sto)");
}

TEST(TrialIo, BadOptionsNameTheField) {
  TrialReadOptions opt;
  opt.uniform_time_tolerance = -1;
  try {
    parse_trial_csv("", "", "a.csv", "a_events.csv", opt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "TrialReadOptions.uniform_time_tolerance")) << e.what();
  }
}

TEST(TrialIo, WriteReadRoundTrip) {
  CsvCase c;
  const Trial original = c.read();
  TempFolder out;
  write_trial_csv(original, (out.path() / "sub").string());
  const Trial back = read_trial((out.path() / "sub" / "s01_walk.csv").string());
  EXPECT_EQ(back.subject_id, original.subject_id);
  EXPECT_EQ(back.trial_name, original.trial_name);
  EXPECT_DOUBLE_EQ(back.rate_hz, original.rate_hz);
  ASSERT_EQ(back.samples(), original.samples());
  EXPECT_LT((back.time_s - original.time_s).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((back.angles_rad - original.angles_rad).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(back.events.size(), original.events.size());
  for (std::size_t i = 0; i < back.events.size(); ++i) {
    EXPECT_DOUBLE_EQ(back.events[i].time_s, original.events[i].time_s);
    EXPECT_EQ(back.events[i].leg, original.events[i].leg);
    EXPECT_EQ(back.events[i].event, original.events[i].event);
  }
  EXPECT_FALSE(std::filesystem::exists(out.path() / "sub" / "s01_walk.csv.tmp"));
}

TEST(TrialIo, WriteRefusesTrialsThatCouldNotBeReadBack) {
  CsvCase c;
  Trial t = c.read();
  TempFolder out;
  t.angles_rad(3, 2) = std::nan("");
  EXPECT_THROW(write_trial_csv(t, out.path().string()), std::invalid_argument);
  t = c.read();
  t.trial_name = "../escape";
  EXPECT_THROW(write_trial_csv(t, out.path().string()), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(out.path() / "s01_walk.csv"));
}

TEST(TrialIo, PathHelpers) {
  EXPECT_EQ(events_path_for("/data/cmu39_07.csv"), "/data/cmu39_07_events.csv");
  EXPECT_EQ(events_path_for("WBDS19_T01.mot"), "WBDS19_T01_events.csv");
  EXPECT_EQ(subject_id_from_path("/data/cmu39_07.csv"), "cmu39");
  EXPECT_EQ(subject_id_from_path("/data/solo.mot"), "solo");
}

TEST(TrialIo, HostileInputGivesTrialFormatError) {
  const std::string events = test::good_events();
  const auto error_of = [&](const std::string& angles) {
    return format_error([&] { parse_trial_csv(angles, events, "h_1.csv", "h_1_events.csv"); });
  };
  auto e = error_of(std::string(test::kHeader) + "\n" + std::string(2 << 20, ','));  // a 2 MiB line
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 2u);
  EXPECT_EQ(e->message(), "wrong number of columns: expected 7, found " + std::to_string(2 << 20));  // the last comma is a trailing one
  e = error_of(std::string(test::kHeader) + "\n0,1,2,3" + std::string(1, '\0') + ",4,5,6\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "non-numeric value '3?' in column 'ankle_l'");
  e = error_of(std::string(test::kHeader) + "\r0,1,2,3,4,5,6\r");  // old Mac line ends: one long line
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->message(), "wrong header")) << e->what();
  e = error_of(std::string(test::kHeader) + "\n-1e308,1,2,3,4,5,6\n1e308,1,2,3,4,5,6\n");
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->message(), "gives no usable sampling interval")) << e->what();
  // A zero with an absurd exponent is a valid number; the precision bookkeeping must not overflow.
  auto rows = test::angle_rows();
  rows[0].replace(0, 1, "0e999999999999999999");
  EXPECT_EQ(parse_trial_csv(test::join_rows(rows), events, "h_1.csv", "h_1_events.csv").samples(), 300);
  std::string no_final_newline = test::join_rows(test::angle_rows());
  no_final_newline.pop_back();
  EXPECT_EQ(parse_trial_csv(no_final_newline, events, "h_1.csv", "h_1_events.csv").samples(), 300);
}

// Mutated valid files must give a Trial or a TrialFormatError, never UB or another exception
// (a cheap stand-in until the libFuzzer target exists).
TEST(TrialIo, MutatedInputNeverEscapesTrialFormatError) {
  const std::string base = test::join_rows(test::angle_rows(120));
  const std::string events = "time_s,side,event\n0.1,L,IC\n0.8,L,IC\n";
  std::mt19937 rng(7);
  const std::string alphabet = ",.-+eE0123456789\n\r\t naNIif\xff";
  int parsed = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(pos, 1 + rng() % 20); break;
        default: text.insert(pos, std::string(1 + rng() % 3, alphabet[rng() % alphabet.size()])); break;
      }
      if (text.empty()) text = "x";
    }
    try {
      const Trial t = parse_trial_csv(text, events, "fz_1.csv", "fz_1_events.csv");
      ASSERT_TRUE(t.angles_rad.allFinite());
      ++parsed;
    } catch (const TrialFormatError&) {
    }
  }
  EXPECT_GT(parsed, 0);  // some mutations are harmless (e.g. inside a number's last digit)
}

}  // namespace
}  // namespace gaitcast
