#include "runtime/process_stats.h"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>

namespace vireo::runtime {
namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec / 1e6; };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

std::uint64_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size_pages = 0;
  std::uint64_t resident_pages = 0;
  statm >> size_pages >> resident_pages;
  return resident_pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace

ProcessSampler::Sample ProcessSampler::sample(std::int64_t now_ns) {
  Sample s;
  const double cpu = cpu_seconds();
  if (last_ns_ >= 0 && now_ns > last_ns_) {
    s.cpu_load_pct = static_cast<float>(100.0 * (cpu - last_cpu_s_) /
                                        (static_cast<double>(now_ns - last_ns_) / 1e9));
  }
  last_ns_ = now_ns;
  last_cpu_s_ = cpu;
  s.rss_bytes = rss_bytes();
  return s;
}

}  // namespace vireo::runtime
