// The map between the live view's widget coordinates and full-resolution frame pixels, and the
// video age / rate arithmetic behind the overlay label.
#include <gtest/gtest.h>

#include "live/frame_mapping.h"
#include "live/video_status.h"

namespace vireo::gstest {
namespace {

using gslive::FrameMapping;

TEST(FrameMapping, PillarboxesAWideWidgetAndMapsCornersToCorners) {
  // A 320x240 thumbnail of a 640x480 frame in a 1000x600 widget: drawn 800x600, 100 px bars.
  const FrameMapping m(QSizeF(1000, 600), QSizeF(320, 240), QSizeF(640, 480));
  ASSERT_TRUE(m.valid());
  EXPECT_EQ(m.imageRect(), QRectF(100, 0, 800, 600));
  EXPECT_DOUBLE_EQ(m.widgetPerFramePx(), 1.25);
  EXPECT_EQ(m.toFrame(QPointF(100, 0)), QPointF(0, 0));
  EXPECT_EQ(m.toFrame(QPointF(900, 600)), QPointF(640, 480));
  EXPECT_EQ(m.toFrame(QPointF(500, 300)), QPointF(320, 240));
  EXPECT_EQ(m.toWidget(QPointF(64, 48)), QPointF(180, 60));
  EXPECT_FALSE(m.onImage(QPointF(50, 300)));
  EXPECT_TRUE(m.onImage(QPointF(150, 300)));
}

TEST(FrameMapping, LetterboxesATallWidget) {
  // 4:3 picture in a 400x900 widget: drawn 400x300 centred vertically, 300 px bars.
  const FrameMapping m(QSizeF(400, 900), QSizeF(160, 120), QSizeF(1280, 960));
  EXPECT_EQ(m.imageRect(), QRectF(0, 300, 400, 300));
  EXPECT_EQ(m.toFrame(QPointF(200, 450)), QPointF(640, 480));
  EXPECT_EQ(m.toFrame(QPointF(0, 300)), QPointF(0, 0));
}

TEST(FrameMapping, RoundTripsPointsAndBoxesAtManySizes) {
  const QSizeF fulls[] = {{640, 480}, {752, 480}, {320, 240}, {1920, 1080}};
  const QSizeF widgets[] = {{333, 777}, {1024, 600}, {641, 479}, {200, 200}};
  for (const QSizeF full : fulls) {
    const QSizeF thumb(320, std::round(full.height() * 320 / full.width()));
    for (const QSizeF widget : widgets) {
      const FrameMapping m(widget, thumb, full);
      ASSERT_TRUE(m.valid());
      // The drawn picture keeps the thumbnail's aspect and touches two sides of the widget.
      EXPECT_NEAR(m.imageRect().width() / m.imageRect().height(), thumb.width() / thumb.height(),
                  1e-9);
      EXPECT_TRUE(std::abs(m.imageRect().width() - widget.width()) < 1e-9 ||
                  std::abs(m.imageRect().height() - widget.height()) < 1e-9);
      for (const QPointF f : {QPointF(0, 0), QPointF(17.5, 3.25), QPointF(full.width(), 1),
                              QPointF(full.width() / 2, full.height())}) {
        const QPointF back = m.toFrame(m.toWidget(f));
        EXPECT_NEAR(back.x(), f.x(), 1e-9);
        EXPECT_NEAR(back.y(), f.y(), 1e-9);
      }
      const QRectF box(100, 50, 64, 48);  // a selection in frame pixels
      const QRectF back = m.toFrame(m.toWidget(box));
      EXPECT_NEAR(back.x(), box.x(), 1e-9);
      EXPECT_NEAR(back.width(), box.width(), 1e-9);
      EXPECT_NEAR(back.height(), box.height(), 1e-9);
    }
  }
}

TEST(FrameMapping, IsInvalidWithoutAPictureOrRoom) {
  EXPECT_FALSE(FrameMapping().valid());
  EXPECT_FALSE(FrameMapping(QSizeF(0, 100), QSizeF(320, 240), QSizeF(640, 480)).valid());
  EXPECT_FALSE(FrameMapping(QSizeF(100, 100), QSizeF(), QSizeF(640, 480)).valid());
  EXPECT_FALSE(FrameMapping(QSizeF(100, 100), QSizeF(320, 240), QSizeF()).valid());
}

TEST(VideoAge, IsTimeSinceArrivalPlusEncodePlusHalfTheRtt) {
  // Arrived 100 ms ago, 3 ms in the encoder, RTT 40 ms: 100 + 3 + 20.
  EXPECT_DOUBLE_EQ(gslive::video_age_ms(1'100'000'000, 1'000'000'000, 3000, 40.f), 123.0);
  // Unknown RTT counts as 0.
  EXPECT_DOUBLE_EQ(gslive::video_age_ms(1'100'000'000, 1'000'000'000, 3000, -1.f), 103.0);
}

TEST(VideoAge, TurnsStaleAfterHalfASecondAndVeryStaleAfterTwo) {
  using gslive::VideoStatus;
  EXPECT_EQ(gslive::classify_age(0), VideoStatus::live);
  EXPECT_EQ(gslive::classify_age(500), VideoStatus::live);
  EXPECT_EQ(gslive::classify_age(501), VideoStatus::stale);
  EXPECT_EQ(gslive::classify_age(2000), VideoStatus::stale);
  EXPECT_EQ(gslive::classify_age(2001), VideoStatus::very_stale);
}

TEST(RateMeter, MeasuresTheRateOverTheLastTwoSeconds) {
  gslive::RateMeter meter;
  EXPECT_EQ(meter.rate_hz(0), 0);
  // 10 Hz for 3 s, then 25 Hz for 2 s: at the end only the 25 Hz part is in the window.
  std::int64_t t = 0;
  for (int i = 0; i < 30; ++i, t += 100'000'000) meter.add(t);
  EXPECT_NEAR(meter.rate_hz(t - 100'000'000), 10.0, 1e-9);
  for (int i = 0; i < 50; ++i, t += 40'000'000) meter.add(t);
  EXPECT_NEAR(meter.rate_hz(t - 40'000'000), 25.0, 0.6);
  // Nothing for 3 s: no rate.
  EXPECT_EQ(meter.rate_hz(t + 3'000'000'000), 0);
}

}  // namespace
}  // namespace vireo::gstest
