// The geometry of a swing in the sensor frame: the TLS plane, the circle the samples trace in
// it, each sample's angle about the circle's centre and the coverage those angles give. Angles
// are measured about the fitted centre (not the origin or the centroid) so that a partial arc
// and a hard-iron offset are measured correctly. Units: the input's.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "calib/circle_fit.hpp"
#include "calib/coverage.hpp"
#include "calib/plane_fit.hpp"

namespace cgw::calib {

struct SwingGeometry {
  PlaneFit plane;
  std::optional<CircleFit> circle;  // in the (u, v) coordinates of the plane about its centroid
  Eigen::Vector3d circle_centre_sensor = Eigen::Vector3d::Zero();
  std::vector<double> angles_rad;  // per sample about the circle centre (empty without circle)
  ArcCoverage coverage;
};

// In-plane coordinates (p - origin) . u, (p - origin) . v.
std::vector<Eigen::Vector2d> project_to_plane(std::span<const Eigen::Vector3d> points,
                                              const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& u, const Eigen::Vector3d& v);

// nullopt when fewer than 3 points.
std::optional<SwingGeometry> analyse_swing(std::span<const Eigen::Vector3d> points,
                                           double max_contiguous_gap_deg);

}  // namespace cgw::calib
