// Tracking speed, one 640x480 frame per iteration (run pinned to one core: taskset -c 0).
// Bar (issue 7): <= 1 ms per frame with <= 100 features. The target moves every frame, so the
// features, pyramids and appearance check all do real work; the baseline is the same LK done the
// plain way (calcOpticalFlowPyrLK on whole frames, 3 levels, 21x21, forward and backward).
#include "tracking/scenes.h"
#include "tracking/tracker.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

namespace vireo::tracking {
namespace {

constexpr std::int64_t kFrameNs = 33'333'333;

/// Thread CPU time of one frame; the smallest over a run is the `min_cpu_ms` counter.
class FrameTimer {
 public:
  void start() { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0_); }
  void stop() {
    timespec t1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    best_ms_ =
        std::min(best_ms_, (t1.tv_sec - t0_.tv_sec) * 1e3 + (t1.tv_nsec - t0_.tv_nsec) * 1e-6);
  }
  void report(benchmark::State& st) const { st.counters["min_cpu_ms"] = best_ms_; }

 private:
  timespec t0_{};
  double best_ms_ = 1e9;
};

/// A looping sequence of frames with the target circling: either a 120x100 textured target over
/// a textured background (some features fall on the background and are dropped as outliers), or
/// the whole textured frame translating (all 100 features stay inliers: the worst case).
struct Sequence {
  static constexpr int kFrames = 64;
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> centres;

