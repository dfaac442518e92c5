// OpenSim .mot/.sto reading and folder loading (part of the test_trial_io target).
#include <gtest/gtest.h>

#include "data/trial_io.hpp"
#include "trial_fixtures.hpp"

namespace gaitcast {
namespace {

using test::contains;
using test::format_error;
using test::TempFolder;

// Right leg before left and extra columns, to prove columns are found by name.
const char* kLabels = "time\tpelvis_tilt\thip_flexion_r\tknee_angle_r\tankle_angle_r\thip_flexion_l\tknee_angle_l\t"
                      "ankle_angle_l\tlumbar_extension";

std::string motion_text(const std::string& in_degrees = "yes", const char* sep = "\t", int n = 300) {
  std::string s = "walk\nversion=1\nnRows=" + std::to_string(n) + "\nnColumns=9\n";
  if (!in_degrees.empty()) s += "inDegrees=" + in_degrees + "\n";
  s += "endheader\n";
  std::string labels = kLabels;
  if (std::string(sep) != "\t") {
    for (auto& c : labels) c = c == '\t' ? ' ' : c;
  }
  s += labels + "\n";
  for (int i = 0; i < n; ++i) {
    const double t = i / 100.0;
    // Channel values encode their column: hip_r 3, knee_r 4, ankle_r 5, hip_l 0, knee_l 1, ankle_l 2.
    const double v[9] = {t, -99, 30 + t, 40 + t, 50 + t, 0 + t, 10 + t, 20 + t, -99};
    for (int k = 0; k < 9; ++k) s += (k ? sep : "") + test::g6(v[k]);
    s += "\n";
  }
  return s;
}

const char* kEvents = "time_s,side,event\n0.2,L,IC\n1.2,L,IC\n0.7,R,IC\n1.7,R,IC\n";

TEST(OpenSim, ReadsMotColumnsByNameInDegrees) {
  TempFolder dir;
  dir.write("os01_walk.mot", motion_text());
  dir.write("os01_walk_events.csv", kEvents);
  const Trial t = read_trial(dir.file("os01_walk.mot"));
  EXPECT_EQ(t.subject_id, "os01");
  EXPECT_EQ(t.events_path, dir.file("os01_walk_events.csv"));
  EXPECT_NEAR(t.rate_hz, 100.0, 1e-6);
  const Eigen::Index r = 50;  // t = 0.5
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Left, Joint::Hip)), 0.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Left, Joint::Knee)), 10.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Left, Joint::Ankle)), 20.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Right, Joint::Hip)), 30.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Right, Joint::Knee)), 40.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(r, channel(Leg::Right, Joint::Ankle)), 50.5 * kDegToRad, 1e-9);
  EXPECT_EQ(t.events.size(), 4u);
}

TEST(OpenSim, StoInRadiansWithSpacesAndCrlf) {
  std::string text = motion_text("no", "  ");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Trial t = parse_opensim(crlf, kEvents, "os02_run.sto", "os02_run_events.csv");
  EXPECT_NEAR(t.angles_rad(50, channel(Leg::Right, Joint::Knee)), 40.5, 1e-9);
}

TEST(OpenSim, MissingInDegreesMeansDegreesAndKneeSignOption) {
  TrialReadOptions opt;
  opt.opensim_negate_knee = true;
  const Trial t = parse_opensim(motion_text(""), kEvents, "os03_x.mot", "os03_x_events.csv", opt);
  EXPECT_NEAR(t.angles_rad(50, channel(Leg::Left, Joint::Knee)), -10.5 * kDegToRad, 1e-9);
  EXPECT_NEAR(t.angles_rad(50, channel(Leg::Left, Joint::Hip)), 0.5 * kDegToRad, 1e-9);
}

