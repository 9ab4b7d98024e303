// Real SocketCAN through Boost.Asio on vcan0: one socket sends a standard and an extended frame,
// another receives both asynchronously. Runs under tools/vcan-run (label vcan).
#include <array>
#include <chrono>
#include <cstring>
#include <functional>
#include <vector>

#include <boost/asio/buffer.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <gtest/gtest.h>

#include "can/raw_protocol.hpp"

namespace {

using cgw::can::RawEndpoint;
using cgw::can::RawProtocol;

RawProtocol::socket open_bound(boost::asio::io_context& io, const char* ifname) {
  std::error_code ec;
  const int index = cgw::can::interface_index(ifname, ec);
  EXPECT_FALSE(ec) << ifname << ": " << ec.message();
  RawProtocol::socket sock(io, RawProtocol{});
  sock.bind(RawEndpoint(index));
  return sock;
}

can_frame make_frame(canid_t id, std::vector<unsigned char> data) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<unsigned char>(data.size());
  std::memcpy(f.data, data.data(), data.size());
  return f;
}

TEST(CanRawSmoke, InterfaceIndexOfMissingInterfaceIsAnError) {
  std::error_code ec;
  EXPECT_EQ(cgw::can::interface_index("nosuchcan7", ec), 0);
  EXPECT_EQ(ec, std::errc::no_such_device);
}

TEST(CanRawSmoke, StandardAndExtendedFramesRoundTripAsynchronously) {
  boost::asio::io_context io;
  auto rx = open_bound(io, "vcan0");
  auto tx = open_bound(io, "vcan0");

  const can_frame sent_std = make_frame(0x123, {0xde, 0xad, 0xbe, 0xef});
  const can_frame sent_ext = make_frame(0x18FF4023u | CAN_EFF_FLAG, {1, 2, 3, 4, 5, 6, 7, 8});

  std::vector<can_frame> received;
  can_frame buf{};
  boost::asio::steady_timer guard(io, std::chrono::seconds(10));
  std::function<void(boost::system::error_code, std::size_t)> on_receive =
      [&](boost::system::error_code ec, std::size_t n) {
        ASSERT_FALSE(ec) << ec.message();
        ASSERT_EQ(n, sizeof(can_frame));
        received.push_back(buf);
        if (received.size() < 2) {
          rx.async_receive(boost::asio::buffer(&buf, sizeof buf), on_receive);
        } else {
          guard.cancel();
        }
      };
  rx.async_receive(boost::asio::buffer(&buf, sizeof buf), on_receive);

  // Sending from the io_context, after the receive is armed, proves the receive is asynchronous.
  boost::asio::post(io, [&] {
    tx.send(boost::asio::buffer(&sent_std, sizeof sent_std));
    tx.send(boost::asio::buffer(&sent_ext, sizeof sent_ext));
  });
  guard.async_wait([&](boost::system::error_code ec) {
    if (!ec) io.stop();  // a frame never arrived: fail below instead of hanging
  });
  io.run();

  ASSERT_EQ(received.size(), 2u);
  EXPECT_EQ(received[0].can_id, 0x123u);
  EXPECT_EQ(received[0].can_id & CAN_EFF_FLAG, 0u);
  EXPECT_EQ(received[0].len, 4);
  EXPECT_EQ(0, std::memcmp(received[0].data, sent_std.data, 4));
  EXPECT_EQ(received[1].can_id & CAN_EFF_MASK, 0x18FF4023u);
  EXPECT_NE(received[1].can_id & CAN_EFF_FLAG, 0u);
  EXPECT_EQ(received[1].can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG), 0u);
  EXPECT_EQ(received[1].len, 8);
  EXPECT_EQ(0, std::memcmp(received[1].data, sent_ext.data, 8));
}

}  // namespace
