// vireo-fuzzy: evaluate, convert, check and plot fuzzy controllers (JSON, FLL or FIS).
//   vireo-fuzzy eval CONTROLLER < inputs.csv > outputs.csv
//   vireo-fuzzy convert IN OUT
//   vireo-fuzzy surface CONTROLLER -o surface.png
//   vireo-fuzzy check CONTROLLER [--strict]
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fuzzy/controller.h"
#include "fuzzy/rule_text.h"
#include "fuzzy/validate.h"
#include "fuzzy_io/formats.h"
#include "text/csv.h"
#include "tools/guarded_main.h"

namespace {

using namespace vireo;
using fuzzy::Controller;

constexpr const char* kTool = "vireo-fuzzy";

void print_problems(const fuzzy::Problems& problems) {
  for (const fuzzy::Problem& p : problems) {
    std::fprintf(stderr, "%s\n", fuzzy::to_string(p).c_str());
  }
}

void print_notes(const std::vector<std::string>& notes) {
  for (const std::string& n : notes) std::fprintf(stderr, "%s: note: %s\n", kTool, n.c_str());
}

/// Reads and compiles; prints problems (exit code 1) or notes.
std::optional<Controller> load(const std::string& path, bool quiet_notes = false) {
  auto file = fuzzy_io::read_file(path);
  if (!file) {
    print_problems(file.problems());
    return std::nullopt;
  }
  if (!quiet_notes) print_notes(file->notes);
  auto c = Controller::compile(file->definition);
  if (!c) {
    fuzzy::Problems named = c.problems();
    for (auto& p : named) p.field = path + ": " + p.field;
    print_problems(named);
    return std::nullopt;
  }
  return std::move(*c);
}

// ---- check
// ----------------------------------------------------------------------------------------

int check(const std::string& path, bool strict) {
  auto file = fuzzy_io::read_file(path);
  if (!file) {
    print_problems(file.problems());
    std::fprintf(stderr, "%s: %s: invalid (%zu problem%s)\n", kTool, path.c_str(),
                 file.problems().size(), file.problems().size() == 1 ? "" : "s");
    return 1;
  }
  print_notes(file->notes);
  const fuzzy::Problems problems = fuzzy::validate(
      file->definition, strict ? fuzzy::Strictness::strict : fuzzy::Strictness::standard);
  if (!problems.empty()) {
    fuzzy::Problems named = problems;
    for (auto& p : named) p.field = path + ": " + p.field;
    print_problems(named);
    std::fprintf(stderr, "%s: %s: invalid (%zu problem%s)\n", kTool, path.c_str(), problems.size(),
                 problems.size() == 1 ? "" : "s");
    return 1;
  }
  const auto c = Controller::compile(file->definition);
  std::string inputs, outputs;
  for (std::size_t i = 0; i < c->input_count(); ++i) {
    inputs += (i ? ", " : "") + c->input(i).name + " (" + std::to_string(c->input_terms(i).size()) +
              " terms)";
  }
  for (std::size_t j = 0; j < c->output_count(); ++j) {
    outputs += (j ? ", " : "") + c->output(j).name + " (" +
               std::to_string(c->output_terms(j).size()) + " terms, " +
               std::string(fuzzy::name_of(c->output(j).defuzzifier)) + ")";
  }
  std::printf("%s: valid%s: '%s' version %llu; inputs %s; outputs %s; %zu rules\n", path.c_str(),
              strict ? " (strict)" : "", c->name().c_str(),
              static_cast<unsigned long long>(c->version()), inputs.c_str(), outputs.c_str(),
              c->rules().size());
  return 0;
}

// ---- convert
// ----------------------------------------------------------------------------------------

int convert(const std::string& in, const std::string& out, int resolution) {
  auto c = load(in);
  if (!c) return 1;
  fuzzy_io::FllOptions options;
  options.resolution = resolution;
  auto notes = fuzzy_io::write_file(c->definition(), out, options);
  if (!notes) {
    print_problems(notes.problems());
    return 1;
  }
  print_notes(*notes);
  return 0;
}

// ---- eval
// -------------------------------------------------------------------------------------------

int eval(const std::string& path, bool quiet) {
  auto c = load(path, quiet);
  if (!c) return 1;
  text::CsvReader reader(std::cin, "stdin");
  if (const auto error = reader.start()) {
    std::fprintf(stderr, "%s: eval: %s (a header line names the input variables)\n", kTool,
                 error->c_str());
    return 2;
  }
  const text::CsvColumns& columns = reader.columns();
  const std::vector<std::string>& header = columns.names;
  std::vector<std::size_t> column(c->input_count());
  std::string missing, ignored;
  for (std::size_t i = 0; i < c->input_count(); ++i) {
    const auto it = std::find(header.begin(), header.end(), c->input(i).name);
    if (it == header.end()) {
      missing += (missing.empty() ? "" : ", ") + c->input(i).name;
    } else {
      column[i] = static_cast<std::size_t>(it - header.begin());
    }
  }
  if (!missing.empty()) {
    std::fprintf(stderr, "%s: eval: the header lacks the input%s %s\n", kTool,
                 missing.find(',') == std::string::npos ? "" : "s", missing.c_str());
    return 2;
  }
  for (const std::string& h : header) {
    if (!c->input_index(h)) ignored += (ignored.empty() ? "" : ", ") + h;
  }
  if (!ignored.empty() && !quiet) {
    std::fprintf(stderr, "%s: note: ignoring columns %s\n", kTool, ignored.c_str());
  }
  for (std::size_t j = 0; j < c->output_count(); ++j) {
    std::printf("%s%s", j ? "," : "", c->output(j).name.c_str());
  }
  std::printf("\n");
  std::vector<double> in(c->input_count()), out(c->output_count());
  long clamped = 0;
  for (;;) {
    auto next = reader.next();
    if (!next) {
      std::fprintf(stderr, "%s: eval: %s\n", kTool, next.error().c_str());
      return 2;
    }
    if (!*next) break;
    const text::CsvRow& cells = **next;
    const long row = cells.line;
    for (std::size_t i = 0; i < in.size(); ++i) {
      // NaN is an input a controller answers with its default; inf is no measurement.
      const auto v = columns.number(cells, column[i], text::NanPolicy::allow_nan);
      if (!v) {
        std::fprintf(stderr, "%s: eval: %s\n", kTool, v.error().c_str());
        return 2;
      }
      in[i] = *v;
    }
    const fuzzy::EvaluationReport r = c->evaluate(in, out);
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (!r.clamped(i)) continue;
      if (clamped++ < 10 && !quiet) {
        const auto& v = c->input(i);
        std::fprintf(stderr, "%s: line %ld: %s = %s is outside [%s, %s]: clamped\n", kTool, row,
                     v.name.c_str(), fuzzy::format_number(in[i]).c_str(),
                     fuzzy::format_number(v.min).c_str(), fuzzy::format_number(v.max).c_str());
      }
    }
    for (std::size_t j = 0; j < out.size(); ++j) {
      std::printf("%s%s", j ? "," : "", fuzzy::format_number(out[j]).c_str());
    }
    std::printf("\n");
  }
  if (clamped > 10 && !quiet) {
    std::fprintf(stderr, "%s: %ld input values clamped in all\n", kTool, clamped);
  }
  return 0;
}

