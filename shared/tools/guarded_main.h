/// @file
/// The tools' last line of defence (issue 14): bad input is reported where it is found, but an
/// exception that still escapes `main` (memory exhausted, a library's exception, a bug) would be
/// std::terminate's abort without a word. Each tool's main is
///   int main(int argc, char** argv) { return vireo::tools::guarded_main("vireo-x", run, argc,
///   argv); }
/// which prints "vireo-x: internal error: <what>" on one line and returns exit code 1.
#pragma once

#include <cstdio>
#include <exception>
#include <string>

namespace vireo::tools {

template <class Run>
int guarded_main(const char* tool, Run&& run, int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& c : what) {
      if (c == '\n' || c == '\r') c = ' ';  // one line (OpenCV's messages end in a newline)
    }
    while (!what.empty() && what.back() == ' ') what.pop_back();
    std::fprintf(stderr, "%s: internal error: %s\n", tool, what.c_str());
  } catch (...) {
    std::fprintf(stderr, "%s: internal error: unknown exception\n", tool);
  }
  return 1;
}

}  // namespace vireo::tools
