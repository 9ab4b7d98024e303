// calib's codes onto the wire enums, by name: every calib code (all of them, iterated) must map
// to the wire Reason named as its CamelCase, and no two to the same one, so a calib code added
// without a wire value is caught.
#include "gateway/calibration/wire_mapping.hpp"

#include <cctype>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/protocol_enum_names.hpp"

namespace cgw::gateway {
namespace {

std::string camel(std::string_view snake) {
  std::string out;
  bool up = true;
  for (char c : snake) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return out;
}

std::vector<calib::Reason> all_calib_reasons() {
  std::vector<calib::Reason> out;
  for (int i = 0; i < 64; ++i) {
    const auto r = static_cast<calib::Reason>(i);
    if (!calib::to_string(r).empty() && calib::reason_from_string(calib::to_string(r)) == r) {
      out.push_back(r);
    }
  }
  return out;
}

TEST(WireMapping, EveryCalibReasonMapsToTheWireValueOfItsName) {
  const auto reasons = all_calib_reasons();
  ASSERT_GE(reasons.size(), 8u);
  for (calib::Reason r : reasons) {
    const std::string name = camel(calib::to_string(r));
    std::optional<can::Reason> wire_of_same_name;
    for (int raw = 0; raw < 255; ++raw) {
      if (can::enum_wire_name<can::Reason>(raw) == name) {
        wire_of_same_name = static_cast<can::Reason>(raw);
      }
    }
    ASSERT_TRUE(wire_of_same_name.has_value())
        << calib::to_string(r) << ": no wire Reason named " << name << " in can/protocol_enums.hpp";
    EXPECT_EQ(to_wire(r), *wire_of_same_name) << calib::to_string(r);
  }
}

TEST(WireMapping, CalibReasonsMapToDistinctWireReasons) {
  std::map<can::Reason, calib::Reason> seen;
  for (calib::Reason r : all_calib_reasons()) {
    const can::Reason w = to_wire(r);
    EXPECT_NE(w, can::Reason::none) << calib::to_string(r);
    const auto [it, fresh] = seen.emplace(w, r);
    EXPECT_TRUE(fresh) << calib::to_string(r) << " and " << calib::to_string(it->second)
                       << " share the wire value " << can::wire_name(w);
  }
}

TEST(WireMapping, TheWireValuesOfCalibReasonsNeverMove) {
  // Frames in logs are decoded with the current DBC: a renumbering would misreport them.
  EXPECT_EQ(static_cast<int>(to_wire(calib::Reason::too_few_samples)), 1);
  EXPECT_EQ(static_cast<int>(to_wire(calib::Reason::angles_out_of_range)), 5);
  EXPECT_EQ(static_cast<int>(to_wire(calib::Reason::not_converged)), 10);
  EXPECT_EQ(static_cast<int>(to_wire(calib::Reason::accel_disagrees)), 11);
  EXPECT_EQ(static_cast<int>(to_wire(calib::Reason::non_finite_input)), 12);
}

TEST(WireMapping, QualityByName) {
  for (calib::Quality q : {calib::Quality::good, calib::Quality::poor, calib::Quality::rejected}) {
    EXPECT_EQ(can::wire_name(to_wire(q)), camel(calib::to_string(q)));
  }
}

TEST(WireMapping, FirstWireReasonIsTheFirstCalibReason) {
  const std::vector<calib::Reason> none;
  EXPECT_EQ(first_wire_reason(none), can::Reason::none);
  for (calib::Reason r : all_calib_reasons()) {
    const std::vector<calib::Reason> l{r, calib::Reason::insufficient_coverage};
    EXPECT_EQ(first_wire_reason(l), to_wire(r)) << calib::to_string(r);
  }
}

}  // namespace
}  // namespace cgw::gateway
