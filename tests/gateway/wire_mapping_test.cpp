// calib's codes onto the wire enums, by name: every wire Reason whose name is the CamelCase of
// a calib code must be the value to_wire() picks, so a code added on either side is caught.
#include "gateway/core/wire_mapping.hpp"

#include <cctype>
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

TEST(WireMapping, EveryCalibReasonWithAWireNameMapsToIt) {
  const auto reasons = all_calib_reasons();
  ASSERT_GE(reasons.size(), 5u);
  for (calib::Reason r : reasons) {
    const std::string name = camel(calib::to_string(r));
    std::optional<can::Reason> wire_of_same_name;
    for (int raw = 0; raw < 255; ++raw) {
      if (can::enum_wire_name<can::Reason>(raw) == name) {
        wire_of_same_name = static_cast<can::Reason>(raw);
      }
    }
    EXPECT_EQ(to_wire(r), wire_of_same_name) << calib::to_string(r);
  }
}

TEST(WireMapping, TheIssuesReasonCodesAllHaveWireValues) {
  for (calib::Reason r : {calib::Reason::too_few_samples, calib::Reason::insufficient_coverage,
                          calib::Reason::field_nearly_parallel_to_axis, calib::Reason::not_planar,
                          calib::Reason::angles_out_of_range}) {
    EXPECT_TRUE(to_wire(r).has_value()) << calib::to_string(r);
  }
}

TEST(WireMapping, QualityByName) {
  for (calib::Quality q : {calib::Quality::good, calib::Quality::poor, calib::Quality::rejected}) {
    EXPECT_EQ(can::wire_name(to_wire(q)), camel(calib::to_string(q)));
  }
}

TEST(WireMapping, FirstWireReasonSkipsCodesWithoutAWireValue) {
  const std::vector<calib::Reason> none;
  EXPECT_EQ(first_wire_reason(none), can::Reason::none);
  const std::vector<calib::Reason> list{calib::Reason::angles_out_of_range,
                                        calib::Reason::not_planar};
  EXPECT_EQ(first_wire_reason(list), can::Reason::angles_out_of_range);
  // Whatever calib codes lack a wire value are skipped in favour of the next one.
  for (calib::Reason r : all_calib_reasons()) {
    if (to_wire(r)) continue;
    const std::vector<calib::Reason> l{r, calib::Reason::insufficient_coverage};
    EXPECT_EQ(first_wire_reason(l), can::Reason::insufficient_coverage) << calib::to_string(r);
  }
}

}  // namespace
}  // namespace cgw::gateway
