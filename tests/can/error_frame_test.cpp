// Error-frame classification (<linux/can/error.h>), and the bus state tracker, which takes the
// controller state from the interface's report and never from error frames.
#include "can/error_frame.hpp"

#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "can/bus_state_tracker.hpp"

namespace {

using namespace cgw::can;

can_frame error_frame(canid_t classes,
                      std::initializer_list<std::pair<int, std::uint8_t>> bytes = {}) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  for (auto [i, v] : bytes)
    f.data[i] = v;
  return f;
}

TEST(ErrorFrame, DataFramesAreNotErrorFrames) {
  can_frame f{};
  f.can_id = 0x123;
  EXPECT_FALSE(classify_error_frame(f));
}

TEST(ErrorFrame, BusOff) {
  const auto e = classify_error_frame(error_frame(CAN_ERR_BUSOFF));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->state, ControllerState::bus_off);
  EXPECT_EQ(describe(*e), "bus-off");
}

TEST(ErrorFrame, ControllerWarningPassiveActive) {
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_RX_WARNING}}))->state,
            ControllerState::warning);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_TX_WARNING}}))->state,
            ControllerState::warning);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_TX_PASSIVE}}))->state,
            ControllerState::passive);
  // passive wins over warning when both are reported
  EXPECT_EQ(classify_error_frame(
                error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING}}))
                ->state,
            ControllerState::passive);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_ACTIVE}}))->state,
            ControllerState::active);
}

TEST(ErrorFrame, ControllerProblemsWithoutStateChange) {
  const auto e = classify_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_RX_OVERFLOW}}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->state, ControllerState::unchanged);
  EXPECT_TRUE(e->rx_overflow);
  EXPECT_EQ(describe(*e), "controller rx overflow");
}

TEST(ErrorFrame, RestartedAndCounters) {
  const auto e =
      classify_error_frame(error_frame(CAN_ERR_RESTARTED | CAN_ERR_CNT, {{6, 12}, {7, 130}}));
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->restarted);
  EXPECT_EQ(e->state, ControllerState::active);
  EXPECT_EQ(e->tx_error_count, 12);
  EXPECT_EQ(e->rx_error_count, 130);
  EXPECT_EQ(describe(*e), "restarted (tx 12, rx 130)");
}

TEST(ErrorFrame, OtherClasses) {
  const auto e =
      classify_error_frame(error_frame(CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_PROT |
                                           CAN_ERR_ACK | CAN_ERR_BUSERROR | CAN_ERR_TRX,
                                       {{4, CAN_ERR_TRX_CANH_NO_WIRE}}));
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->tx_timeout && e->lost_arbitration && e->protocol_violation && e->no_ack &&
              e->bus_error && e->transceiver_fault);
  EXPECT_EQ(e->state, ControllerState::unchanged);
  EXPECT_FALSE(classify_error_frame(error_frame(CAN_ERR_TRX))->transceiver_fault);  // unspecified
}

TEST(ErrorFrame, ShortErrorFramesReadMissingBytesAsUnspecified) {
  can_frame f = error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_TX_PASSIVE}});
  f.len = 1;  // byte 1 not carried
  EXPECT_EQ(classify_error_frame(f)->state, ControllerState::unchanged);
}

TEST(BusStateTracker, FollowsTheInterfacesControllerStateAndTheLink) {
  BusStateTracker t;
  EXPECT_EQ(t.state(), BusState::active);
  EXPECT_EQ(t.source(), BusStateSource::link_only);
  t.on_interface_state(CanState::error_warning);
  EXPECT_EQ(t.source(), BusStateSource::interface);
  EXPECT_EQ(t.state(), BusState::warning);
  t.on_interface_state(CanState::error_passive);
  EXPECT_EQ(t.state(), BusState::passive);
  t.on_interface_state(CanState::bus_off);
  EXPECT_EQ(t.state(), BusState::bus_off);
  t.on_interface_state(CanState::error_active);
  EXPECT_EQ(t.state(), BusState::active);
  // A stopped or sleeping controller is not on the bus, whatever the link says.
  t.on_interface_state(CanState::stopped);
  EXPECT_EQ(t.state(), BusState::down);
  t.on_interface_state(CanState::sleeping);
  EXPECT_EQ(t.state(), BusState::down);

  t.on_interface_state(CanState::error_passive);
  t.on_link(LinkState::down);
  EXPECT_EQ(t.state(), BusState::down);
  t.on_link(LinkState::gone);
  EXPECT_EQ(t.state(), BusState::down);
  t.on_link(LinkState::up);  // a link that comes back starts error active (then is asked)
  EXPECT_EQ(t.state(), BusState::active);
  EXPECT_EQ(t.controller(), CanState::error_active);
  EXPECT_EQ(t.source(), BusStateSource::interface);
}

TEST(BusStateTracker, WithoutAControllerStateOnlyTheLinkCounts) {
  BusStateTracker t;
  t.on_interface_state(std::nullopt);  // vcan, vxcan
  EXPECT_EQ(t.source(), BusStateSource::link_only);
  EXPECT_EQ(t.state(), BusState::active);
  t.on_link(LinkState::down);
  EXPECT_EQ(t.state(), BusState::down);
  t.on_link(LinkState::up);
  EXPECT_EQ(t.state(), BusState::active);
  EXPECT_EQ(t.source(), BusStateSource::link_only);
  EXPECT_EQ(bus_state_source_name(BusStateSource::link_only), "link only");
  EXPECT_EQ(bus_state_source_name(BusStateSource::interface), "interface");
}

}  // namespace
