// vireo-fuzzy as a user runs it: eval, convert, surface, check, and bad arguments.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy/rule_text.h"
#include "fuzzy_io/formats.h"

namespace vireo::fuzzy {
namespace {

namespace fs = std::filesystem;
const fs::path kControllers = VIREO_CONTROLLERS_DIR;

struct Outcome {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vireo_fuzzy_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// `shell` runs before the tool in the same shell ("ulimit -v 300000 && ").
  Outcome run(const std::string& args, const std::string& stdin_text = "",
              const std::string& shell = "") {
    const fs::path in = dir_ / "stdin", out = dir_ / "stdout", err = dir_ / "stderr";
    std::ofstream(in) << stdin_text;
    // Under ThreadSanitizer, ignore what it finds in the third-party libraries vireo-fuzzy loads.
    const std::string cmd = shell +
                            "TSAN_OPTIONS=\"$TSAN_OPTIONS suppressions=" + VIREO_TSAN_SUPPRESSIONS +
                            "\" " + VIREO_FUZZY_BIN + " " + args + " < " + in.string() + " > " +
                            out.string() + " 2> " + err.string();
    const int raw = std::system(cmd.c_str());
    return Outcome{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  }
  fs::path dir_;
};

std::string pan() {
  return (kControllers / "pan.json").string();
}

TEST_F(Cli, CheckReportsAValidController) {
  const Outcome r = run("check " + pan());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("valid: 'pan' version 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("49 rules"), std::string::npos) << r.out;
}

TEST_F(Cli, CheckListsEveryProblemAndFails) {
  std::string text = slurp(kControllers / "pan.json");
  text.replace(text.find("[-320, 320]"), 11, "[320, -320]");
  text.replace(text.find("\"NB NB NB NB NM NS ZE\""), 22, "\"NB NB NB NB NM NS XX\"");
  std::ofstream(dir_ / "bad.json") << text;
  const Outcome r = run("check " + (dir_ / "bad.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("inputs[0].range: needs finite min < max, got 320, -320 [range_invalid]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("table.cells[0][6]: 'pan_cnt' has no term 'XX' [table_unknown_term]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("invalid (2 problems)"), std::string::npos) << r.err;
}

TEST_F(Cli, EvalReadsNamedColumnsInAnyOrderAndReportsClamping) {
  const Outcome r = run("eval " + pan(),
                        "timestamp_ns,derr_u_px_per_frame,err_u_px\n1,0,0\n2,-3.5,120\n3,0,900\n");
  ASSERT_EQ(r.status, 0) << r.err;
  auto d = fuzzy_io::read_file(kControllers / "pan.json");
  const auto c = Controller::compile(d->definition);
  std::ostringstream want;
  want << "pan_cnt\n";
  for (const auto& in : {std::array<double, 2>{0, 0}, {120, -3.5}, {900, 0}}) {
    double out[1];
    c->evaluate(in, out);
    want << format_number(out[0]) << "\n";
  }
  EXPECT_EQ(r.out, want.str());
  EXPECT_NE(r.err.find("ignoring columns timestamp_ns"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: err_u_px = 900 is outside [-320, 320]: clamped"), std::string::npos)
      << r.err;
}

TEST_F(Cli, EvalWritesNanWhereNoRuleFires) {
  std::ofstream(dir_ / "gap.fll")
      << "Engine: gap\nInputVariable: x\n  range: 0 10\n"
         "  lock-range: true\n  term: low Triangle 0 0 2\n"
         "OutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n"
         "  term: one Triangle 0 1 1\nRuleBlock: r\n"
         "  rule: if x is low then y is one\n";
  const Outcome r = run("eval -q " + (dir_ / "gap.fll").string(), "x\n5\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "y\nnan\n");
  EXPECT_EQ(r.err, "");
}

const fs::path kTestData = VIREO_FUZZY_TEST_DATA;

TEST_F(Cli, EvalRunsMatlabsTipperWhoseShouldersReachBeyondTheRange) {
  // trapmf [-2 0 1 3] and [7 9 10 12] on food's range [0 10]: refused before issue 13.
  const std::string tipper = (kTestData / "tipper.fis").string();
  const Outcome r = run("eval " + tipper, "service,food\n2,1\n4,5\n7,8\n1,2\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "tip");
  // MATLAB's documented evalfis outputs, within 1e-3 of the output range [0 30].
  for (double matlab : {7.0169, 14.4585, 20.3414, 5.5586}) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_NEAR(std::stod(line), matlab, 1e-3 * 30) << line;
  }
  EXPECT_EQ(r.err.find("term_param_outside_range"), std::string::npos) << r.err;
  // check accepts it; check --strict, the editor's rule, names the shoulders.
  const Outcome c = run("check " + tipper);
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("valid: 'tipper'"), std::string::npos) << c.out;
  const Outcome s = run("check --strict " + tipper);
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find("inputs[1].terms[0].params: term 'rancid': trapezoid: a, b, c, d must lie "
                       "in the range [0, 10], got -2, 0, 1, 3 [term_param_outside_range]"),
            std::string::npos)
      << s.err;
  EXPECT_NE(s.err.find("term 'delicious'"), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("invalid (2 problems)"), std::string::npos) << s.err;
  EXPECT_EQ(run("check --strict " + pan()).status, 0);
  EXPECT_EQ(run("surface " + tipper + " -o " + (dir_ / "tipper.png").string()).status, 0);
}

TEST_F(Cli, EvalRefusesAHeaderWithoutTheInputs) {
  const Outcome r = run("eval " + pan(), "err_u_px\n1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the header lacks the input derr_u_px_per_frame"), std::string::npos)
      << r.err;
}

TEST_F(Cli, EvalNamesTheLineColumnAndValueThatIsNotANumber) {
  const Outcome r = run("eval " + pan(), "err_u_px,derr_u_px_per_frame\r\n1,2\r\n3,x\r\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("eval: stdin:3: field 'derr_u_px_per_frame': 'x' is not a number"),
            std::string::npos)
      << r.err;
  const Outcome missing = run("eval " + pan(), "err_u_px,derr_u_px_per_frame\n1\n");
  EXPECT_NE(missing.err.find("stdin:2: field 'derr_u_px_per_frame': missing"), std::string::npos)
      << missing.err;
}

TEST_F(Cli, ConvertsBetweenFormatsAndBack) {
  const std::string fll = (dir_ / "pan.fll").string(), fis = (dir_ / "pan.fis").string(),
                    json = (dir_ / "back.json").string();
  ASSERT_EQ(run("convert " + pan() + " " + fll).status, 0);
  ASSERT_EQ(run("convert " + fll + " " + fis).status, 0);
  ASSERT_EQ(run("convert " + fis + " " + json).status, 0);
  const std::string csv = "err_u_px,derr_u_px_per_frame\n-250,10\n33.3,-7\n0,0\n190,150\n";
  const Outcome a = run("eval -q " + pan(), csv), b = run("eval -q " + json, csv);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(slurp(fll).find("defuzzifier: Centroid 100"), std::string::npos);
  const Outcome r =
      run("convert " + pan() + " " + (dir_ / "hi.fll").string() + " --resolution 10000");
  EXPECT_NE(slurp(dir_ / "hi.fll").find("Centroid 10000"), std::string::npos);
  EXPECT_NE(r.err.find("note: FLL has no units"), std::string::npos) << r.err;
}

TEST_F(Cli, SurfaceWritesAPng) {
  const fs::path png = dir_ / "surface.png";
  const Outcome r = run("surface " + pan() + " -o " + png.string() + " --width 640 --height 480");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

TEST_F(Cli, BadArgumentsExitNonZeroWithOneLine) {
  for (const std::string& args :
       std::vector<std::string>{"", "frobnicate x", "eval", "surface " + pan(),
                                "check /nonexistent.json", "convert a.json b.txt"}) {
    const Outcome r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    if (args != "check /nonexistent.json") {
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    }
  }
  const Outcome v = run("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out.rfind("vireo-fuzzy ", 0), 0u);
}

// ---- Bad input never crashes vireo-fuzzy (issue 14) -------------------------------------------

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kFllHead =
    "Engine: e\n  description: plain\nInputVariable: x\n  range: 0 1\n  lock-range: true\n"
    "  term: a Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 100\n"
    "  term: b Triangle 0 0.5 1\nRuleBlock: r\n";

TEST_F(Cli, ARuleNestedTooDeepIsAProblemNotAStackOverflow) {
  const fs::path fll = dir_ / "deep.fll";
  std::ofstream(fll) << kFllHead << "  rule: if " << repeat("not ", 100'000)
                     << "x is a then y is b\n";
  const Outcome r = run("check " + fll.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, fll.string() + ": line 12: column 260: nested 65 deep, at most 64 " +
                       "[limit_exceeded]\nvireo-fuzzy: " + fll.string() +
                       ": invalid (1 problem)\n");
}

TEST_F(Cli, FisCountsBeyondTheEngineLimitsAreProblems) {
  std::string text = slurp(kTestData / "tipper.fis");
  const auto at = text.find("NumInputs=2");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "NumInputs=1e9");
  const fs::path fis = dir_ / "huge.fis";
  std::ofstream(fis) << text;
  const Outcome r = run("check " + fis.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, fis.string() + ": line 9: [System] NumInputs=1e9: expected an integer 0..16 " +
                       "[limit_exceeded]\nvireo-fuzzy: " + fis.string() +
                       ": invalid (1 problem)\n");
}

TEST_F(Cli, ConvertRefusesInvalidUtf8NamingTheFileAndField) {
  // Latin-1 text: convert to JSON threw nlohmann::json's type_error 316 and aborted.
  const fs::path fll = dir_ / "latin1.fll";
  std::string text = kFllHead + "  rule: if x is a then y is b\n";
  text.replace(text.find("plain"), 5, "caf\xE9");
  std::ofstream(fll, std::ios::binary) << text;
  const Outcome r = run("convert " + fll.string() + " " + (dir_ / "out.json").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, fll.string() + ": line 2: description: invalid UTF-8 at byte offset 28 (0xE9) " +
                       "[syntax]\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));

  std::string fis_text = slurp(kTestData / "tipper.fis");
  const auto name = fis_text.find("Name='tipper'");
  ASSERT_NE(name, std::string::npos);
  fis_text.replace(name, 13, "Name='tipp\xE9r'");
  const fs::path fis = dir_ / "latin1.fis";
  std::ofstream(fis, std::ios::binary) << fis_text;
  const Outcome f = run("convert " + fis.string() + " " + (dir_ / "out.json").string());
  EXPECT_EQ(f.status, 1);
  EXPECT_EQ(f.err,
            fis.string() + ": line " +
                std::to_string(1 + std::count(fis_text.begin(),
                                              fis_text.begin() + static_cast<long>(name), '\n')) +
                ": [System] Name: invalid UTF-8 at byte offset " + std::to_string(name + 10) +
                " (0xE9) [syntax]\n");
}

TEST_F(Cli, SurfaceSizesAreBounded) {
  const std::string png = " -o " + (dir_ / "s.png").string();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--width 4097", "--width: Value 4097 not in range 480 to 4096"},
           {"--width 100000", "--width: Value 100000 not in range 480 to 4096"},
           {"--width 479", "--width: Value 479 not in range 480 to 4096"},
           {"--height 4097", "--height: Value 4097 not in range 360 to 4096"},
           {"--height -1", "--height: Value -1 not in range 360 to 4096"},
       }) {
    const Outcome r = run("surface " + pan() + png + " " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, "vireo-fuzzy: " + message + " (see --help)\n");
  }
  EXPECT_FALSE(fs::exists(dir_ / "s.png"));
}

TEST_F(Cli, SurfaceRefusesAFileNameWithoutAnImageFormat) {
  // cv::imwrite threw (and the tool aborted) after the whole evaluation.
  const Outcome r = run("surface " + pan() + " -o " + (dir_ / "s.txt").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "vireo-fuzzy: surface: cannot write '" + (dir_ / "s.txt").string() +
                       "': not an image format (use .png)\n");
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

TEST_F(Cli, AnExceptionThatEscapesIsAnInternalErrorNotAnAbort) {
  if (kSanitized) GTEST_SKIP() << "sanitizers reserve more address space than ulimit -v allows";
  // Out of memory: under a limit that the smallest surface just fits in, the largest (about
  // 180 MB more) cannot allocate its image; OpenCV throws cv::Exception, which nothing catches
  // before main's catch-all.
  const std::string small =
      "surface " + pan() + " -o " + (dir_ / "s.png").string() + " --width 480 --height 360";
  auto fits = [&](long kib) {
    return run(small, "", "ulimit -v " + std::to_string(kib) + " && ").status == 0;
  };
  // KiB: does not fit, fits (8 GiB, or the limit this test already runs under).
  long lo = 16 * 1024, hi = 8L * 1024 * 1024;
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    hi = std::min(hi, static_cast<long>(as.rlim_cur / 1024));
  }
  ASSERT_TRUE(fits(hi));
  while (hi - lo > 4 * 1024) {
    const long mid = (lo + hi) / 2;
    (fits(mid) ? hi : lo) = mid;
  }
  const Outcome r =
      run("surface " + pan() + " -o " + (dir_ / "l.png").string() + " --width 4096 --height 4096",
          "", "ulimit -v " + std::to_string(hi + 32 * 1024) + " && ");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.rfind("vireo-fuzzy: internal error: OpenCV(", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("Insufficient memory"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace vireo::fuzzy
