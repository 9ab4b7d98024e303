// Classic marine deviation coefficients of a compass swing, in degrees:
//     deviation(h) = A + B sin h + C cos h + D sin 2h + E cos 2h,
// h the compass (uncorrected) heading, deviation = magnetic heading - compass heading (east
// positive). B..E follow from the in-plane iron ellipse; A (a constant heading offset: lubber
// line / mounting yaw) is not observable from a swing alone and needs a reference heading.
#pragma once

#include <optional>

namespace cgw::calib {

struct DeviationCoefficients {
  std::optional<double> a_deg;  // only with reference headings
  double b_deg = 0.0;
  double c_deg = 0.0;
  double d_deg = 0.0;
  double e_deg = 0.0;
  double peak_error_before_deg = 0.0;  // predicted peak heading error without the iron correction
  double peak_error_after_deg = 0.0;   // predicted peak heading error with it
};

}  // namespace cgw::calib
