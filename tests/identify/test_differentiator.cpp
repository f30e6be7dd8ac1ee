// The local-quadratic differentiator on irregular time: exactness, zero phase, noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "crisp/identify/differentiator.hpp"

namespace crisp {
namespace {

using identify::LocalQuadraticDifferentiator;

// 1 kHz with +-30 % jitter, like a PC logging a robot.
std::vector<double> jitteredTime(std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.7e-3, 1.3e-3);
  std::vector<double> t(count);
  for (std::size_t i = 1; i < count; ++i) t[i] = t[i - 1] + jitter(rng);
  return t;
}

TEST(Differentiator, IsExactForQuadraticsOnIrregularTime) {
  const std::vector<double> t = jitteredTime(3000, 1);
  Eigen::MatrixXd x(2, t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    x(0, i) = 3.0 + 2.0 * t[i] - 5.0 * t[i] * t[i];
    x(1, i) = -1.0 + 0.5 * t[i] * t[i];
  }
  const LocalQuadraticDifferentiator d(t, 0.05);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!d.valid(i)) continue;
    ++valid;
    double out[2];
    d.derivative(i, x, out);
    EXPECT_NEAR(out[0], 2.0 - 10.0 * t[i], 1e-9);
    EXPECT_NEAR(out[1], t[i], 1e-9);
  }
  EXPECT_GT(valid, 2800u);
}

TEST(Differentiator, HasNoLagOnASinusoid) {
  // A causal difference lags by half a sample period (0.5 ms here); a centred window
  // does not. Fit the estimate to A cos(w (t - delay)) and check delay and amplitude.
  const std::vector<double> t = jitteredTime(20000, 2);
  const double w = 2.0 * M_PI * 2.0;  // 2 Hz, faster than an excitation trajectory
  Eigen::MatrixXd x(1, t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x(0, i) = std::sin(w * t[i]);
  const LocalQuadraticDifferentiator d(t, 0.05);
  double cc = 0, ss = 0, cs = 0, yc = 0, ys = 0, worst = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!d.valid(i)) continue;
    double y;
    d.derivative(i, x, &y);
    const double c = std::cos(w * t[i]), s = std::sin(w * t[i]);
    cc += c * c, ss += s * s, cs += c * s, yc += y * c, ys += y * s;
    worst = std::max(worst, std::abs(y - w * c));
  }
  // Least squares y = alpha cos + beta sin.
  const double det = cc * ss - cs * cs;
  const double alpha = (yc * ss - ys * cs) / det, beta = (ys * cc - yc * cs) / det;
  const double delay = std::atan2(beta, alpha) / w;
  EXPECT_LT(std::abs(delay), 2e-6) << "a lag of " << delay << " s";
  // A least-squares slope over [-h, h] scales a sinusoid's derivative by
  // 3 (sin x - x cos x) / x^3, x = w h (about 1 - x^2 / 10): 1 % here.
  const double x_h = w * 0.025;
  const double gain = 3.0 * (std::sin(x_h) - x_h * std::cos(x_h)) / (x_h * x_h * x_h);
  EXPECT_NEAR(std::hypot(alpha, beta) / w, gain, 1e-3);
  EXPECT_LT(worst / w, 1.0 - gain + 2e-3);
}

TEST(Differentiator, AveragesWhiteNoiseAsLeastSquaresPredicts) {
  // Derivative of white noise (std sigma) on a regular grid: the slope of a centred
  // least-squares fit has std sigma / sqrt(sum tau^2).
  const std::size_t count = 200000;
  std::vector<double> t(count);
  for (std::size_t i = 0; i < count; ++i) t[i] = 1e-3 * i;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma = 0.01;
  Eigen::MatrixXd x(1, count);
  for (std::size_t i = 0; i < count; ++i) x(0, i) = sigma * normal(rng);
  const double window = 0.1005;  // +-50 samples, the outermost well inside
  const LocalQuadraticDifferentiator d(t, window);
  double sum_squares = 0.0;
  std::size_t used = 0;
  // Every 100th sample: estimates far apart are independent.
  for (std::size_t i = 0; i < count; i += 100) {
    if (!d.valid(i)) continue;
    double y;
    d.derivative(i, x, &y);
    sum_squares += y * y;
    ++used;
  }
  double moment = 0.0;
  for (int k = -50; k <= 50; ++k) moment += (1e-3 * k) * (1e-3 * k);
  const double expected = sigma / std::sqrt(moment);
  EXPECT_NEAR(std::sqrt(sum_squares / used) / expected, 1.0, 0.05);
}

TEST(Differentiator, GivesNoEstimateWhereTheWindowIsCutOrOneSided) {
  std::vector<double> t;
  for (int i = 0; i <= 1000; ++i) t.push_back(1e-3 * i);
  for (int i = 1; i <= 1000; ++i) t.push_back(1.2 + 1e-3 * i);  // a 200 ms gap at 1.0 s
  const LocalQuadraticDifferentiator d(t, 0.05);
  EXPECT_FALSE(d.valid(0));
  EXPECT_FALSE(d.valid(23));  // t = 23 ms: the window would start before the log
  EXPECT_TRUE(d.valid(26));
  EXPECT_TRUE(d.valid(500));
  EXPECT_FALSE(d.valid(1000));  // the last sample before the gap: nothing after it
  EXPECT_FALSE(d.valid(1001));  // the first after it: nothing before
  EXPECT_TRUE(d.valid(1100));
  EXPECT_FALSE(d.valid(t.size() - 1));
  EXPECT_THROW(LocalQuadraticDifferentiator(t, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace crisp
