// How compass-sim answers the host, per protocol (docs/serial-input.md):
//   hmr3300  *H / *M select the output mode and *Q asks for one line, only while stopped (the
//            datasheet: most commands need the stop condition; *Q only in stop mode) - sent while
//            streaming they are ignored; *S toggles streaming; anything else gets "#I". *H/*M
//            count as NVM writes, like the real device.
//   hmr3000  '#' commands with a valid checksum get the ack "#!0000*21"; #FA0.3=0 / #FA0.3=1 stop
//            and start the output (third-party semantics); the queries $TNHCQ,HDG / HDT / XDR
//            and $PTNT,HPR / CCD answer one sentence.
//   os5000, nmea  input is ignored.
// Pure: commands in, replies and sentences to emit out.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gateway/serial/protocol.hpp"
#include "tools/compass-sim/sentence_format.hpp"

namespace cgw::sim {

enum class HmrMode : std::uint8_t { heading, magnetometer };

struct CommandResult {
  std::vector<std::string> replies;  // lines to send now, verbatim
  std::vector<Sentence> answer;      // sentences to send now (queries)
  std::string note;                  // what happened, for the simulator's log
};

class DeviceEmulator {
 public:
  // `sentences`: what hmr3000/nmea stream each tick (ignored for hmr3300/os5000).
  DeviceEmulator(serial::Protocol protocol, HmrMode initial_mode, std::vector<Sentence> sentences);

  CommandResult handle_command(std::string_view line);
  std::vector<Sentence> streaming_sentences() const;

  HmrMode mode() const noexcept { return mode_; }
  bool streaming() const noexcept { return streaming_; }
  unsigned nvm_writes() const noexcept { return nvm_writes_; }

 private:
  CommandResult hmr3300(std::string_view cmd);
  CommandResult hmr3000(std::string_view cmd);
  Sentence hmr_sentence() const noexcept {
    return mode_ == HmrMode::heading ? Sentence::hmr_heading : Sentence::hmr_field;
  }

  serial::Protocol protocol_;
  HmrMode mode_;
  std::vector<Sentence> sentences_;
  bool streaming_ = true;
  unsigned nvm_writes_ = 0;
};

// The sentences each protocol streams by default.
std::vector<Sentence> default_sentences(serial::Protocol protocol);

}  // namespace cgw::sim
