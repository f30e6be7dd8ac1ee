#include "crisp/identify/residual_plot.hpp"

#include <fmt/core.h>
#include <algorithm>
#include <cmath>

namespace crisp::identify {
namespace {

constexpr double kPanelWidth = 360, kPanelHeight = 270;
constexpr double kLeft = 52, kRight = 12, kTop = 34, kBottom = 38;  // margins inside a panel
constexpr int kColumns = 4;
constexpr double kHeader = 40;

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// Round tick spacing (1, 2 or 5 times a power of ten), about five ticks over the range.
double tickStep(double range) {
  const double raw = range / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

struct Axis {
  double lo, hi, pixel_lo, pixel_hi;
  double operator()(double v) const {
    return pixel_lo + (v - lo) / (hi - lo) * (pixel_hi - pixel_lo);
  }
};

void panel(std::string& svg, const Residuals& residuals, const JointReport& joint,
           std::size_t train_count, const PlotOptions& options, double x0, double y0, int id) {
  const int j = joint.joint;
  const double* qd = residuals.qd.col(j).data();
  const double* r = residuals.r.col(j).data();
  const std::size_t count = residuals.samples();
  const std::size_t stride =
      std::max<std::size_t>(1, count / std::max<std::size_t>(1, options.max_points));
  std::vector<double> vs, rs;
  for (std::size_t k = 0; k < count; k += stride) {
    vs.push_back(qd[k]);
    rs.push_back(r[k]);
  }
  double v_lo = quantile(vs, 0.0), v_hi = quantile(vs, 1.0);
  // Robust vertical range: a few glitches must not squash the cloud.
  double r_lo = quantile(rs, 0.005), r_hi = quantile(rs, 0.995);
  const JointFriction* f = joint.parameters ? &*joint.parameters : nullptr;
  constexpr int kCurvePoints = 200;
  std::vector<double> curve;
  if (f != nullptr) {
    for (int k = 0; k <= kCurvePoints; ++k) {
      const double v = v_lo + (v_hi - v_lo) * k / kCurvePoints;
      curve.push_back(f->torque(v));
      r_lo = std::min(r_lo, curve.back());
      r_hi = std::max(r_hi, curve.back());
    }
  }
  if (v_hi - v_lo < 1e-9) v_lo -= 0.5, v_hi += 0.5;
  if (r_hi - r_lo < 1e-9) r_lo -= 0.5, r_hi += 0.5;
  const double pad = 0.05 * (r_hi - r_lo);
  r_lo -= pad;
  r_hi += pad;
  const Axis x{v_lo, v_hi, x0 + kLeft, x0 + kPanelWidth - kRight};
  const Axis y{r_lo, r_hi, y0 + kPanelHeight - kBottom, y0 + kTop};

  const std::string name = j < static_cast<int>(options.joint_names.size())
                               ? options.joint_names[j]
                               : fmt::format("joint {}", j + 1);
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"title\">joint {} ({}): {}</text>\n",
                     x0 + kLeft, y0 + 14, j + 1, escape(name), verdictName(joint.verdict));
  svg += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"small\">held-out rms {:.3f} -&gt; {:.3f} "
      "Nm</text>\n",
      x0 + kLeft, y0 + 27, joint.test.rms_before, joint.test.rms_after);
  svg += fmt::format(
      "<clipPath id=\"c{}\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>"
      "</clipPath>\n",
      id, x.pixel_lo, y.pixel_hi, x.pixel_hi - x.pixel_lo, y.pixel_lo - y.pixel_hi);
  svg += fmt::format(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" class=\"frame\"/>\n",
      x.pixel_lo, y.pixel_hi, x.pixel_hi - x.pixel_lo, y.pixel_lo - y.pixel_hi);
  // Ticks and grid.
  for (const bool horizontal : {true, false}) {
    const Axis& a = horizontal ? x : y;
    const double step = tickStep(a.hi - a.lo);
    for (double v = std::ceil(a.lo / step) * step; v <= a.hi + 1e-12; v += step) {
      const double value = std::abs(v) < 1e-12 * step ? 0.0 : v;
      const double p = a(value);
      if (horizontal) {
        svg += fmt::format(
            "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" class=\"grid\"/>"
            "<text x=\"{0:.1f}\" y=\"{3:.1f}\" class=\"tick\" "
            "text-anchor=\"middle\">{4:g}</text>\n",
            p, y.pixel_lo, y.pixel_hi, y.pixel_lo + 13, value);
      } else {
        svg += fmt::format(
            "<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\" class=\"grid\"/>"
            "<text x=\"{3:.1f}\" y=\"{4:.1f}\" class=\"tick\" text-anchor=\"end\">{5:g}</text>\n",
            p, x.pixel_lo, x.pixel_hi, x.pixel_lo - 4, p + 3.5, value);
      }
    }
  }
  svg += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"small\" text-anchor=\"middle\">velocity (rad/s)"
      "</text>\n",
      0.5 * (x.pixel_lo + x.pixel_hi), y0 + kPanelHeight - 6);
  svg += fmt::format(
      "<text transform=\"translate({:.1f},{:.1f}) rotate(-90)\" class=\"small\" "
      "text-anchor=\"middle\">residual (Nm)</text>\n",
      x0 + 12, 0.5 * (y.pixel_lo + y.pixel_hi));
  // Samples: one path per part keeps the file small (a dot is a zero-length round line).
  svg += fmt::format("<g clip-path=\"url(#c{})\">\n", id);
  for (const bool train : {true, false}) {
    svg += fmt::format("<path class=\"{}\" d=\"", train ? "train" : "test");
    for (std::size_t k = 0; k < vs.size(); ++k) {
      if ((k * stride < train_count) != train) continue;
      svg += fmt::format("M{:.1f} {:.1f}h0", x(vs[k]), y(rs[k]));
    }
    svg += "\"/>\n";
  }
  if (!curve.empty()) {
    svg += "<polyline class=\"curve\" points=\"";
    for (int k = 0; k <= kCurvePoints; ++k)
      svg += fmt::format("{:.1f},{:.1f} ", x(v_lo + (v_hi - v_lo) * k / kCurvePoints), y(curve[k]));
    svg += "\"/>\n";
  }
  svg += "</g>\n";
}

}  // namespace

