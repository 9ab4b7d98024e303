#include "calib/swing_geometry.hpp"

#include <cmath>

namespace cgw::calib {

std::vector<Eigen::Vector2d> project_to_plane(std::span<const Eigen::Vector3d> points,
                                              const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - origin;
    out.emplace_back(d.dot(u), d.dot(v));
  }
  return out;
}

std::optional<SwingGeometry> analyse_swing(std::span<const Eigen::Vector3d> points,
                                           double max_contiguous_gap_deg) {
  auto plane = fit_plane(points);
  if (!plane) return std::nullopt;
  SwingGeometry g;
  g.plane = *plane;
  const Eigen::Vector3d u = g.plane.in_plane_u();
  const Eigen::Vector3d v = g.plane.in_plane_v();
  const auto uv = project_to_plane(points, g.plane.centroid, u, v);
  g.circle = fit_circle(uv);
  if (g.circle) {
    g.circle_centre_sensor = g.plane.centroid + g.circle->centre.x() * u + g.circle->centre.y() * v;
    g.angles_rad.reserve(uv.size());
    for (const auto& p : uv) {
      const Eigen::Vector2d d = p - g.circle->centre;
      g.angles_rad.push_back(std::atan2(d.y(), d.x()));
    }
    g.coverage = measure_coverage(g.angles_rad, max_contiguous_gap_deg);
  } else {
    g.circle_centre_sensor = g.plane.centroid;
  }
  return g;
}

}  // namespace cgw::calib