TEST(OpenSim, MissingRequiredColumnIsNamed) {
  std::string text = motion_text();
  text.replace(text.find("knee_angle_l"), 12, "knee_angle_x");
  const auto e = format_error([&] { parse_opensim(text, kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 7u);
  EXPECT_TRUE(contains(e->message(), "missing required column 'knee_angle_l'")) << e->what();
}

TEST(OpenSim, DuplicateColumn) {
  std::string text = motion_text();
  text.replace(text.find("lumbar_extension"), 16, "hip_flexion_l");
  const auto e = format_error([&] { parse_opensim(text, kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message(), "duplicate column 'hip_flexion_l'");
}

TEST(OpenSim, MissingEndheader) {
  std::string text = motion_text();
  text.erase(text.find("endheader"), 10);
  const auto e = format_error([&] { parse_opensim(text, kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->message(), "missing 'endheader' line")) << e->what();
}

TEST(OpenSim, BadInDegreesValue) {
  const auto e = format_error([&] { parse_opensim(motion_text("maybe"), kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 5u);
  EXPECT_EQ(e->column(), 11u);
  EXPECT_EQ(e->message(), "inDegrees must be 'yes' or 'no', found 'maybe'");
}

TEST(OpenSim, RowErrors) {
  std::string text = motion_text();
  // Line 8 is the first data row; a bad value in an ignored column is not an error.
  const std::size_t row = text.find("\n0\t") + 1;
  std::string ignored = text;
  ignored.replace(ignored.find("-99", row), 3, "n/a");
  EXPECT_NO_THROW(parse_opensim(ignored, kEvents, "os.mot", "os_events.csv"));

  std::string bad = text;
  const std::size_t pos = bad.find("\t10\t", row) + 1;  // knee_angle_l of the first row
  bad.replace(pos, 2, "xx");
  auto e = format_error([&] { parse_opensim(bad, kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 8u);
  EXPECT_EQ(e->column(), pos - row + 1);
  EXPECT_EQ(e->message(), "non-numeric value 'xx' in column 'knee_angle_l'");

  std::string short_row = text;
  short_row.erase(short_row.find("\t-99\n", row), 4);
  e = format_error([&] { parse_opensim(short_row, kEvents, "os.mot", "os_events.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line(), 8u);
  EXPECT_EQ(e->message(), "wrong number of columns: expected 9 (as in the labels on line 7), found 8");
}

// A folder with every kind of file the loader must account for.
struct MixedFolder {
  TempFolder dir;
  MixedFolder() {
    const std::string good = test::join_rows(test::angle_rows());
    dir.write("s02_a.csv", good);
    dir.write("s02_a_events.csv", test::good_events());
    dir.write("s01_b.MOT", motion_text());
    dir.write("s01_b_events.csv", kEvents);
    auto rows = test::angle_rows();
    rows[4] = "0.0333333,1,2,nan,4,5,6";
    dir.write("s03_bad.csv", test::join_rows(rows));
    dir.write("s03_bad_events.csv", test::good_events());
    dir.write("s04_lost_events.csv", test::good_events());
    dir.write("s05_x.csv", good);
    dir.write("s05_x_events.csv", test::good_events());
    dir.write("s05_x_truth.csv", "time_s,s_l,s_r,stride_time_s\n");
    dir.write("README.md", "not a trial\n");
    std::filesystem::create_directory(dir.path() / "nested");
    dir.write("nested/s09_deep.csv", good);
  }
};

TEST(Dataset, ReportsUsedRejectedAndCompanionFiles) {
  MixedFolder m;
  const Dataset ds = load_dataset({m.dir.path().string()});
  EXPECT_EQ(ds.report.used(), 3u);
  EXPECT_EQ(ds.report.rejected(), 2u);
  EXPECT_EQ(ds.report.companions(), 5u);
  EXPECT_EQ(ds.report.entries.size(), 10u);
  ASSERT_EQ(ds.trials.size(), 3u);
  EXPECT_EQ(ds.trials[0].trial_name, "s01_b");
  EXPECT_EQ(ds.trials[1].trial_name, "s02_a");
  EXPECT_EQ(ds.trials[2].trial_name, "s05_x");
  EXPECT_EQ(ds.subjects(), (std::vector<std::string>{"s01", "s02", "s05"}));
  const std::string summary = ds.report.summary();
  EXPECT_TRUE(contains(summary, "used 3 trials of 3 subjects, rejected 2, 5 companion files")) << summary;
  EXPECT_TRUE(contains(summary, "s03_bad.csv:6:")) << summary;
  EXPECT_TRUE(contains(summary, "non-finite value 'nan' (NaN/Inf) in column 'ankle_l'")) << summary;
  EXPECT_TRUE(contains(summary, "orphan events file")) << summary;
  for (const auto& e : ds.report.entries) {
    EXPECT_FALSE(contains(e.path, "nested")) << "not recursive";
    EXPECT_FALSE(contains(e.path, "README")) << "not a candidate";
    if (e.companion) {
      EXPECT_TRUE(contains(e.reason, "companion file")) << e.path;
    }
  }
}

TEST(Dataset, SeveralFoldersAndFolderErrors) {
  MixedFolder a;
  TempFolder b;
  b.write("s00_z.csv", test::join_rows(test::angle_rows()));
  b.write("s00_z_events.csv", test::good_events());
  const Dataset ds = load_dataset({a.dir.path().string(), b.path().string()});
  EXPECT_EQ(ds.trials.size(), 4u);
  EXPECT_EQ(ds.trials.front().subject_id, "s00");

  EXPECT_THROW(load_dataset({}), std::runtime_error);
  try {
    load_dataset({b.path().string(), (b.path() / "missing").string()});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "data folder not found")) << e.what();
  }
  EXPECT_THROW(load_dataset({b.path().string(), b.path().string() + "/."}), std::runtime_error);
  TempFolder empty;
  empty.write("bad_1.csv", "garbage\n");
  try {
    load_dataset({empty.path().string()});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "no usable trial")) << e.what();
    EXPECT_TRUE(contains(e.what(), "wrong header")) << "the summary says why";
  }
}

TEST(Dataset, RealDataLoadsEveryFile) {
  const std::filesystem::path shared = std::filesystem::path(GAITCAST_SHARED_DIR) / "data";
  if (!std::filesystem::is_directory(shared / "cmu-walk") || !std::filesystem::is_directory(shared / "wbds-treadmill")) {
    GTEST_SKIP() << "../shared/data not found: skipping real-data test";
  }
  const Dataset cmu = load_dataset({(shared / "cmu-walk").string()});
  EXPECT_EQ(cmu.report.rejected(), 0u) << cmu.report.summary();
  EXPECT_EQ(cmu.trials.size(), 69u);
  EXPECT_EQ(cmu.report.companions(), 69u);
  EXPECT_EQ(cmu.subjects().size(), 14u);
  for (const auto& t : cmu.trials) EXPECT_NEAR(t.rate_hz, 120.0, 0.01) << t.path;

  const Dataset wbds = load_dataset({(shared / "wbds-treadmill").string()});
  EXPECT_EQ(wbds.report.rejected(), 0u) << wbds.report.summary();
  ASSERT_EQ(wbds.trials.size(), 1u);
  EXPECT_NEAR(wbds.trials[0].rate_hz, 150.0, 0.01);
  EXPECT_NEAR(wbds.trials[0].duration_s(), 29.9933, 1e-9);
}

}  // namespace
}  // namespace gaitcast
