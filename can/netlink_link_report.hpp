// What the kernel says about one network interface, decoded from an rtnetlink reply
// (RTM_NEWLINK, NETLINK_ROUTE): whether it is up, its kind ("can", "vcan", "vxcan", ...) and —
// only for a real CAN controller (kind "can", drivers on can-dev) — the controller's own
// fault-confinement state (IFLA_CAN_STATE) and, where the driver can read them, its error
// counters (IFLA_CAN_BERR_COUNTER). That is where the transport takes GatewayHealth.BusState
// from: an error frame can be sent by any local process, the interface's state cannot.
//
// Pure and noexcept: bytes in, a value out. Every length in the message is checked against the
// bytes actually there (the decoder is meant to be fuzzed); anything inconsistent makes the whole
// reply `malformed`, nothing in it is trusted. The request is built here too, so the I/O layer
// (can/link_query.hpp) only sends and receives bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace cgw::can {

// enum can_state of <linux/can/netlink.h>, same numbers.
enum class CanState : std::uint8_t {
  error_active = 0,
  error_warning = 1,
  error_passive = 2,
  bus_off = 3,
  stopped = 4,   // the interface is down (or the controller not started)
  sleeping = 5,  // the controller is in sleep mode
};

// struct can_berr_counter: the controller's transmit and receive error counters.
struct ErrorCounters {
  std::uint16_t tx = 0;
  std::uint16_t rx = 0;
  friend bool operator==(const ErrorCounters&, const ErrorCounters&) = default;
};

struct InterfaceReport {
  int index = 0;
  bool up = false;       // IFF_UP: administratively up
  bool carrier = false;  // IFF_LOWER_UP: a CAN controller drops its carrier at bus-off
  // Only kind "can" reports these; vcan and vxcan have no controller and report neither.
  // A state number this decoder does not know (a newer kernel) is left out, not guessed.
  std::optional<CanState> can_state;
  std::optional<ErrorCounters> error_counters;  // only drivers with do_get_berr_counter

  // IFLA_INFO_KIND, at most kMaxKind characters (longer kinds are cut, none is that long).
  static constexpr std::size_t kMaxKind = 15;
  std::string_view kind() const noexcept { return {kind_.data(), kind_length_}; }
  void set_kind(std::string_view k) noexcept;

  std::array<char, kMaxKind> kind_{};
  std::uint8_t kind_length_ = 0;

  friend bool operator==(const InterfaceReport&, const InterfaceReport&) = default;
};

enum class LinkReplyKind : std::uint8_t {
  report,     // an RTM_NEWLINK answering our sequence number: `report` holds it
  error,      // the kernel refused the request (NLMSG_ERROR): `error` holds the errno (ENODEV)
  unrelated,  // well-formed but nothing for this request (another sequence number, an ack)
  malformed,  // truncated or inconsistent lengths
};

struct LinkReply {
  LinkReplyKind kind = LinkReplyKind::malformed;
  InterfaceReport report{};
  int error = 0;  // positive errno, for kind == error
};

// One datagram read from the NETLINK_ROUTE socket; only messages carrying `seq` are answers.
// The first answer in the datagram is taken.
LinkReply decode_link_reply(std::span<const std::uint8_t> datagram, std::uint32_t seq) noexcept;

// RTM_GETLINK for the interface with this index, statistics left out (a smaller reply). Writes
// kLinkRequestSize bytes and returns that, or 0 when `out` is too small.
inline constexpr std::size_t kLinkRequestSize = 40;
std::size_t encode_link_request(std::span<std::uint8_t> out, int index, std::uint32_t seq) noexcept;

// "error-active", "bus-off", ... as `ip -details link` prints them (lower case).
std::string_view can_state_name(CanState s) noexcept;

}  // namespace cgw::can
