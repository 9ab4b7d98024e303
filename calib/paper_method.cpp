#include "calib/paper_method.hpp"

#include <cmath>
#include <limits>

namespace cgw::calib {

namespace {

struct Slope {
  double slope = 0.0;
  double sigma = std::numeric_limits<double>::infinity();
  bool ok = false;
};

// OLS slope of z on x, with its standard error from the residuals.
Slope ols_slope(const std::vector<double>& x, const std::vector<double>& z) noexcept {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, mz = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    mz += z[i];
  }
  mx /= n;
  mz /= n;
  double sxx = 0.0, sxz = 0.0, szz = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mx;
    const double dz = z[i] - mz;
    sxx += dx * dx;
    sxz += dx * dz;
    szz += dz * dz;
  }
  Slope s;
  if (!(sxx > 0.0)) return s;
  s.slope = sxz / sxx;
  const double rss = std::max(0.0, szz - s.slope * sxz);
  s.sigma = x.size() > 2 ? std::sqrt(rss / (n - 2.0) / sxx) : s.sigma;
  s.ok = true;
  return s;
}

}  // namespace

PaperFit fit_paper(std::span<const Eigen::Vector3d> points, int max_iterations,
                   double tolerance_rad, PaperCompensation compensation) {
  PaperFit fit;
  if (points.size() < 3) return fit;
  std::vector<double> x(points.size()), y(points.size()), z(points.size());

  const auto compensate_into = [&](const Misalignment& m) {
    const Eigen::Matrix3d c = compensation == PaperCompensation::exact
                                  ? Eigen::Matrix3d(sensor_from_body(m).transpose())
                                  : small_angle_body_from_sensor(m);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d b = c * points[i];
      x[i] = b.x();
      y[i] = b.y();
      z[i] = b.z();
    }
  };

  Misalignment total{};
  for (int it = 0; it < max_iterations; ++it) {
    compensate_into(total);
    const Slope sx = ols_slope(x, z);
    const Slope sy = ols_slope(y, z);
    if (!sx.ok || !sy.ok) break;
    const IterationStep step{-std::atan(sx.slope), -std::atan(sy.slope)};
    fit.steps.push_back(step);
    total.alpha_rad += step.alpha_rad;
    total.beta_rad += step.beta_rad;
    if (std::abs(step.alpha_rad) < tolerance_rad && std::abs(step.beta_rad) < tolerance_rad) {
      fit.converged = true;
      break;
    }
  }
  fit.misalignment = total;

  // The uncertainty of the final answer: one more regression on the data compensated with it.
  compensate_into(total);
  const Slope sx = ols_slope(x, z);
  const Slope sy = ols_slope(y, z);
  // d(-atan b)/db = -1 / (1 + b^2)
  fit.sigma_alpha_rad = sx.sigma / (1.0 + sx.slope * sx.slope);
  fit.sigma_beta_rad = sy.sigma / (1.0 + sy.slope * sy.slope);
  return fit;
}

}  // namespace cgw::calib
