#include "can/netlink_link_report.hpp"

#include <algorithm>
#include <cstring>

#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sys/socket.h>

namespace cgw::can {
namespace {

// <linux/if.h> has IFF_LOWER_UP but clashes with <net/if.h>; the value is ABI.
constexpr std::uint32_t kIffLowerUp = 1u << 16;

constexpr std::size_t kHeader = sizeof(nlmsghdr);    // 16
constexpr std::size_t kIfInfo = sizeof(ifinfomsg);   // 16
constexpr std::size_t kAttrHeader = sizeof(nlattr);  // 4
static_assert(kHeader == 16 && kIfInfo == 16 && kAttrHeader == 4);

constexpr std::size_t align4(std::size_t n) noexcept {
  return (n + 3) & ~std::size_t{3};
}

// Reads by memcpy: a received buffer promises no alignment, and the bytes are checked first.
template <class T>
T read(std::span<const std::uint8_t> b, std::size_t at) noexcept {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

// Calls f(type, payload) for each attribute in `b`; false when an attribute's length is
// impossible (shorter than its header or running past the end) or f says so.
template <class F>
bool for_each_attribute(std::span<const std::uint8_t> b, F&& f) noexcept {
  std::size_t off = 0;
  while (b.size() - off >= kAttrHeader) {
    const auto len = read<std::uint16_t>(b, off);
    const auto type = static_cast<std::uint16_t>(read<std::uint16_t>(b, off + 2) & NLA_TYPE_MASK);
    if (len < kAttrHeader || len > b.size() - off) return false;
    if (!f(type, b.subspan(off + kAttrHeader, len - kAttrHeader))) return false;
    off += std::min(align4(len), b.size() - off);
  }
  // A few bytes too short for a header cannot be padding: the kernel pads to 4.
  return off == b.size();
}

bool decode_can_data(std::span<const std::uint8_t> data, InterfaceReport& r) noexcept {
  return for_each_attribute(data, [&r](std::uint16_t type, std::span<const std::uint8_t> p) {
    if (type == IFLA_CAN_STATE) {
      if (p.size() < sizeof(std::uint32_t)) return false;
      const auto s = read<std::uint32_t>(p, 0);
      if (s <= CAN_STATE_SLEEPING) {
        r.can_state = static_cast<CanState>(s);
      } else {
        r.can_state.reset();
      }
    } else if (type == IFLA_CAN_BERR_COUNTER) {
      if (p.size() < sizeof(can_berr_counter)) return false;
      const auto c = read<can_berr_counter>(p, 0);
      r.error_counters = ErrorCounters{c.txerr, c.rxerr};
    }
    return true;
  });
}

bool decode_link_info(std::span<const std::uint8_t> info, InterfaceReport& r) noexcept {
  std::optional<std::span<const std::uint8_t>> data;
  bool has_kind = false;
  const bool ok =
      for_each_attribute(info, [&](std::uint16_t type, std::span<const std::uint8_t> p) {
        if (type == IFLA_INFO_KIND) {
          const auto* chars = reinterpret_cast<const char*>(p.data());
          const auto nul = std::find(chars, chars + p.size(), '\0');
          r.set_kind(std::string_view(chars, static_cast<std::size_t>(nul - chars)));
          has_kind = true;
        } else if (type == IFLA_INFO_DATA) {
          data = p;
        }
        return true;
      });
  if (!ok) return false;
  // IFLA_INFO_DATA is the kind's own attribute space: attribute 4 is IFLA_CAN_STATE only for
  // "can" (for "vlan" it is something else entirely), so only that kind's data is read.
  if (data && has_kind && r.kind() == "can") return decode_can_data(*data, r);
  return true;
}

bool decode_newlink(std::span<const std::uint8_t> body, InterfaceReport& r) noexcept {
  if (body.size() < kIfInfo) return false;
  const auto info = read<ifinfomsg>(body, 0);
  r.index = info.ifi_index;
  r.up = (info.ifi_flags & IFF_UP) != 0;
  r.carrier = (info.ifi_flags & kIffLowerUp) != 0;
  const std::size_t attrs = std::min(align4(kIfInfo), body.size());
  return for_each_attribute(body.subspan(attrs),
                            [&r](std::uint16_t type, std::span<const std::uint8_t> p) {
                              return type != IFLA_LINKINFO || decode_link_info(p, r);
                            });
}

}  // namespace

void InterfaceReport::set_kind(std::string_view k) noexcept {
  kind_length_ = static_cast<std::uint8_t>(std::min(k.size(), kMaxKind));
  kind_.fill('\0');
  std::copy_n(k.data(), kind_length_, kind_.data());
}

LinkReply decode_link_reply(std::span<const std::uint8_t> datagram, std::uint32_t seq) noexcept {
  LinkReply out;
  std::size_t off = 0;
  while (datagram.size() - off >= kHeader) {
    const auto h = read<nlmsghdr>(datagram, off);
    if (h.nlmsg_len < kHeader || h.nlmsg_len > datagram.size() - off) return {};
    const auto body = datagram.subspan(off + kHeader, h.nlmsg_len - kHeader);
    off += std::min(align4(h.nlmsg_len), datagram.size() - off);
    if (h.nlmsg_seq != seq) continue;  // a late answer to an earlier request
    if (h.nlmsg_type == NLMSG_ERROR) {
      if (body.size() < sizeof(int)) return {};
      const int e = read<int>(body, 0);
      if (e == 0) continue;  // an acknowledgement carries no report
      // The kernel sends -errno; anything else is not an errno.
      if (e > 0 || e < -4095) return {};
      out.kind = LinkReplyKind::error;
      out.error = -e;
      return out;
    }
    if (h.nlmsg_type == RTM_NEWLINK) {
      if (!decode_newlink(body, out.report)) return {};
      out.kind = LinkReplyKind::report;
      return out;
    }
  }
  if (off != datagram.size()) return {};  // trailing bytes too short for a header
  out.kind = LinkReplyKind::unrelated;
  return out;
}

std::size_t encode_link_request(std::span<std::uint8_t> out, int index,
                                std::uint32_t seq) noexcept {
  if (out.size() < kLinkRequestSize) return 0;
  nlmsghdr h{};
  h.nlmsg_len = kLinkRequestSize;
  h.nlmsg_type = RTM_GETLINK;
  h.nlmsg_flags = NLM_F_REQUEST;
  h.nlmsg_seq = seq;
  ifinfomsg info{};
  info.ifi_family = AF_UNSPEC;
  info.ifi_index = index;
  nlattr a{};
  a.nla_len = kAttrHeader + sizeof(std::uint32_t);
  a.nla_type = IFLA_EXT_MASK;
  const std::uint32_t mask = RTEXT_FILTER_SKIP_STATS;
  std::uint8_t* p = out.data();
  std::memcpy(p, &h, sizeof h);
  std::memcpy(p + kHeader, &info, sizeof info);
  std::memcpy(p + kHeader + kIfInfo, &a, sizeof a);
  std::memcpy(p + kHeader + kIfInfo + kAttrHeader, &mask, sizeof mask);
  static_assert(kHeader + kIfInfo + kAttrHeader + sizeof mask == kLinkRequestSize);
  return kLinkRequestSize;
}

std::string_view can_state_name(CanState s) noexcept {
  switch (s) {
    case CanState::error_active:
      return "error-active";
    case CanState::error_warning:
      return "error-warning";
    case CanState::error_passive:
      return "error-passive";
    case CanState::bus_off:
      return "bus-off";
    case CanState::stopped:
      return "stopped";
    case CanState::sleeping:
      return "sleeping";
  }
  return "unknown";
}

}  // namespace cgw::can