  explicit Sequence(bool whole_frame) {
    const cv::Mat bg = testing::texture(cv::Size(640, 480), 1);
    const cv::Mat target = testing::texture(cv::Size(120, 100), 2);
    for (int i = 0; i < kFrames; ++i) {
      const double a = 2 * M_PI * i / kFrames;
      const cv::Point2d c(320 + 60 * std::cos(a), 240 + 40 * std::sin(a));
      cv::Mat f = whole_frame ? testing::shifted(bg, c.x - 380, c.y - 240)
                              : testing::compose(bg, target, c);
      testing::add_noise(f, 2.0, 10 + i);
      frames.push_back(f);
      centres.push_back(c);
    }
  }
};

const Sequence& sequence(bool whole_frame = false) {
  static const Sequence target(false), whole(true);
  return whole_frame ? whole : target;
}

// Selects a 120x100 box around centres[0] in frames[0], then tracks the frames round and
// round, timing each track() call; counters: inlier features and the worst centre error.
void track_frames(benchmark::State& st, const std::vector<cv::Mat>& frames,
                  const std::vector<cv::Point2d>& centres) {
  FrameRing ring(2);
  ring.push(frames[0], 0, 0);
  Tracker tracker;
  const Selection sel = tracker.select(ring, testing::box_at(centres[0], 120, 100), 0);
  if (!sel.accepted) {
    st.SkipWithError(sel.reason.c_str());
    return;
  }
  std::uint64_t id = 1;
  double features = 0, worst_px = 0;
  FrameTimer timer;
  for (auto _ : st) {
    const std::size_t k = id % frames.size();
    timer.start();
    const TrackResult r = tracker.track(frames[k], static_cast<std::int64_t>(id) * kFrameNs, id);
    timer.stop();
    if (r.state != TrackState::tracking) {
      st.SkipWithError(r.reason.c_str());
      return;
    }
    features += r.features;
    worst_px =
        std::max(worst_px, std::hypot(r.centre_px.x - centres[k].x, r.centre_px.y - centres[k].y));
    ++id;
  }
  st.counters["features"] = features / std::max<double>(1, st.iterations());
  st.counters["worst_err_px"] = worst_px;
  timer.report(st);
}

void track_frame(benchmark::State& st, bool whole_frame) {
  const Sequence& seq = sequence(whole_frame);
  track_frames(st, seq.frames, seq.centres);
}
BENCHMARK_CAPTURE(track_frame, target_over_background, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(track_frame, whole_frame_100_features, true)->Unit(benchmark::kMillisecond);

/// Real aerial imagery (opencv-doc's aero1.jpg): 640x480 frames cut from the photo at 1.25x by a
/// view circling 40 x 30 px (sub-pixel positions, warpPerspective), noise 2 and JPEG 70; a 120x100
/// box on the industrial site (~100 features, nearly all inliers: the whole view moves).
void track_frame_aerial(benchmark::State& st) {
  std::string path = VIREO_AERIAL_DATA_DIR;
  path += "/aero1.jpg";
  const cv::Mat photo = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (photo.empty()) {
    st.SkipWithError("aero1.jpg missing (opencv-doc; ./vireo setup installs it)");
    return;
  }
  constexpr int kFrames = Sequence::kFrames;
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> centres;
  const cv::Point2d spot(300, 255), look(330, 240);
  for (int i = 0; i < kFrames; ++i) {
    const double a = 2 * M_PI * i / kFrames;
    const cv::Point2d t(40 * std::cos(a) + 0.3, 30 * std::sin(a) + 0.7);
    const cv::Matx33d H(1.25, 0, 319.5 + t.x - 1.25 * look.x, 0, 1.25, 239.5 + t.y - 1.25 * look.y,
                        0, 0, 1);
    cv::Mat f;
    cv::warpPerspective(photo, f, cv::Mat(H), cv::Size(640, 480), cv::INTER_LINEAR,
                        cv::BORDER_REPLICATE);
    testing::add_noise(f, 2.0, 10 + i);
    std::vector<unsigned char> bytes;
    cv::imencode(".jpg", f, bytes, {cv::IMWRITE_JPEG_QUALITY, 70});
    frames.push_back(cv::imdecode(bytes, cv::IMREAD_GRAYSCALE));
    const cv::Vec3d c = H * cv::Vec3d(spot.x, spot.y, 1);
    centres.emplace_back(c[0], c[1]);
  }
  track_frames(st, frames, centres);
}
BENCHMARK(track_frame_aerial)->Unit(benchmark::kMillisecond);

/// The plain way: whole-frame pyramids built inside calcOpticalFlowPyrLK, 3 levels, 21x21,
/// forward and backward, on the same features.
void baseline_whole_frame_lk(benchmark::State& st) {
  const Sequence& seq = sequence();
  std::vector<cv::Point2f> pts, next, back;
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::goodFeaturesToTrack(seq.frames[0](cv::Rect(320, 180, 120, 100)), pts, 100, 0.01, 4);
  for (auto& p : pts) p += cv::Point2f(320, 180);
  int i = 0;
  FrameTimer timer;
  for (auto _ : st) {
    const cv::Mat& a = seq.frames[i % Sequence::kFrames];
    const cv::Mat& b = seq.frames[(i + 1) % Sequence::kFrames];
    timer.start();
    cv::calcOpticalFlowPyrLK(a, b, pts, next, status, err, cv::Size(21, 21), 3);
    cv::calcOpticalFlowPyrLK(b, a, next, back, status, err, cv::Size(21, 21), 3);
    timer.stop();
    benchmark::DoNotOptimize(back.data());
    ++i;
  }
  st.counters["features"] = static_cast<double>(pts.size());
  timer.report(st);
}
BENCHMARK(baseline_whole_frame_lk)->Unit(benchmark::kMillisecond);

/// Re-acquisition: one frame of search while lost (the window at its largest).
void search_while_lost(benchmark::State& st) {
  const Sequence& seq = sequence();
  FrameRing ring(2);
  ring.push(seq.frames[0], 0, 0);
  TrackerConfig cfg;
  cfg.reacquire_zncc = 1.01;  // never succeeds: keeps searching
  Tracker tracker(cfg);
  if (!tracker.select(ring, testing::box_at(seq.centres[0], 120, 100), 0).accepted) return;
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  std::uint64_t id = 1;
  for (; tracker.state() != TrackState::lost; ++id) {
    tracker.track(blank, static_cast<std::int64_t>(id) * kFrameNs, id);
  }
  id += 300;  // 10 s later: the window is at its maximum
  FrameTimer timer;
  for (auto _ : st) {
    timer.start();
    tracker.track(seq.frames[id % Sequence::kFrames], static_cast<std::int64_t>(id) * kFrameNs, id);
    timer.stop();
    ++id;
  }
  timer.report(st);
}
BENCHMARK(search_while_lost)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vireo::tracking
