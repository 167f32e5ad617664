// vireo-score tracking: benchmark boxes, tracking.csv, and the OTB/UAV123 scores computed by hand.
#include "score/tracking_score.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace vireo::score {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("vireo-tracking-score-" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(ReadBoxes, ShiftsOneBasedBoxesAndReadsAbsentOnes) {
  const auto boxes = read_boxes(write("ok.txt", "11,21,30,40\r\nNaN,NaN,NaN,NaN\n\n5\t6\t7\t8\n"));
  ASSERT_TRUE(boxes) << boxes.error();
  ASSERT_EQ(boxes->size(), 3u);
  EXPECT_DOUBLE_EQ((*boxes)[0].x_px, 10);
  EXPECT_DOUBLE_EQ((*boxes)[0].y_px, 20);
  EXPECT_DOUBLE_EQ((*boxes)[0].width_px, 30);
  EXPECT_TRUE((*boxes)[0].present);
  EXPECT_FALSE((*boxes)[1].present);
  EXPECT_DOUBLE_EQ((*boxes)[2].x_px, 4);
  EXPECT_DOUBLE_EQ((*boxes)[2].height_px, 8);
}

TEST(ReadBoxes, NamesTheFileLineAndProblem) {
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {{"1,2,3,4\n1,2,3\n", ":2: needs 4 numbers x,y,w,h"},
               {"1,2,x,4\n", ":1: 'x' is not a number"},
               {"1,2,0,4\n", ":1: box 0x4 has no area"},
               {"1,2,3,4,5\n", ":1: needs 4 numbers x,y,w,h"},
               {"", ": no boxes"}};
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = write("bad" + std::to_string(i++) + ".txt", c.text);
    const auto boxes = read_boxes(path);
    ASSERT_FALSE(boxes) << c.text;
    EXPECT_EQ(boxes.error(), path + c.says);
  }
  EXPECT_EQ(read_boxes("/nonexistent/boxes.txt").error(), "/nonexistent/boxes.txt: cannot read");
}

TEST(ScoreTracking, PrecisionSuccessAndLostAsTheBenchmarksCountThem) {
  // Five frames of a 40 x 40 box at (100, 100) (0-based; centre 119.5, 119.5).
  const BenchmarkBox b{100, 100, 40, 40, true};
  const std::vector<BenchmarkBox> boxes(5, b);
  const std::vector<std::int64_t> stamps{0, 10, 20, 30, 40};
  const double c = 119.5;
  const std::vector<TrackedRow> rows{
      {0, true, c, c, 40, 40},          // exact: IoU 1, over every threshold but 1
      {10, true, c + 10, c, 40, 40},    // 10 px: inside 20 px; IoU 1200 / 2000 = 0.6
      {20, true, c + 30, c, 40, 40},    // 30 px: a miss; IoU 400 / 2800 = 0.143
      {30, false, NAN, NAN, NAN, NAN},  // lost
                                        // frame 40 has no row at all
  };
  const TrackingScore s = score_tracking(stamps, boxes, rows);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.lost, 2);
  EXPECT_EQ(s.missing_rows, 1);
  EXPECT_DOUBLE_EQ(s.precision_20, 2.0 / 5);
  // Thresholds 0, 0.05, ..., 1 (21): IoU 1 passes 20, 0.6 passes 12 (0 .. 0.55), 0.143 passes 3.
  EXPECT_NEAR(s.success_auc, (20 + 12 + 3) / (21.0 * 5), 1e-12);
  EXPECT_NEAR(s.mean_centre_error_px, 40.0 / 3, 1e-12);

  // Absent boxes are not scored; without box sizes there is no success score.
  std::vector<BenchmarkBox> some = boxes;
  some[3].present = some[4].present = false;
  std::vector<TrackedRow> centres(rows.begin(), rows.begin() + 3);
  for (auto& r : centres) r.box_w_px = r.box_h_px = NAN;
  const TrackingScore t = score_tracking(stamps, some, centres);
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.lost, 0);
  EXPECT_DOUBLE_EQ(t.precision_20, 2.0 / 3);
  EXPECT_TRUE(std::isnan(t.success_auc));
}

// A table saved on Windows (CRLF, a last line without a newline) reads as the agent's own; an
// infinity is refused: the agent writes nan for an invalid estimate, never inf.
TEST(ReadTrackingCsv, ReadsCrlfAndRefusesInfinity) {
  const auto crlf =
      read_tracking_csv(write("t6.csv", "timestamp_ns,u_px,v_px,valid\r\n5,1,2,1\r\n6,3,4,0"));
  ASSERT_TRUE(crlf) << crlf.error();
  ASSERT_EQ(crlf->size(), 2u);
  EXPECT_TRUE((*crlf)[0].valid);
  EXPECT_DOUBLE_EQ((*crlf)[1].v_px, 4);
  const std::string inf = write("t7.csv", "timestamp_ns,u_px,v_px,valid\n5,inf,2,1\n");
  EXPECT_EQ(read_tracking_csv(inf).error(), inf + ":2: field 'u_px': 'inf' is not a finite number");
}

TEST(ReadTrackingCsv, ReadsTheAgentsColumnsWithOrWithoutBoxSizes) {
  const auto with = read_tracking_csv(write(
      "t1.csv",
      "timestamp_ns,u_px,v_px,err_u_px,err_v_px,valid,box_w_px,box_h_px\n5,1.5,2.5,0,0,1,10,12\n"
      "6,nan,nan,nan,nan,0,nan,nan\n"));
  ASSERT_TRUE(with) << with.error();
  ASSERT_EQ(with->size(), 2u);
  EXPECT_EQ((*with)[0].stamp_ns, 5);
  EXPECT_TRUE((*with)[0].valid);
  EXPECT_DOUBLE_EQ((*with)[0].box_h_px, 12);
  EXPECT_FALSE((*with)[1].valid);
  const auto without =
      read_tracking_csv(write("t2.csv", "timestamp_ns,u_px,v_px,valid\n5,1,2,1\n"));
  ASSERT_TRUE(without) << without.error();
  EXPECT_TRUE(std::isnan((*without)[0].box_w_px));
  const std::string bad = write("t3.csv", "timestamp_ns,u_px,v_px,valid\n5,1,zz,1\n");
  EXPECT_EQ(read_tracking_csv(bad).error(), bad + ":2: field 'v_px': 'zz' is not a number");
  const std::string no_col = write("t4.csv", "timestamp_ns,u_px,valid\n");
  EXPECT_EQ(read_tracking_csv(no_col).error(), no_col + ":1: no column 'v_px'");
  // Finite but beyond int64 (the cast would be undefined), and not a time at all.
  for (const std::string stamp : {"1e30", "nan", "inf", "-5"}) {
    const std::string huge = write("t5.csv", "timestamp_ns,u_px,v_px,valid\n" + stamp + ",1,2,1\n");
    EXPECT_EQ(read_tracking_csv(huge).error(), huge + ":2: field 'timestamp_ns': '" + stamp +
                                                   "' is not a time (an integer of ns, 0 or more)");
  }
}

}  // namespace
}  // namespace vireo::score
