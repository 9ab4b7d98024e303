#include "gateway/pipeline/reader_settings.hpp"

namespace cgw::gateway {

serial::ReaderConfig reader_config(const GatewayConfig& c) {
  serial::ReaderConfig r;
  r.device_path = c.serial.device;
  r.baud_rate = static_cast<unsigned>(c.serial.baud);
  r.parser.protocol = c.serial.protocol;
  r.parser.hmr3300.tilt_order = c.serial.pitch_roll_order;
  if (c.serial.magnetometer_scale_uT) {
    r.parser.hmr3300.field_uT_per_count = *c.serial.magnetometer_scale_uT;
    r.parser.nmea.xdr_field_uT_per_unit = *c.serial.magnetometer_scale_uT;
    r.parser.nmea.ccd_field_uT_per_unit = *c.serial.magnetometer_scale_uT;
    r.parser.os5000.field_uT_per_unit = *c.serial.magnetometer_scale_uT;
  }
  r.parser.nmea.require_checksum = !c.serial.accept_missing_checksum;
  r.parser.os5000.require_checksum = !c.serial.accept_missing_checksum;
  r.parser.nmea.accept_hmr3000_replies = c.serial.protocol == serial::Protocol::hmr3000;
  r.timing.no_data_timeout = c.serial.no_data_timeout;
  r.heading_source = c.serial.heading_source;
  r.init_sequence = c.serial.init_commands;
  return r;
}

}  // namespace cgw::gateway