std::string residualPlotSvg(const Residuals& residuals, const IdentificationReport& report,
                            const PlotOptions& options) {
  const int panels = static_cast<int>(report.joints.size());
  const int columns = std::max(1, std::min(kColumns, panels));
  const int rows = (panels + columns - 1) / columns;
  const double width = columns * kPanelWidth, height = kHeader + rows * kPanelHeight;
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\">\n"
      "<style>.title{{font-size:13px;font-weight:bold}} .small{{font-size:11px}} "
      ".tick{{font-size:10px;fill:#444}} .frame{{fill:none;stroke:#888}} "
      ".grid{{stroke:#e4e4e4}} .train{{stroke:#3a6fb0;stroke-width:2.2;stroke-linecap:round;"
      "stroke-opacity:0.45}} .test{{stroke:#e07b22;stroke-width:2.2;stroke-linecap:round;"
      "stroke-opacity:0.45}} .curve{{fill:none;stroke:#111;stroke-width:1.8}}</style>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height);
  svg += fmt::format("<text x=\"12\" y=\"18\" class=\"title\">{}</text>\n", escape(options.title));
  svg +=
      "<text x=\"12\" y=\"33\" class=\"small\"><tspan fill=\"#3a6fb0\">&#9679; training</tspan>"
      "  <tspan fill=\"#e07b22\">&#9679; held out</tspan>  <tspan>&#8212; friction model</tspan>"
      "</text>\n";
  for (int p = 0; p < panels; ++p) {
    panel(svg, residuals, report.joints[p], report.train_samples, options,
          (p % columns) * kPanelWidth, kHeader + (p / columns) * kPanelHeight, p);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace crisp::identify
