// The tracking bench's SVG figure: plain SVG 1.1 text, no plotting library.
#include "bench_plot.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace crisp::cli {
namespace {

constexpr double kWidth = 900, kPanelHeight = 300;
constexpr double kLeft = 80, kRight = 220, kTop = 50, kBottom = 50;  // margins of a panel
constexpr int kMaxPoints = 3000;                                     // per line
const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};

std::string escapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// A tick step of 1, 2 or 5 times a power of ten giving about `wanted` ticks over span.
double niceStep(double span, int wanted) {
  const double raw = span / wanted;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

struct Panel {
  std::string label;  // y axis
  double scale;       // from the sample's unit to the axis unit
  double (*value)(const TrackingSample&);
};

void writePanel(std::ofstream& svg, const Panel& panel, double y0,
                const std::vector<PresetTracking>& presets, const std::vector<double>& target_times,
                double t_max) {
  const double plot_w = kWidth - kLeft - kRight, plot_h = kPanelHeight - kTop - kBottom;
  // Decades covering the data (log axis); values below the lowest decade sit on it.
  double lo = INFINITY, hi = 0.0;
  for (const PresetTracking& p : presets)
    for (const TrackingSample& s : p.trace) {
      const double v = panel.value(s) * panel.scale;
      if (v > 0.0 && std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (!(hi > 0.0)) lo = hi = 1.0;
  const int decade_hi = static_cast<int>(std::ceil(std::log10(hi)));
  const int decade_lo = std::max(static_cast<int>(std::floor(std::log10(lo))), decade_hi - 6);
  const int decades = std::max(1, decade_hi - decade_lo);
  const auto x_of = [&](double t) { return kLeft + plot_w * t / t_max; };
  const auto y_of = [&](double v) {
    const double l = v > 0.0 ? std::log10(v) : decade_lo;
    const double f = std::clamp((l - decade_lo) / decades, 0.0, 1.0);
    return y0 + kTop + plot_h * (1.0 - f);
  };

  svg << fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
      "stroke=\"black\"/>\n",
      kLeft, y0 + kTop, plot_w, plot_h);
  for (int d = decade_lo; d <= decade_lo + decades; ++d) {
    const double y = y_of(std::pow(10.0, d));
    svg << fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\" font-size=\"12\">1e{}</text>\n",
        kLeft, y, kLeft + plot_w, y, kLeft - 6, y + 4, d);
  }
  const double step = niceStep(t_max, 10);
  for (double t = 0.0; t <= t_max + 1e-9; t += step)
    svg << fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"12\">{:g}</text>\n",
        x_of(t), y0 + kTop + plot_h + 16, t);
  for (double t : target_times)
    svg << fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#999\" "
        "stroke-dasharray=\"4 4\"/>\n",
        x_of(t), y0 + kTop, y0 + kTop + plot_h);
  svg << fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"13\">time (s)</text>\n"
      "<text x=\"18\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"13\" "
      "transform=\"rotate(-90 18 {:.1f})\">{}</text>\n",
      kLeft + plot_w / 2, y0 + kTop + plot_h + 36, y0 + kTop + plot_h / 2, y0 + kTop + plot_h / 2,
      escapeXml(panel.label));

  for (std::size_t i = 0; i < presets.size(); ++i) {
    const std::vector<TrackingSample>& trace = presets[i].trace;
    // The largest value of each bucket of ticks: a decimated line keeps its peaks.
    const std::size_t bucket =
        std::max<std::size_t>(1, (trace.size() + kMaxPoints - 1) / kMaxPoints);
    svg << fmt::format(
        "<polyline data-preset=\"{}\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"1.2\" points=\"",
        escapeXml(presets[i].preset), kColours[i % std::size(kColours)]);
    for (std::size_t k = 0; k < trace.size(); k += bucket) {
      double v = 0.0;
      for (std::size_t j = k; j < std::min(trace.size(), k + bucket); ++j)
        v = std::max(v, panel.value(trace[j]) * panel.scale);
      svg << fmt::format("{:.1f},{:.1f} ", x_of(trace[k].t), y_of(v));
    }
    svg << "\"/>\n";
  }
}

}  // namespace

void writeTrackingPlotSvg(const std::string& path, const std::vector<PresetTracking>& presets,
                          const std::vector<double>& target_times, const std::string& title) {
  std::ofstream svg(path);
  if (!svg) throw std::runtime_error("--plot: cannot write " + path);
  double t_max = 1.0;
  for (const PresetTracking& p : presets)
    if (!p.trace.empty()) t_max = std::max(t_max, p.trace.back().t);
  const double height = 2 * kPanelHeight + 40;
  svg << fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0:.0f}\" "
      "height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2:.1f}\" y=\"26\" text-anchor=\"middle\" font-size=\"15\">{3}</text>\n",
      kWidth, height, kWidth / 2, escapeXml(title));
  const Panel position{"position error (mm)", 1e3,
                       [](const TrackingSample& s) { return s.position_error; }};
  const Panel rotation{"rotation error (rad)", 1.0,
                       [](const TrackingSample& s) { return s.rotation_error; }};
  writePanel(svg, position, 20, presets, target_times, t_max);
  writePanel(svg, rotation, 20 + kPanelHeight, presets, target_times, t_max);
  // Legend, right of the panels.
  for (std::size_t i = 0; i < presets.size(); ++i) {
    const double y = 20 + kTop + 20 + 22.0 * static_cast<double>(i);
    const double x = kWidth - kRight + 15;
    svg << fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
        "stroke-width=\"3\"/>\n<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\">{}</text>\n",
        x, y, x + 24, y, kColours[i % std::size(kColours)], x + 30, y + 4,
        escapeXml(presets[i].preset));
  }
  svg << "</svg>\n";
  if (!svg) throw std::runtime_error("--plot: cannot write " + path);
}

}  // namespace crisp::cli
