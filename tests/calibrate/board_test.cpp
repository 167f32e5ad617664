// The board spec, its object points and the pose argument.
#include <gtest/gtest.h>

#include "calibrate/board.h"
#include "calibrate/sensor.h"

namespace vireo::calibrate {
namespace {

TEST(Board, ParsesColsByRows) {
  auto b = parse_board("9x6", 0.025);
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(b->cols, 9);
  EXPECT_EQ(b->rows, 6);
  EXPECT_EQ(b->corners(), 54);
  EXPECT_EQ(b->square_m, 0.025);
  EXPECT_TRUE(parse_board("7X5", 0.1).ok());
}

TEST(Board, RejectsMalformedSpecsInOneLine) {
  for (const char* s : {"9-6", "9x", "x6", "9x6x2", "a x b", "", "9x6 "}) {
    auto b = parse_board(s, 0.025);
    ASSERT_FALSE(b.ok()) << s;
    EXPECT_EQ(b.error(),
              "--board '" + std::string(s) + "': expected COLSxROWS (inner corners), e.g. 9x6");
  }
  EXPECT_EQ(parse_board("1x6", 0.025).error(), "--board '1x6': need at least 2x2 inner corners");
  EXPECT_FALSE(parse_board("9x6", 0).ok());
  EXPECT_FALSE(parse_board("9x6", -1).ok());
}

TEST(Board, ObjectPointsRowByRow) {
  const auto p = object_points({3, 2, 0.5});
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[1], cv::Point3d(0.5, 0, 0));
  EXPECT_EQ(p[3], cv::Point3d(0, 0.5, 0));
  EXPECT_EQ(p[5], cv::Point3d(1.0, 0.5, 0));
}

TEST(Pose, TranslationOrFullMatrix) {
  auto t = parse_pose("0.1,-0.2,0.3", "--T-BS");
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t->translation(), geometry::Vec3(0.1, -0.2, 0.3));
  auto m = parse_pose("0,-1,0,1, 1,0,0,2, 0,0,1,3, 0,0,0,1", "--T-BS");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->translation(), geometry::Vec3(1, 2, 3));
  EXPECT_EQ(m->linear()(0, 1), -1);
  EXPECT_FALSE(parse_pose("1,2", "--T-BS").ok());
  EXPECT_FALSE(parse_pose("2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1", "--T-BS").ok());  // not a rotation
  EXPECT_EQ(parse_pose("a,b,c", "--T-BS").error(),
            "--T-BS 'a,b,c': expected 16 numbers (4x4 row-major) or 3 (x,y,z metres)");
}

}  // namespace
}  // namespace vireo::calibrate
