// vireo-check-omni-horizon DIR [CAMERA]: the independent geometric check of a dataset's omni
// images against cv::omnidir (see omni_horizon_check.h). Prints one line per frame and a summary;
// exits 1 when the spread exceeds 2 px in any frame.
#include <cstdio>
#include <cstdlib>

#include "io/omni_horizon_check.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: vireo-check-omni-horizon DATASET_DIR [CAMERA] [--frames]\n");
    return 2;
  }
  vireo::io::check::HorizonOptions o;
  bool per_frame = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--frames") {
      per_frame = true;
    } else {
      o.camera = argv[i];
    }
  }
  const auto r = vireo::io::check::check_omni_horizon(argv[1], o);
  if (!r.error.empty()) {
    std::fprintf(stderr, "vireo-check-omni-horizon: %s\n", r.error.c_str());
    return 2;
  }
  if (per_frame) {
    for (const auto& f : r.frames) {
      std::printf("%lld lines %d median %+.2f px spread(P5-P95) %.2f px range %.2f px\n",
                  f.stamp_ns, f.lines, f.median_px, f.spread_px, f.range_px);
    }
  }
  std::printf(
      "%zu frames: horizon offset spread (P5..P95 around the ring) median %.2f px, P95 %.2f px, "
      "max %.2f px; max range (all lines) %.2f px; median offset %+.2f px\n",
      r.frames.size(), r.median_spread_px, r.p95_spread_px, r.max_spread_px, r.max_range_px,
      r.median_offset_px);
  return r.max_spread_px <= 2.0 ? 0 : 1;
}