// ---- surface
// ----------------------------------------------------------------------------------------

/// Image sizes: the smallest that holds the axes, labels and colour bar; the largest a print
/// needs. At 4096 x 4096 the image and the values take about 180 MB and 16.8 million
/// evaluations; the bound keeps a typo (--width 100000: 30 GB) from exhausting memory.
constexpr int kMinWidth = 480, kMinHeight = 360, kMaxSize = 4096;

struct SurfaceOptions {
  std::string controller;
  std::string png;
  std::string output;
  std::string x, y;
  std::vector<std::string> at;
  int width = 960, height = 720;
};

/// Round tick steps: 1, 2 or 5 times a power of ten, about `n` ticks over [lo, hi].
std::vector<double> ticks(double lo, double hi, int n) {
  const double raw = (hi - lo) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return t;
}

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Blue (low) - white (zero) - red (high) when the range straddles zero; else dark to light.
cv::Vec3b colour(double t, bool diverging) {
  t = std::clamp(t, 0.0, 1.0);
  auto mix = [](cv::Vec3d a, cv::Vec3d b, double f) { return a * (1 - f) + b * f; };
  cv::Vec3d c;
  if (diverging) {
    const cv::Vec3d blue(172, 92, 33), white(247, 247, 247), red(38, 24, 178);  // BGR
    const cv::Vec3d light_blue(222, 197, 146), light_red(130, 165, 244);
    if (t < 0.5) {
      const double f = t / 0.5;
      c = f < 0.5 ? mix(blue, light_blue, f / 0.5) : mix(light_blue, white, (f - 0.5) / 0.5);
    } else {
      const double f = (t - 0.5) / 0.5;
      c = f < 0.5 ? mix(white, light_red, f / 0.5) : mix(light_red, red, (f - 0.5) / 0.5);
    }
  } else {
    const cv::Vec3d a(84, 1, 68), b(140, 145, 33), d(37, 231, 253);  // viridis-like, BGR
    c = t < 0.5 ? mix(a, b, t / 0.5) : mix(b, d, (t - 0.5) / 0.5);
  }
  return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int align = 0,
          cv::Scalar ink = {30, 30, 30}, int thickness = 1) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
  cv::Point p = at;
  if (align == 1) p.x -= size.width / 2;
  if (align == 2) p.x -= size.width;
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, ink, thickness, cv::LINE_AA);
}

