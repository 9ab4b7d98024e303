// The lookup (enumeration) fields of the NMEA 2000 PGNs the gateway speaks, with canboat's names
// for them (canboat PGN database, LookupEnumerations), as the DBC's VAL_ tables, compass-decode
// and canboatjs show them. Values are wire values. A field's largest raw value is "not available"
// and the one below it "error" unless the lookup names it (canboat's rule for lookups).
#pragma once

#include <cstdint>
#include <string_view>

namespace cgw::can::n2k {

// DIRECTION_REFERENCE, 2 bits (127250 Reference).
enum class DirectionReference : std::uint8_t {
  true_north = 0,
  magnetic = 1,
  error = 2,
  not_available = 3,
};

// MAGNETIC_VARIATION, 4 bits (127258 Source).
enum class MagneticVariationSource : std::uint8_t {
  manual = 0,
  automatic_chart = 1,
  automatic_table = 2,
  automatic_calculation = 3,
  wmm_2000 = 4,
  wmm_2005 = 5,
  wmm_2010 = 6,
  wmm_2015 = 7,
  wmm_2020 = 8,
  wmm_2025 = 9,
};

// ISO_CONTROL, 8 bits (59392 Control).
enum class IsoControl : std::uint8_t {
  ack = 0,
  nak = 1,
  access_denied = 2,
  address_busy = 3,
};

// CONTROLLER_STATE, 2 bits (126993 Controller 1/2 State).
enum class ControllerState : std::uint8_t {
  error_active = 0,
  error_passive = 1,
  bus_off = 2,
  not_available = 3,
};

// EQUIPMENT_STATUS, 2 bits (126993 Equipment Status).
enum class EquipmentStatus : std::uint8_t {
  operational = 0,
  fault = 1,
  not_available = 3,
};

// PGN_LIST_FUNCTION, 8 bits (126464 Function Code).
enum class PgnListFunction : std::uint8_t {
  transmit = 0,  // "Transmit PGN list": the PGNs this device sends
  receive = 1,   // "Receive PGN list": the PGNs it reads
};

// INDUSTRY_CODE, 3 bits (proprietary header, NAME).
inline constexpr std::uint8_t kIndustryMarine = 4;

constexpr std::string_view lookup_name(DirectionReference v) noexcept {
  switch (v) {
    case DirectionReference::true_north:
      return "True";
    case DirectionReference::magnetic:
      return "Magnetic";
    case DirectionReference::error:
      return "Error";
    case DirectionReference::not_available:
      return {};
  }
  return {};
}

constexpr std::string_view lookup_name(MagneticVariationSource v) noexcept {
  switch (v) {
    case MagneticVariationSource::manual:
      return "Manual";
    case MagneticVariationSource::automatic_chart:
      return "Automatic Chart";
    case MagneticVariationSource::automatic_table:
      return "Automatic Table";
    case MagneticVariationSource::automatic_calculation:
      return "Automatic Calculation";
    case MagneticVariationSource::wmm_2000:
      return "WMM 2000";
    case MagneticVariationSource::wmm_2005:
      return "WMM 2005";
    case MagneticVariationSource::wmm_2010:
      return "WMM 2010";
    case MagneticVariationSource::wmm_2015:
      return "WMM 2015";
    case MagneticVariationSource::wmm_2020:
      return "WMM 2020";
    case MagneticVariationSource::wmm_2025:
      return "WMM 2025";
  }
  return {};
}

constexpr std::string_view lookup_name(IsoControl v) noexcept {
  switch (v) {
    case IsoControl::ack:
      return "ACK";
    case IsoControl::nak:
      return "NAK";
    case IsoControl::access_denied:
      return "Access Denied";
    case IsoControl::address_busy:
      return "Address Busy";
  }
  return {};
}

constexpr std::string_view lookup_name(ControllerState v) noexcept {
  switch (v) {
    case ControllerState::error_active:
      return "Error Active";
    case ControllerState::error_passive:
      return "Error Passive";
    case ControllerState::bus_off:
      return "Bus Off";
    case ControllerState::not_available:
      return {};
  }
  return {};
}

constexpr std::string_view lookup_name(EquipmentStatus v) noexcept {
  switch (v) {
    case EquipmentStatus::operational:
      return "Operational";
    case EquipmentStatus::fault:
      return "Fault";
    case EquipmentStatus::not_available:
      return {};
  }
  return {};
}

constexpr std::string_view lookup_name(PgnListFunction v) noexcept {
  switch (v) {
    case PgnListFunction::transmit:
      return "Transmit PGN list";
    case PgnListFunction::receive:
      return "Receive PGN list";
  }
  return {};
}

constexpr std::string_view industry_code_name(std::int64_t raw) noexcept {
  return raw == kIndustryMarine ? std::string_view("Marine") : std::string_view();
}

// The name of raw value `raw` of lookup E ("" when it has none); for the catalog's SignalSpecs.
template <class E>
constexpr std::string_view lookup_wire_name(std::int64_t raw) noexcept {
  if (raw < 0 || raw > 255) return {};
  return lookup_name(static_cast<E>(raw));
}

}  // namespace cgw::can::n2k
