// The omni mask from a rendered simulator frame: the rim and centre circles against the
// renderer's own rig, and the mask against the renderer's mask (Simulator::mask()).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>

#include "calibrate/mask.h"
#include "geometry/frames.h"
#include "sim/simulator.h"

namespace vireo::calibrate {
namespace {

struct Frame {
  cv::Mat image, mask;
  sim::CameraSpec spec;
};

// The first omni frame of a hover over the default world, only the omni camera on.
Frame omni_frame(double du_px, double dv_px, double rim_px, double centre_px) {
  sim::Scenario s = sim::default_scenario();
  s.duration_s = 0.2;
  for (sim::CameraSpec& c : s.cameras) {
    c.enabled = c.name == "cam_omni";
    if (c.name == "cam_omni") {
      c.omni.cu += du_px;
      c.omni.cv += dv_px;
      c.omni_rig.rim_radius_px = rim_px;
      c.omni_rig.centre_radius_px = centre_px;
    }
  }
  sim::SimulatorOptions o;
  o.duration_s = 0.2;
  o.seed = 5;
  sim::Simulator sim(s, o);
  Frame f;
  while (auto e = sim.next()) {
    if (auto* c = std::get_if<sim::CameraFrame>(&*e)) {
      f.image = c->image;
      f.spec = sim.cameras()[c->camera_index];
      f.mask = sim.mask(c->camera_index);
      break;
    }
  }
  return f;
}

// Pixels near a strut (its angular half width plus 1 degree): excluded when no polygon is given.
cv::Mat strut_zone(const Frame& f) {
  cv::Mat z(f.mask.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < z.rows; ++v) {
    for (int u = 0; u < z.cols; ++u) {
      const auto r = f.spec.omni.lift({static_cast<double>(u), static_cast<double>(v)});
      if (!r) continue;
      const double az = std::atan2(r->y(), r->x());
      for (double s : f.spec.omni_rig.strut_azimuths_rad) {
        const double d = std::abs(std::remainder(az - s, 2 * geometry::kPi));
        if (d < f.spec.omni_rig.strut_half_width_rad + geometry::rad(1))
          z.at<std::uint8_t>(v, u) = 255;
      }
    }
  }
  return z;
}

// A strut as a thin quadrilateral from the centre to beyond the rim (what a user would click).
Polygon strut_polygon(const Frame& f, double azimuth_rad) {
  const camera::OmniCamera& c = f.spec.omni;
  const double w = f.spec.omni_rig.strut_half_width_rad + geometry::rad(0.3);
  Polygon p;
  for (const auto& [theta_deg, side] :
       {std::pair{5.0, -1.0}, std::pair{5.0, 1.0}, std::pair{125.0, 1.0}, std::pair{125.0, -1.0}}) {
    const double th = geometry::rad(theta_deg), az = azimuth_rad + side * w;
    const auto px =
        c.project({std::sin(th) * std::cos(az), std::sin(th) * std::sin(az), std::cos(th)});
    p.emplace_back(px->x(), px->y());
  }
  return p;
}

double agreement(const cv::Mat& a, const cv::Mat& b, const cv::Mat& exclude) {
  int same = 0, n = 0;
  for (int v = 0; v < a.rows; ++v) {
    for (int u = 0; u < a.cols; ++u) {
      if (!exclude.empty() && exclude.at<std::uint8_t>(v, u)) continue;
      ++n;
      same += (a.at<std::uint8_t>(v, u) != 0) == (b.at<std::uint8_t>(v, u) != 0);
    }
  }
  return static_cast<double>(same) / n;
}

void check(double du, double dv, double rim, double centre) {
  const Frame f = omni_frame(du, dv, rim, centre);
  ASSERT_FALSE(f.image.empty());
  auto c = find_mirror_circles(f.image);
  ASSERT_TRUE(c.ok()) << c.error();
  const double cu = f.spec.omni.cu, cv = f.spec.omni.cv;
  std::printf("rim    (%.2f, %.2f) r %.2f px vs (%.2f, %.2f) r %.2f, %d points, residual %.2f\n",
              c->rim.cu, c->rim.cv, c->rim.radius_px, cu, cv, rim, c->rim.points,
              c->rim.residual_px);
  ASSERT_TRUE(c->centre.has_value());
  std::printf("centre (%.2f, %.2f) r %.2f px vs r %.2f, %d points, residual %.2f\n", c->centre->cu,
              c->centre->cv, c->centre->radius_px, centre, c->centre->points,
              c->centre->residual_px);
  // Measured: radii within 0.15 px, centres within 0.1 px of the renderer's.
  EXPECT_NEAR(c->rim.radius_px, rim, 1.5);
  EXPECT_NEAR(c->rim.cu, cu, 1.0);
  EXPECT_NEAR(c->rim.cv, cv, 1.0);
  EXPECT_NEAR(c->centre->radius_px, centre, 1.5);
  EXPECT_NEAR(c->centre->cu, cu, 1.0);
  EXPECT_NEAR(c->centre->cv, cv, 1.0);

  const cv::Mat plain = make_mask(f.image.size(), *c);
  const double a_plain = agreement(plain, f.mask, strut_zone(f));
  std::vector<Polygon> struts;
  for (double s : f.spec.omni_rig.strut_azimuths_rad) struts.push_back(strut_polygon(f, s));
  const cv::Mat with = make_mask(f.image.size(), *c, struts);
  const double a_with = agreement(with, f.mask, {});
  std::printf("mask agreement: %.3f %% off the struts, %.3f %% everywhere with strut polygons\n",
              100 * a_plain, 100 * a_with);
  EXPECT_GE(a_plain, 0.99);
  EXPECT_GE(a_with, 0.98);
  EXPECT_LT(cv::countNonZero(with), cv::countNonZero(plain));
}

TEST(OmniMask, FindsTheSimulatorRimAndCentre) {
  check(0, 0, 235, 40);
}

TEST(OmniMask, FollowsAnOffCentreMirrorOfOtherSize) {
  check(9.5, -6.25, 205, 55);
}

TEST(OmniMask, ABlackImageHasNoMirror) {
  auto c = find_mirror_circles(cv::Mat(480, 640, CV_8UC1, cv::Scalar(3)));
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().find("no dark rim"), std::string::npos) << c.error();
}

TEST(OmniMask, PolygonsParseOrSayWhy) {
  auto p = parse_polygon("1,2,3.5,4,5,6");
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 3u);
  EXPECT_EQ((*p)[1], cv::Point2d(3.5, 4));
  for (const char* bad : {"1,2,3,4", "1,2,3,4,5", "1,2,x,4,5,6", ""}) {
    auto q = parse_polygon(bad);
    ASSERT_FALSE(q.ok()) << bad;
    EXPECT_EQ(q.error(), "--add-polygon '" + std::string(bad) +
                             "': expected x1,y1,x2,y2,x3,y3[,...] (pixels, at least 3 points)");
  }
}

TEST(OmniMask, MaskIsTheRingMinusPolygons) {
  MirrorCircles c;
  c.rim = {50, 40, 30, 0, 0};
  c.centre = Circle{50, 40, 10, 0, 0};
  const cv::Mat m = make_mask({100, 80}, c, {{{50, 0}, {100, 0}, {100, 80}, {50, 80}}});
  EXPECT_EQ(m.at<std::uint8_t>(40, 25), 255);  // in the ring, left half
  EXPECT_EQ(m.at<std::uint8_t>(40, 45), 0);    // centre disc
  EXPECT_EQ(m.at<std::uint8_t>(40, 15), 0);    // beyond the rim
  EXPECT_EQ(m.at<std::uint8_t>(40, 75), 0);    // polygon
  EXPECT_EQ(m.at<std::uint8_t>(40, 30), 255);
  const cv::Mat shrunk = make_mask({100, 80}, c, {}, 2);
  EXPECT_EQ(shrunk.at<std::uint8_t>(40, 21), 0);  // 29 px out: beyond rim - 2
  EXPECT_EQ(m.at<std::uint8_t>(40, 21), 255);
}

}  // namespace
}  // namespace vireo::calibrate