void vertical_text(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  cv::Mat t(size.height + base + 4, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(t, s, {2, size.height + 1}, cv::FONT_HERSHEY_SIMPLEX, scale, {30, 30, 30}, 1,
              cv::LINE_AA);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect roi(centre.x - r.cols / 2, centre.y - r.rows / 2, r.cols, r.rows);
  if ((roi & cv::Rect(0, 0, img.cols, img.rows)) == roi) r.copyTo(img(roi));
}

std::string with_unit(const fuzzy::Variable& v) {
  return v.unit.empty() ? v.name : v.name + " [" + v.unit + "]";
}

int surface(const SurfaceOptions& o) {
  // Before the evaluation, not after it (cv::imwrite throws for a name it has no writer for).
  if (!cv::haveImageWriter(o.png)) {
    std::fprintf(stderr, "%s: surface: cannot write '%s': not an image format (use .png)\n", kTool,
                 o.png.c_str());
    return 2;
  }
  auto c = load(o.controller);
  if (!c) return 1;
  if (c->input_count() < 2) {
    std::fprintf(stderr, "%s: surface: '%s' has one input; a surface needs two\n", kTool,
                 c->name().c_str());
    return 2;
  }
  std::size_t out = 0;
  if (!o.output.empty()) {
    const auto j = c->output_index(o.output);
    if (!j) {
      std::fprintf(stderr, "%s: surface: no output '%s'\n", kTool, o.output.c_str());
      return 2;
    }
    out = *j;
  }
  std::size_t xi = 0, yi = 1;
  for (auto [name, index] : {std::pair{&o.x, &xi}, std::pair{&o.y, &yi}}) {
    if (name->empty()) continue;
    const auto i = c->input_index(*name);
    if (!i) {
      std::fprintf(stderr, "%s: surface: no input '%s'\n", kTool, name->c_str());
      return 2;
    }
    *index = *i;
  }
  if (xi == yi) {
    std::fprintf(stderr, "%s: surface: --x and --y name the same input\n", kTool);
    return 2;
  }
  std::vector<double> in(c->input_count()), outputs(c->output_count());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.5 * (c->input(i).min + c->input(i).max);
  for (const std::string& a : o.at) {
    const auto eq = a.find('=');
    const auto i = eq == std::string::npos ? std::nullopt : c->input_index(a.substr(0, eq));
    const auto v = eq == std::string::npos ? base::Result<double, std::string>(std::string())
                                           : text::parse_double(a.substr(eq + 1));
    if (!i || !v) {
      std::fprintf(stderr, "%s: surface: --at needs INPUT=VALUE, got '%s'\n", kTool, a.c_str());
      return 2;
    }
    in[*i] = *v;
  }

  const fuzzy::Variable& vx = c->input(xi);
  const fuzzy::Variable& vy = c->input(yi);
  const fuzzy::OutputVariable& vo = c->output(out);
  const int W = o.width, H = o.height;  // kMinWidth .. kMaxSize, kMinHeight .. kMaxSize
  const int left = 100, right = 175, top = 92, bottom = 86;
  const cv::Rect plot(left, top, W - left - right, H - top - bottom);
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));

  // Evaluate at every pixel centre; y grows upwards.
  cv::Mat value(plot.height, plot.width, CV_64F);
  for (int r = 0; r < plot.height; ++r) {
    for (int k = 0; k < plot.width; ++k) {
      in[xi] = vx.min + (vx.max - vx.min) * (k + 0.5) / plot.width;
      in[yi] = vy.max - (vy.max - vy.min) * (r + 0.5) / plot.height;
      c->evaluate(in, outputs);
      // Rounding leaves +-1e-17 where the output is zero; it would draw the zero contour.
      const double v = outputs[out];
      value.at<double>(r, k) = std::abs(v) < 1e-9 * (vo.max - vo.min) ? 0.0 : v;
    }
  }
  const bool diverging = vo.min < 0 && vo.max > 0;
  // Symmetric colour scale about zero for signed outputs, so white means "no movement".
  const double span = diverging ? std::max(-vo.min, vo.max) : 0;
  const double c_lo = diverging ? -span : vo.min, c_hi = diverging ? span : vo.max;
  const std::vector<double> levels = ticks(c_lo, c_hi, 20);  // contour lines
  const std::vector<double> bar_ticks = ticks(c_lo, c_hi, 10);
  auto band = [&](double v) {
    int b = 0;
    for (double l : levels) b += v >= l;
    return b;
  };
  for (int r = 0; r < plot.height; ++r) {
    for (int k = 0; k < plot.width; ++k) {
      const double v = value.at<double>(r, k);
      cv::Vec3b& px = img.at<cv::Vec3b>(top + r, left + k);
      if (std::isnan(v)) {
        px = ((r + k) / 4) % 2 ? cv::Vec3b(200, 200, 200) : cv::Vec3b(235, 235, 235);
        continue;
      }
      px = colour((v - c_lo) / (c_hi - c_lo), diverging);
      // Contour lines where the level band changes.
      const bool edge = (k + 1 < plot.width && !std::isnan(value.at<double>(r, k + 1)) &&
                         band(value.at<double>(r, k + 1)) != band(v)) ||
                        (r + 1 < plot.height && !std::isnan(value.at<double>(r + 1, k)) &&
                         band(value.at<double>(r + 1, k)) != band(v));
      if (edge) px = cv::Vec3b(60, 60, 60);
    }
  }
  cv::rectangle(img, plot, {40, 40, 40}, 1);

  // Axes: ticks and labels.
  const double fs = 0.45;
  for (double t : ticks(vx.min, vx.max, 8)) {
    const int px =
        left + static_cast<int>(std::lround((t - vx.min) / (vx.max - vx.min) * plot.width));
    cv::line(img, {px, plot.y + plot.height}, {px, plot.y + plot.height + 6}, {40, 40, 40});
    text(img, label(t), {px, plot.y + plot.height + 22}, fs, 1);
  }
  for (double t : ticks(vy.min, vy.max, 8)) {
    const int py =
        top + static_cast<int>(std::lround((vy.max - t) / (vy.max - vy.min) * plot.height));
    cv::line(img, {left - 6, py}, {left, py}, {40, 40, 40});
    text(img, label(t), {left - 10, py + 5}, fs, 2);
  }
  text(img, with_unit(vx), {left + plot.width / 2, H - bottom + 52}, 0.55, 1);
  vertical_text(img, with_unit(vy), {28, top + plot.height / 2}, 0.55);

  // Term peaks (where a term is fully true) along the top and right edges; a shoulder's peak
  // beyond the range is not drawn.
  auto peak = [](const fuzzy::Term& t) {
    switch (t.shape) {
      case fuzzy::Shape::triangle:
        return t.params[1];
      case fuzzy::Shape::trapezoid:
        return 0.5 * (t.params[1] + t.params[2]);
      default:
        return t.params[0];
    }
  };
  for (const fuzzy::Term& t : c->input_terms(xi)) {
    if (peak(t) < vx.min || peak(t) > vx.max) continue;
    const int px =
        left + static_cast<int>(std::lround((peak(t) - vx.min) / (vx.max - vx.min) * plot.width));
    cv::line(img, {px, top - 5}, {px, top}, {90, 90, 90});
    text(img, t.name, {px, top - 9}, 0.38, 1, {90, 90, 90});
  }
  for (const fuzzy::Term& t : c->input_terms(yi)) {
    if (peak(t) < vy.min || peak(t) > vy.max) continue;
    const int py =
        top + static_cast<int>(std::lround((vy.max - peak(t)) / (vy.max - vy.min) * plot.height));
    cv::line(img, {left + plot.width, py}, {left + plot.width + 5, py}, {90, 90, 90});
    text(img, t.name, {left + plot.width + 8, py + 4}, 0.38, 0, {90, 90, 90});
  }

  // Colour bar.
  const cv::Rect bar(W - right + 62, top, 22, plot.height);
  for (int r = 0; r < bar.height; ++r) {
    const double v = c_hi - (c_hi - c_lo) * (r + 0.5) / bar.height;
    cv::line(img, {bar.x, bar.y + r}, {bar.x + bar.width - 1, bar.y + r},
             cv::Scalar(colour((v - c_lo) / (c_hi - c_lo), diverging)));
  }
  cv::rectangle(img, bar, {40, 40, 40}, 1);
  for (double l : bar_ticks) {
    const int py = bar.y + static_cast<int>(std::lround((c_hi - l) / (c_hi - c_lo) * bar.height));
    cv::line(img, {bar.x + bar.width, py}, {bar.x + bar.width + 5, py}, {40, 40, 40});
    text(img, label(l), {bar.x + bar.width + 8, py + 5}, 0.4);
  }
  vertical_text(img, with_unit(vo), {W - 18, top + plot.height / 2}, 0.5);

  // Title.
  char title[512];
  std::snprintf(title, sizeof title, "%s v%llu: %s over %s and %s", c->name().c_str(),
                static_cast<unsigned long long>(c->version()), vo.name.c_str(), vx.name.c_str(),
                vy.name.c_str());
  text(img, title, {left, 30}, 0.62, 0, {20, 20, 20}, 1);
  const auto& ops = c->definition().operators;
  std::string sub = std::string("defuzzifier ") + std::string(fuzzy::name_of(vo.defuzzifier)) +
                    "; AND " + std::string(fuzzy::name_of(ops.and_op)) + ", implication " +
                    std::string(fuzzy::name_of(ops.implication)) + ", aggregation " +
                    std::string(fuzzy::name_of(ops.aggregation)) + "; " +
                    std::to_string(c->rules().size()) + " rules; a contour every " +
                    label(levels.size() > 1 ? levels[1] - levels[0] : 0) +
                    (vo.unit.empty() ? std::string() : " " + vo.unit);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (i != xi && i != yi) sub += "; " + c->input(i).name + " = " + fuzzy::format_number(in[i]);
  }
  text(img, sub, {left, 54}, 0.42, 0, {80, 80, 80});

  if (!cv::imwrite(o.png, img)) {
    std::fprintf(stderr, "%s: surface: cannot write '%s'\n", kTool, o.png.c_str());
    return 1;
  }
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "vireo-fuzzy: evaluate, convert, check and plot fuzzy controllers (.json, .fll, .fis)"};
  app.set_version_flag("--version", std::string("vireo-fuzzy ") + VIREO_VERSION);
  app.require_subcommand(1);

  std::string controller, in_file, out_file;
  bool quiet = false;
  int resolution = 100;
  auto* eval_cmd = app.add_subcommand(
      "eval",
      "read a CSV on stdin whose header names the inputs; write one column per output "
      "(nan where no rule fires)");
  eval_cmd->add_option("CONTROLLER", controller, "controller file")->required();
  eval_cmd->add_flag("-q,--quiet", quiet, "no notes or clamping reports on stderr");

  auto* convert_cmd = app.add_subcommand("convert", "convert between .json, .fll and .fis");
  convert_cmd->add_option("IN", in_file, "controller file to read")->required();
  convert_cmd->add_option("OUT", out_file, "file to write; its extension picks the format")
      ->required();
  convert_cmd
      ->add_option("--resolution", resolution,
                   "integral defuzzifier resolution written to FLL (fuzzylite's default)")
      ->check(CLI::Range(10, 1'000'000))
      ->capture_default_str();

  SurfaceOptions s;
  auto* surface_cmd =
      app.add_subcommand("surface", "draw an output over two inputs as a colour map (PNG)");
  surface_cmd->add_option("CONTROLLER", s.controller, "controller file")->required();
  surface_cmd->add_option("-o,--output-file", s.png, "PNG to write")->required();
  surface_cmd->add_option("--output", s.output, "output variable (default: the first)");
  surface_cmd->add_option("--x", s.x, "input along x (default: the first)");
  surface_cmd->add_option("--y", s.y, "input along y (default: the second)");
  surface_cmd->add_option("--at", s.at, "INPUT=VALUE for the other inputs (default: mid-range)");
  surface_cmd->add_option("--width", s.width, "image width in pixels")
      ->check(CLI::Range(kMinWidth, kMaxSize))
      ->capture_default_str();
  surface_cmd->add_option("--height", s.height, "image height in pixels")
      ->check(CLI::Range(kMinHeight, kMaxSize))
      ->capture_default_str();

  auto* check_cmd = app.add_subcommand(
      "check", "validate; print every problem by field; exit 1 when the controller is invalid");
  check_cmd->add_option("CONTROLLER", controller, "controller file")->required();
  bool strict = false;
  check_cmd->add_flag("--strict", strict,
                      "also require every term parameter (vertex, mean, centre, inflection) "
                      "inside its variable's range");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << "vireo-fuzzy " << VIREO_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // help of a subcommand
      app.exit(e);
      return 0;
    }
    std::fprintf(stderr, "%s: %s (see --help)\n", kTool, e.what());
    return 2;
  }
  if (eval_cmd->parsed()) return eval(controller, quiet);
  if (convert_cmd->parsed()) return convert(in_file, out_file, resolution);
  if (surface_cmd->parsed()) return surface(s);
  return check(controller, strict);
}

}  // namespace

int main(int argc, char** argv) {
  return vireo::tools::guarded_main(kTool, run, argc, argv);
}
