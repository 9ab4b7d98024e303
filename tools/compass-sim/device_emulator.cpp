#include "tools/compass-sim/device_emulator.hpp"

#include "gateway/serial/nmea_checksum.hpp"
#include "gateway/serial/text_fields.hpp"

namespace cgw::sim {

std::vector<Sentence> default_sentences(serial::Protocol protocol) {
  switch (protocol) {
    case serial::Protocol::hmr3300:
      return {Sentence::hmr_heading};
    case serial::Protocol::hmr3000:
      return {Sentence::hpr, Sentence::hdg, Sentence::xdr, Sentence::ccd};
    case serial::Protocol::os5000:
      return {Sentence::os5000};
    case serial::Protocol::nmea:
      return {Sentence::hdg, Sentence::hdm, Sentence::hdt, Sentence::xdr};
  }
  return {};
}

DeviceEmulator::DeviceEmulator(serial::Protocol protocol, HmrMode initial_mode,
                               std::vector<Sentence> sentences)
    : protocol_(protocol), mode_(initial_mode), sentences_(std::move(sentences)) {}

std::vector<Sentence> DeviceEmulator::streaming_sentences() const {
  if (!streaming_) return {};
  switch (protocol_) {
    case serial::Protocol::hmr3300:
      return {hmr_sentence()};
    case serial::Protocol::os5000:
      return {Sentence::os5000};
    case serial::Protocol::hmr3000:
    case serial::Protocol::nmea:
      return sentences_;
  }
  return {};
}

CommandResult DeviceEmulator::handle_command(std::string_view line) {
  const std::string_view cmd = serial::trim_spaces(line);
  if (cmd.empty()) return {};
  switch (protocol_) {
    case serial::Protocol::hmr3300:
      return hmr3300(cmd);
    case serial::Protocol::hmr3000:
      return hmr3000(cmd);
    case serial::Protocol::os5000:
    case serial::Protocol::nmea:
      break;
  }
  return {{}, {}, "ignored input '" + std::string(cmd) + "'"};
}

CommandResult DeviceEmulator::hmr3300(std::string_view cmd) {
  const std::string c(cmd);
  if (c == "*S") {
    streaming_ = !streaming_;
    return {{}, {}, streaming_ ? "*S: streaming started" : "*S: streaming stopped"};
  }
  if (c == "*H" || c == "*M" || c == "*Q") {
    if (streaming_) return {{}, {}, c + " ignored: the device must be stopped (*S) first"};
    if (c == "*Q") return {{}, {hmr_sentence()}, "*Q: one line"};
    mode_ = c == "*H" ? HmrMode::heading : HmrMode::magnetometer;
    ++nvm_writes_;
    return {{},
            {},
            c + ": mode " + (c == "*H" ? "heading" : "magnetometer") + " (NVM write #" +
                std::to_string(nvm_writes_) + ")"};
  }
  return {{"#I"}, {}, "invalid command '" + c + "' -> #I"};
}

CommandResult DeviceEmulator::hmr3000(std::string_view cmd) {
  const serial::UnframedSentence u = serial::unframe_sentence(cmd);
  const std::string c(cmd);
  if (u.status != serial::ChecksumStatus::valid) {
    return {{}, {}, "ignored (no valid checksum) '" + c + "'"};
  }
  if (cmd.front() == '#') {
    if (u.payload == "FA0.3=0") streaming_ = false;
    if (u.payload == "FA0.3=1") streaming_ = true;
    return {{"#!0000*21"}, {}, "ack '" + c + "'" + (streaming_ ? "" : " (output stopped)")};
  }
  struct Query {
    std::string_view payload;
    Sentence sentence;
  };
  constexpr Query queries[] = {{"TNHCQ,HDG", Sentence::hdg},
                               {"TNHCQ,HDT", Sentence::hdt},
                               {"TNHCQ,XDR", Sentence::xdr},
                               {"PTNT,HPR", Sentence::hpr},
                               {"PTNT,CCD", Sentence::ccd}};
  for (const Query& q : queries) {
    if (u.payload == q.payload) return {{}, {q.sentence}, "query '" + c + "'"};
  }
  return {{}, {}, "ignored '" + c + "'"};
}

}  // namespace cgw::sim
