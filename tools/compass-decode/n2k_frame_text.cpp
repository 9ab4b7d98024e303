#include "tools/compass-decode/n2k_frame_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "can/error_frame.hpp"
#include "can/nmea2000/n2k_codec.hpp"
#include "can/nmea2000/pgn_list.hpp"
#include "can/nmea2000/product_information.hpp"
#include "can/nmea2000/standard_pgns.hpp"
#include "tools/compass-decode/frame_text.hpp"

namespace cgw::can {
namespace {

using Clock = n2k::FastPacketAssembler::Clock;

std::string header(std::string_view name, const n2k::N2kId& id) {
  return std::string(name) + " pgn=" + std::to_string(id.pgn) +
         " src=" + std::to_string(id.source) + " dst=" + std::to_string(id.destination) +
         " prio=" + std::to_string(id.priority);
}

// As the native text, plus NMEA 2000's "error" value (one below not-available).
std::string n2k_signal_text(const SignalSpec& s, const SignalValue& v) {
  if (v.status == SignalStatus::out_of_range && s.length >= 3 && v.raw == s.not_available_raw - 1) {
    return "Error";
  }
  return signal_text(s, v);
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7F || c == '"' || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string hex64(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llX", static_cast<unsigned long long>(v));
  return buf;
}

std::string name_fields(std::uint64_t name) {
  const auto bits = [name](unsigned at, unsigned len) {
    return std::to_string((name >> at) & ((std::uint64_t{1} << len) - 1u));
  };
  return "  Name=" + hex64(name) + "  UniqueNumber=" + bits(0, 21) +
         "  ManufacturerCode=" + bits(21, 11) + "  DeviceInstanceLower=" + bits(32, 3) +
         "  DeviceInstanceUpper=" + bits(35, 5) + "  DeviceFunction=" + bits(40, 8) +
         "  DeviceClass=" + bits(49, 7) + "  SystemInstance=" + bits(56, 4) +
         "  IndustryGroup=" + bits(60, 3) + "  ArbitraryAddressCapable=" + bits(63, 1);
}

std::string product_text(const n2k::ProductInformation& p) {
  char version[32];
  std::snprintf(version, sizeof version, "%u.%03u", p.nmea2000_version / 1000u,
                p.nmea2000_version % 1000u);
  std::string level = std::to_string(p.certification_level);
  if (p.certification_level == 0) level = "Level A";
  if (p.certification_level == 1) level = "Level B";
  return std::string("  Nmea2000Version=") + version +
         "  ProductCode=" + std::to_string(p.product_code) +
         "  ModelId=" + quoted(p.model_id.view()) +
         "  SoftwareVersion=" + quoted(p.software_version.view()) +
         "  ModelVersion=" + quoted(p.model_version.view()) +
         "  ModelSerialCode=" + quoted(p.model_serial_code.view()) +
         "  CertificationLevel=" + level +
         "  LoadEquivalency=" + std::to_string(p.load_equivalency) + " x 50 mA";
}

std::string pgn_list_text(const n2k::PgnList& l) {
  const std::string_view fn = n2k::lookup_name(l.function);
  std::string out =
      "  FunctionCode=" +
      (fn.empty() ? "unnamed(raw " + std::to_string(static_cast<unsigned>(l.function)) + ")"
                  : std::string(fn));
  out += "  PGNs=";
  for (std::size_t i = 0; i < l.count; ++i) {
    if (i > 0) out += ",";
    out += std::to_string(l.pgns[i]);
  }
  return out;
}

std::string_view fast_packet_name(std::uint32_t pgn) {
  if (pgn == n2k::kPgnProductInformation) return "ProductInformation";
  if (pgn == n2k::kPgnPgnList) return "PgnList";
  return {};
}

std::string drop_reason(const n2k::FastPacketCounters& a, const n2k::FastPacketCounters& b) {
  if (b.out_of_order > a.out_of_order) return "; partial packet dropped: frame out of order";
  if (b.sequence_changed > a.sequence_changed) {
    return "; partial packet dropped: new sequence counter before it completed";
  }
  if (b.timed_out > a.timed_out) return "; a partial packet timed out (750 ms)";
  if (b.evicted > a.evicted) return "; a partial packet was evicted";
  return {};
}

}  // namespace

Clock::time_point N2kFrameText::time_of(const CandumpRecord& r) {
  double seconds = 0.0;
  const std::string_view ts = r.timestamp;
  const auto [ptr, ec] = std::from_chars(ts.data(), ts.data() + ts.size(), seconds);
  // |t| < 4e9 s: the time and the difference of two fit in int64 nanoseconds (NaN, inf fail).
  if (!ts.empty() && ec == std::errc() && ptr == ts.data() + ts.size() && std::abs(seconds) < 4e9) {
    last_ = Clock::time_point(
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
  } else {
    last_ += std::chrono::milliseconds(1);  // no timestamp: consecutive lines are 1 ms apart
  }
  return last_;
}

std::string N2kFrameText::describe_fast_packet(const n2k::N2kId& id, const can_frame& f,
                                               Clock::time_point t) {
  const std::string_view name = fast_packet_name(id.pgn);
  const n2k::FastPacketCounters before = assembler_.counters();
  const auto done = assembler_.push(id, f, t);
  const n2k::FastPacketCounters after = assembler_.counters();
  if (done) {
    std::string out = header(name, done->id) + " (fast packet, " + std::to_string(done->frames) +
                      (done->frames == 1 ? " frame" : " frames") + drop_reason(before, after) + ")";
    if (id.pgn == n2k::kPgnProductInformation) {
      const auto p = n2k::decode_product_information(done->payload.view());
      if (!p) {
        return out + "  malformed: " + std::to_string(done->payload.size) + " bytes, expected 134";
      }
      return out + product_text(*p);
    }
    const auto l = n2k::decode_pgn_list(done->payload.view());
    return l ? out + pgn_list_text(*l) : out + "  malformed: empty";
  }
  std::string out = header(name, id);
  if (f.len < 1) return out + "  fast-packet frame without data";
  const unsigned index = f.data[0] & 0x1Fu;
  const unsigned sequence = f.data[0] >> 5;
  out += "  fast-packet frame " + std::to_string(index) + ", sequence " + std::to_string(sequence);
  if (index == 0 && f.len >= 2) out += ", " + std::to_string(f.data[1]) + " bytes";
  if (after.without_start > before.without_start) out += ", no packet in progress";
  if (after.malformed > before.malformed) out += ", malformed";
  return out + drop_reason(before, after);
}

std::string N2kFrameText::describe_frame(const can_frame& f, bool fd, Clock::time_point t) {
  if (fd) return "CAN FD frame, not decoded (NMEA 2000 is classic CAN)";
  if (const auto err = classify_error_frame(f)) return "ERRORFRAME " + describe(*err);
  if ((f.can_id & CAN_EFF_FLAG) == 0) return "standard (11-bit) ID, not NMEA 2000";
  if ((f.can_id & CAN_RTR_FLAG) != 0) return "remote request, not used by NMEA 2000";
  const auto id = n2k::parse_can_id(f.can_id);
  if (!id) return "unknown ID";

  if (!fast_packet_name(id->pgn).empty()) return describe_fast_packet(*id, f, t);
  if (id->pgn == n2k::kPgnIsoAddressClaim) {
    const auto claim = n2k::decode<n2k::IsoAddressClaim>(f);
    if (!claim)
      return header("IsoAddressClaim", *id) + "  malformed: " + std::to_string(f.len) +
             " data bytes, expected 8";
    return header("IsoAddressClaim", *id) + name_fields(claim->message.name);
  }

  if (const n2k::N2kMessageSpec* m =
          n2k::identify(f, opt_.manufacturer_code, opt_.gateway_address)) {
    std::string out = header(m->name, *id);
    const DecodedSignals d = n2k::decode_signals(*m, n2k::payload_of_frame(f));
    for (std::size_t i = m->proprietary ? 2 : 0; i < d.count; ++i) {
      out += "  " + std::string(m->signals[i].name) + "=" +
             n2k_signal_text(m->signals[i], d.values[i]);
    }
    return out;
  }

  // Known PGN, wrong layout; or a proprietary PGN that is not ours; or unknown.
  const std::span<const std::uint8_t> payload = n2k::payload_of_frame(f);
  if (n2k::is_proprietary_single_frame(id->pgn)) {
    const auto h = n2k::read_proprietary_header(payload);
    std::string out = "pgn=" + std::to_string(id->pgn) + " src=" + std::to_string(id->source) +
                      " dst=" + std::to_string(id->destination) +
                      " prio=" + std::to_string(id->priority) + "  proprietary";
    if (!h) return out + ", too short for its header";
    out += ", manufacturer " + std::to_string(h->manufacturer_code) + ", industry " +
           std::to_string(h->industry_code);
    if (h->manufacturer_code == opt_.manufacturer_code &&
        h->industry_code == n2k::kIndustryMarine) {
      if (f.len != 8)
        return out + ": malformed, " + std::to_string(f.len) + " data bytes, expected 8";
      if (id->pgn != n2k::kPgnProprietaryAddressed) return out + ": ours, but an undefined PGN";
      return out + ": ours, but neither to nor from the gateway address " +
             std::to_string(opt_.gateway_address) + " (see --gateway-address)";
    }
    return out + ": not a compass-gateway message";
  }
  for (const n2k::N2kMessageSpec& m : n2k::kN2kCatalog) {
    if (!m.proprietary && m.pgn == id->pgn) {
      return header(m.name, *id) + "  malformed: " + std::to_string(f.len) +
             " data bytes, expected " + std::to_string(m.dlc);
    }
  }
  return "pgn=" + std::to_string(id->pgn) + " src=" + std::to_string(id->source) +
         " dst=" + std::to_string(id->destination) + " prio=" + std::to_string(id->priority) +
         "  unknown PGN";
}

std::string N2kFrameText::describe_record(const CandumpRecord& r) {
  std::string out;
  if (!r.timestamp.empty()) out += "(" + std::string(r.timestamp) + ") ";
  out += std::string(r.interface) + " ";
  if (r.fd) {
    std::string id = format_log_frame(r.frame);
    out += id.substr(0, id.find('#')) + "##(" + std::to_string(r.frame.len) + " bytes)";
  } else {
    out += format_log_frame(r.frame);
  }
  out += "  " + describe_frame(r.frame, r.fd, time_of(r));
  return out;
}

}  // namespace cgw::can
