// strata bench sweep: time_vs_error.svg, written as text. Log-log axes with a tick per decade; each
// scene's settings as dots and its Pareto front as a line in the scene's colour.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench_sweep.hpp"
#include <strata/io/checked_file.hpp>

namespace strata::app::sweep {
namespace {

constexpr double kWidth = 720, kHeight = 480, kLeft = 80, kRight = 180, kTop = 30, kBottom = 60;
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

// Whole decades around the data, so every tick is a power of ten.
struct LogAxis {
  double lo = 0, hi = 1;  // log10
  // Values that are not finite (the error of a NaN image) are not plotted; without any, the axis keeps
  // its one decade (fitting none made it 1e300 wide, and drawing its ticks never ended).
  void fit(const std::vector<double>& values) {
    double a = 1e300, b = -1e300;
    for (double v : values)
      if (std::isfinite(v)) a = std::min(a, std::log10(std::max(v, 1e-12))), b = std::max(b, std::log10(std::max(v, 1e-12)));
    if (a > b) return;
    lo = std::floor(a);
    hi = std::max(lo + 1, std::ceil(b));
  }
  double at(double v, double from, double to) const {
    return from + (std::log10(std::max(v, 1e-12)) - lo) / (hi - lo) * (to - from);
  }
};

double x_of(const LogAxis& x, double rmse) { return x.at(rmse, kLeft, kWidth - kRight); }
double y_of(const LogAxis& y, double ms) { return y.at(ms, kHeight - kBottom, kTop); }

void axes(std::ostream& svg, const LogAxis& x, const LogAxis& y) {
  double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  svg << "<rect x='" << x0 << "' y='" << y1 << "' width='" << x1 - x0 << "' height='" << y0 - y1
      << "' fill='none' stroke='black'/>\n";
  for (double d = x.lo; d <= x.hi; d += 1) {
    double px = x0 + (d - x.lo) / (x.hi - x.lo) * (x1 - x0);
    svg << "<line x1='" << px << "' y1='" << y0 << "' x2='" << px << "' y2='" << y1 << "' stroke='#ddd'/>"
        << "<text x='" << px << "' y='" << y0 + 18 << "' text-anchor='middle'>1e" << int(d) << "</text>\n";
  }
  for (double d = y.lo; d <= y.hi; d += 1) {
    double py = y0 + (d - y.lo) / (y.hi - y.lo) * (y1 - y0);
    svg << "<line x1='" << x0 << "' y1='" << py << "' x2='" << x1 << "' y2='" << py << "' stroke='#ddd'/>"
        << "<text x='" << x0 - 6 << "' y='" << py + 4 << "' text-anchor='end'>1e" << int(d) << "</text>\n";
  }
  svg << "<text x='" << (x0 + x1) / 2 << "' y='" << kHeight - 15
      << "' text-anchor='middle'>RMSE against the converged reference (linear RGBA)</text>\n"
      << "<text transform='translate(20," << (y0 + y1) / 2
      << ") rotate(-90)' text-anchor='middle'>frame time, ms (median)</text>\n";
}

void scene_series(std::ostream& svg, const SceneResult& s, const LogAxis& x, const LogAxis& y, const char* colour,
                  int index) {
  for (const Measurement& m : s.measurements)
    if (std::isfinite(m.linear.rmse))
      svg << "<circle cx='" << x_of(x, m.linear.rmse) << "' cy='" << y_of(y, m.frame_ms) << "' r='3.5' fill='"
          << colour << "'><title>" << s.name << ": step " << m.step / s.voxel << " voxel, ERT " << m.ert << ", "
          << m.frame_ms << " ms, RMSE " << m.linear.rmse << "</title></circle>\n";
  svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5' points='";
  for (std::size_t i : pareto_front(s.measurements))
    svg << x_of(x, s.measurements[i].linear.rmse) << "," << y_of(y, s.measurements[i].frame_ms) << " ";
  // The tolerance series: squares joined by a dashed line, tightest budget last.
  svg << "'/>\n<polyline fill='none' stroke='" << colour << "' stroke-dasharray='4 3' points='";
  for (const ToleranceMeasurement& t : s.tolerance_series)
    if (t.chosen && std::isfinite(t.measurement.linear.rmse))
      svg << x_of(x, t.measurement.linear.rmse) << "," << y_of(y, t.measurement.frame_ms) << " ";
  svg << "'/>\n";
  for (const ToleranceMeasurement& t : s.tolerance_series)
    if (t.chosen && std::isfinite(t.measurement.linear.rmse))
      svg << "<rect x='" << x_of(x, t.measurement.linear.rmse) - 4 << "' y='" << y_of(y, t.measurement.frame_ms) - 4
          << "' width='8' height='8' fill='white' stroke='" << colour << "' stroke-width='2'><title>" << s.name
          << ": --tolerance " << t.tolerance << ", " << t.measurement.frame_ms << " ms, RMSE "
          << t.measurement.linear.rmse << "</title></rect>\n";
  double ly = kTop + 10 + 20 * index;
  svg << "<circle cx='" << kWidth - kRight + 20 << "' cy='" << ly << "' r='4' fill='" << colour << "'/>"
      << "<text x='" << kWidth - kRight + 30 << "' y='" << ly + 4 << "'>" << s.name << "</text>\n";
}

}  // namespace

void write_plot_svg(const SweepResults& results, const std::filesystem::path& path) {
  std::vector<double> errors, times;
  for (const SceneResult& s : results.scenes)
    for (const Measurement& m : s.measurements) errors.push_back(m.linear.rmse), times.push_back(m.frame_ms);
  for (const SceneResult& s : results.scenes)
    for (const ToleranceMeasurement& t : s.tolerance_series)
      if (t.chosen) errors.push_back(t.measurement.linear.rmse), times.push_back(t.measurement.frame_ms);
  LogAxis x, y;
  if (!errors.empty()) x.fit(errors), y.fit(times);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << kHeight
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  axes(svg, x, y);
  for (std::size_t i = 0; i < results.scenes.size(); ++i)
    scene_series(svg, results.scenes[i], x, y, kColours[i % std::size(kColours)], int(i));
  svg << "<text x='" << kWidth - kRight + 12 << "' y='" << kTop + 20 + 20 * results.scenes.size()
      << "' font-size='10'>line: Pareto front</text>\n<text x='" << kWidth - kRight + 12 << "' y='"
      << kTop + 34 + 20 * results.scenes.size() << "' font-size='10'>squares: --tolerance</text>\n</svg>\n";
  write_file(path, svg.str());
}

}  // namespace strata::app::sweep
