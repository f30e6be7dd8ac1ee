#include "crisp/teleop/teleop_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace crisp::teleop {
namespace {

constexpr double kWidth = 900, kPanelHeight = 170, kLeft = 70, kRight = 20, kTop = 30, kGap = 40;

struct Series {
  const char* label;
  const char* colour;
  const char* dash;  // SVG stroke-dasharray, "" for solid
  std::function<double(const TeleopRecord&)> value;
};

void panel(std::string& svg, int index, const char* title, const char* unit,
           const std::vector<TeleopRecord>& rows, const std::vector<Series>& series) {
  const double top = kTop + index * (kPanelHeight + kGap);
  const double t0 = rows.front().t, t1 = std::max(rows.back().t, t0 + 1e-9);
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : series)
    for (const TeleopRecord& r : rows) {
      lo = std::min(lo, s.value(r));
      hi = std::max(hi, s.value(r));
    }
  if (!(hi - lo > 1e-9)) {  // flat: give it some height
    lo -= 0.5 * std::max(1e-3, std::abs(lo));
    hi += 0.5 * std::max(1e-3, std::abs(hi));
  }
  const double plot_width = kWidth - kLeft - kRight;
  const auto x = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * plot_width; };
  const auto y = [&](double v) { return top + (hi - v) / (hi - lo) * kPanelHeight; };
  fmt::format_to(std::back_inserter(svg),
                 "<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#888'/>\n", kLeft,
                 top, plot_width, kPanelHeight);
  fmt::format_to(std::back_inserter(svg), "<text x='{}' y='{}' font-size='13'>{} ({})</text>\n",
                 kLeft, top - 8, title, unit);
  fmt::format_to(std::back_inserter(svg),
                 "<text x='{}' y='{}' font-size='11' text-anchor='end'>{:.4g}</text>\n"
                 "<text x='{}' y='{}' font-size='11' text-anchor='end'>{:.4g}</text>\n",
                 kLeft - 4, top + 10, hi, kLeft - 4, top + kPanelHeight, lo);
  fmt::format_to(std::back_inserter(svg),
                 "<text x='{}' y='{}' font-size='11'>{:.2f} s</text>\n"
                 "<text x='{}' y='{}' font-size='11' text-anchor='end'>{:.2f} s</text>\n",
                 kLeft, top + kPanelHeight + 14, t0, kWidth - kRight, top + kPanelHeight + 14, t1);
  double legend_x = kWidth - kRight - 10;
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    fmt::format_to(std::back_inserter(svg),
                   "<text x='{}' y='{}' font-size='11' fill='{}' text-anchor='end'>{}</text>\n",
                   legend_x, top - 8, it->colour, it->label);
    legend_x -= 12.0 + 7.0 * static_cast<double>(std::string(it->label).size());
  }
  for (const Series& s : series) {
    std::string points;
    for (const TeleopRecord& r : rows)
      fmt::format_to(std::back_inserter(points), "{:.1f},{:.1f} ", x(r.t), y(s.value(r)));
    fmt::format_to(std::back_inserter(svg),
                   "<polyline fill='none' stroke='{}' stroke-width='1.3' stroke-dasharray='{}' "
                   "points='{}'/>\n",
                   s.colour, s.dash, points);
  }
}

}  // namespace

void writeTeleopPlot(const std::string& path, const std::vector<TeleopRecord>& rows) {
  if (rows.empty()) throw std::runtime_error("--plot " + path + ": nothing was recorded");
  const double height = kTop + 4 * (kPanelHeight + kGap);
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif'>\n"
      "<rect width='100%' height='100%' fill='white'/>\n",
      kWidth, height);
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    panel(
        svg, a, fmt::format("follower {}", axes[a]).c_str(), "m", rows,
        {{"target", "#e66100", "5,3", [a](const TeleopRecord& r) { return r.target_position[a]; }},
         {"end effector", "#1a5fb4", "",
          [a](const TeleopRecord& r) { return r.follower_position[a]; }}});
  }
  const auto norm3 = [](const double* v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  };
  panel(
      svg, 3, "force", "N", rows,
      {{"|contact on follower|", "#777777", "5,3",
        [norm3](const TeleopRecord& r) { return norm3(r.follower_wrench); }},
       {"feedback x", "#c01c28", "", [](const TeleopRecord& r) { return r.feedback_wrench[0]; }},
       {"feedback y", "#26a269", "", [](const TeleopRecord& r) { return r.feedback_wrench[1]; }},
       {"feedback z", "#1a5fb4", "", [](const TeleopRecord& r) { return r.feedback_wrench[2]; }}});
  svg += "</svg>\n";
  std::ofstream file(path);
  file << svg;
  if (!file) throw std::runtime_error("cannot write the plot " + path);
}

}  // namespace crisp::teleop
