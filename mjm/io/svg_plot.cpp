#include "mjm/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mjm {

namespace {

std::string Esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

// "Nice" tick step for a range (1, 2, 5 × 10^k).
double TickStep(double span, int target = 6) {
  if (!(span > 0)) return 1;
  const double raw = span / target, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

std::string RenderSvg(const Plot& plot, int W, int H) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto take = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
      x0 = std::min(x0, xs[i]), x1 = std::max(x1, xs[i]);
      y0 = std::min(y0, ys[i]), y1 = std::max(y1, ys[i]);
    }
  };
  for (const auto& s : plot.series) take(s.x, s.y);
  for (const auto& b : plot.bands) take(b.x, b.lower), take(b.x, b.upper);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  const int L = 80, R = 20, T = 40, B = 60;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream s;
  s.precision(6);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n";
  s << "<text x='" << W / 2 << "' y='22' text-anchor='middle' font-size='15'>" << Esc(plot.title)
    << "</text>\n";
  // grid and ticks
  const double dx = TickStep(x1 - x0), dy = TickStep(y1 - y0);
  for (double v = std::ceil(x0 / dx) * dx; v <= x1 + 1e-12 * dx; v += dx)
    s << "<line x1='" << X(v) << "' y1='" << T << "' x2='" << X(v) << "' y2='" << H - B
      << "' stroke='#eee'/><text x='" << X(v) << "' y='" << H - B + 16 << "' text-anchor='middle'>"
      << (std::abs(v) < 1e-12 * dx ? 0.0 : v) << "</text>\n";
  for (double v = std::ceil(y0 / dy) * dy; v <= y1 + 1e-12 * dy; v += dy)
    s << "<line x1='" << L << "' y1='" << Y(v) << "' x2='" << W - R << "' y2='" << Y(v)
      << "' stroke='#eee'/><text x='" << L - 6 << "' y='" << Y(v) + 4 << "' text-anchor='end'>"
      << (std::abs(v) < 1e-12 * dy ? 0.0 : v) << "</text>\n";
  s << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='black'/>\n";
  s << "<text x='" << (L + W - R) / 2 << "' y='" << H - 18 << "' text-anchor='middle'>"
    << Esc(plot.x_label) << "</text>\n";
  s << "<text transform='translate(20," << (T + H - B) / 2 << ") rotate(-90)' text-anchor='middle'>"
    << Esc(plot.y_label) << "</text>\n";
  for (const auto& b : plot.bands) {
    s << "<polygon fill='" << b.color << "' fill-opacity='0.5' stroke='none' points='";
    for (size_t i = 0; i < b.x.size(); ++i) s << X(b.x[i]) << "," << Y(b.upper[i]) << " ";
    for (size_t i = b.x.size(); i-- > 0;) s << X(b.x[i]) << "," << Y(b.lower[i]) << " ";
    s << "'/>\n";
  }
  for (const auto& ser : plot.series) {
    s << "<polyline fill='none' stroke='" << ser.color << "' stroke-width='1.8'"
      << (ser.dashed ? " stroke-dasharray='6,4'" : "") << " points='";
    for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i)
      if (std::isfinite(ser.x[i]) && std::isfinite(ser.y[i]))
        s << X(ser.x[i]) << "," << Y(ser.y[i]) << " ";
    s << "'/>\n";
    if (ser.markers)
      for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i)
        s << "<circle cx='" << X(ser.x[i]) << "' cy='" << Y(ser.y[i]) << "' r='3' fill='"
          << ser.color << "'/>\n";
  }
  // legend
  int ly = T + 16;
  for (const auto& b : plot.bands) {
    s << "<rect x='" << L + 10 << "' y='" << ly - 9 << "' width='18' height='10' fill='" << b.color
      << "' fill-opacity='0.5'/><text x='" << L + 34 << "' y='" << ly << "'>" << Esc(b.label)
      << "</text>\n";
    ly += 16;
  }
  for (const auto& ser : plot.series) {
    if (ser.label.empty()) continue;  // unlabelled series (e.g. one of many subjects) stay out
    s << "<line x1='" << L + 10 << "' y1='" << ly - 4 << "' x2='" << L + 28 << "' y2='" << ly - 4
      << "' stroke='" << ser.color << "' stroke-width='2'"
      << (ser.dashed ? " stroke-dasharray='6,4'" : "") << "/><text x='" << L + 34 << "' y='" << ly
      << "'>" << Esc(ser.label) << "</text>\n";
    ly += 16;
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace mjm
