#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace qplan::runtime {

/// 95% Wilson score interval for `successes` out of `trials` (z = 1.96).
inline std::array<double, 2> wilsonInterval95(long successes, long trials) {
  if (trials <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

/// The 0.975 quantile of Student's t with `df` >= 1 degrees of freedom: the
/// tabulated values for df <= 30, the Cornish-Fisher expansion beyond
/// (within 1e-4 of the exact quantile there).
inline double studentT975(std::size_t df) {
  static constexpr double kTable[30] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (df == 0) return std::nan("");
  if (df <= 30) return kTable[df - 1];
  const double z = 1.959963984540054, n = static_cast<double>(df);
  const double z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n);
}

/// Mean, sample standard deviation and the 95% t interval of the mean over
/// independent runs (seeds). n = 1: sd and the interval are NaN.
struct MeanInterval {
  std::size_t n = 0;
  double mean = std::nan(""), sd = std::nan(""), low = std::nan(""), high = std::nan("");
};

inline MeanInterval meanInterval95(const std::vector<double>& values) {
  MeanInterval m;
  m.n = values.size();
  if (m.n == 0) return m;
  double sum = 0.0;
  for (double v : values) sum += v;
  m.mean = sum / static_cast<double>(m.n);
  if (m.n < 2) return m;
  double squares = 0.0;
  for (double v : values) squares += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(squares / static_cast<double>(m.n - 1));
  const double half = studentT975(m.n - 1) * m.sd / std::sqrt(static_cast<double>(m.n));
  m.low = m.mean - half;
  m.high = m.mean + half;
  return m;
}

}  // namespace qplan::runtime
