// Mirror presets of the paper's Table 1.
#include "camera/omni.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vireo::camera {
namespace {

TEST(MirrorPresets, PapersHyperbolicMirror) {
  // d = 100 mm, 4p = 19.646 mm (paper §3.5): xi = 0.9952, psi = 1.0930 (not 0.981, which comes
  // from reading 4p^2 as (4p)^2).
  const MirrorParameters m = mirror_parameters(MirrorKind::hyperbolic, 0.100, 0.019646);
  EXPECT_NEAR(m.xi, 0.9952, 5e-5);
  EXPECT_NEAR(m.psi, 1.0930, 5e-5);
  const double wrong = 0.100 / std::sqrt(0.100 * 0.100 + 0.019646 * 0.019646);
  EXPECT_NEAR(wrong, 0.981, 1e-3);
  EXPECT_GT(std::abs(m.xi - wrong), 0.01);
}

TEST(MirrorPresets, TableOne) {
  const double d = 0.08, fp = 0.02, p = fp / 4, n = std::sqrt(d * d + 4 * p * p);
  const MirrorParameters para = mirror_parameters(MirrorKind::parabolic, d, fp);
  EXPECT_DOUBLE_EQ(para.xi, 1.0);
  EXPECT_DOUBLE_EQ(para.psi, 1 + 2 * p);
  const MirrorParameters hyp = mirror_parameters(MirrorKind::hyperbolic, d, fp);
  EXPECT_DOUBLE_EQ(hyp.xi, d / n);
  EXPECT_DOUBLE_EQ(hyp.psi, (d + 2 * p) / n);
  const MirrorParameters ell = mirror_parameters(MirrorKind::elliptical, d, fp);
  EXPECT_DOUBLE_EQ(ell.xi, d / n);
  EXPECT_DOUBLE_EQ(ell.psi, (d - 2 * p) / n);
  const MirrorParameters pla = mirror_parameters(MirrorKind::planar, d, fp);
  EXPECT_DOUBLE_EQ(pla.xi, 0.0);
  EXPECT_DOUBLE_EQ(pla.psi, 1.0);
}

TEST(MirrorPresets, FocalLengthsCarryPsiMinusXiAndTheMirrorFlip) {
  const OmniCamera c =
      from_mirror(MirrorKind::hyperbolic, 0.100, 0.019646, 1500, 640, 480, 320, 240);
  const MirrorParameters m = mirror_parameters(MirrorKind::hyperbolic, 0.100, 0.019646);
  EXPECT_DOUBLE_EQ(c.xi, m.xi);
  EXPECT_DOUBLE_EQ(c.fu, 1500 * (m.psi - m.xi));
  EXPECT_DOUBLE_EQ(c.fv, -c.fu);  // Mc = diag(psi - xi, xi - psi, 1): the image is mirrored
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.cu, 320);
  // A point to the right (+y) of a level, z-down camera appears above the centre (mirror image).
  EXPECT_LT(c.project({0, 1, 0.2})->y(), 240);
  EXPECT_GT(c.project({1, 0, 0.2})->x(), 320);
  // Planar mirror: a pinhole camera with a mirrored image.
  const OmniCamera plane = from_mirror(MirrorKind::planar, 0, 0, 500, 640, 480, 320, 240);
  EXPECT_EQ(plane.xi, 0);
  EXPECT_DOUBLE_EQ(plane.fu, 500);
  EXPECT_DOUBLE_EQ(plane.fv, -500);
}

TEST(MirrorPresets, PaperCameraPutsTheHorizonInsideTheImage) {
  const OmniCamera c = paper_omni_camera();
  EXPECT_NEAR(c.fu / c.xi, 159.3, 0.5);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.cu, 319.5);
  EXPECT_DOUBLE_EQ(c.cv, 239.5);
}

}  // namespace
}  // namespace vireo::camera
