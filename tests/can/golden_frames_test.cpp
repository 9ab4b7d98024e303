// Golden frames (tests/data/can/golden_frames.txt, produced by canmatrix from the DBC, not by our
// encoder): decoding each frame gives the listed physical values, and encoding those values gives
// the frame, bit for bit.
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can/candump_format.hpp"
#include "can/message_catalog.hpp"
#include "can/signal_codec.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace cgw::can;

struct Golden {
  int line = 0;
  std::string frame_text;
  std::string message;
  std::map<std::string, std::optional<double>> values;
};

std::vector<Golden> load_golden() {
  std::ifstream in(cgw::test::source_dir() + "/tests/data/can/golden_frames.txt");
  EXPECT_TRUE(in) << "cannot open golden_frames.txt";
  std::vector<Golden> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Golden g;
    g.line = n;
    ss >> g.frame_text >> g.message;
    std::string kv;
    while (ss >> kv) {
      const auto eq = kv.find('=');
      const std::string value = kv.substr(eq + 1);
      g.values[kv.substr(0, eq)] =
          value == "NA" ? std::nullopt : std::optional<double>(std::stod(value));
    }
    out.push_back(g);
  }
  return out;
}

const MessageSpec* find_message(const std::string& name) {
  for (const MessageSpec& m : kMessageCatalog) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

TEST(GoldenFrames, DecodeToTheListedPhysicalValuesAndEncodeBackBitForBit) {
  const std::vector<Golden> golden = load_golden();
  ASSERT_GE(golden.size(), 20u);
  std::map<std::string, int> per_message;
  for (const Golden& g : golden) {
    SCOPED_TRACE("golden_frames.txt:" + std::to_string(g.line) + " " + g.frame_text);
    const CandumpParse p = parse_candump_line("(0.0) vcan0 " + g.frame_text);
    ASSERT_EQ(p.kind, CandumpLineKind::frame);
    const MessageSpec* m = find_message(g.message);
    ASSERT_NE(m, nullptr) << g.message;
    ++per_message[g.message];
    EXPECT_EQ(p.record.frame.can_id, can_id(m->kind, default_scheme(false)));
    ASSERT_TRUE(has_layout_of(*m, p.record.frame));

    const DecodedSignals d = decode_signals(*m, p.record.frame);
    std::vector<std::optional<double>> physical;
    std::size_t carried = 0;
    for (std::size_t i = 0; i < m->signals.size(); ++i) {
      if (d.values[i].status != SignalStatus::absent) ++carried;
    }
    ASSERT_EQ(g.values.size(), carried) << "every signal the frame carries must be listed";
    for (std::size_t i = 0; i < m->signals.size(); ++i) {
      const SignalSpec& s = m->signals[i];
      if (d.values[i].status == SignalStatus::absent) {  // another page's: the encoder skips it
        EXPECT_EQ(g.values.count(std::string(s.name)), 0u) << s.name;
        physical.push_back(std::nullopt);
        continue;
      }
      const auto it = g.values.find(std::string(s.name));
      ASSERT_NE(it, g.values.end()) << s.name;
      physical.push_back(it->second);
      if (it->second) {
        ASSERT_EQ(d.values[i].status, SignalStatus::valid) << s.name;
        EXPECT_NEAR(d.values[i].physical, *it->second, s.scale * 1e-6) << s.name;
      } else {
        EXPECT_EQ(d.values[i].status, SignalStatus::not_available) << s.name;
      }
    }
    const can_frame encoded = encode_physical(*m, default_scheme(false), physical);
    EXPECT_EQ(format_log_frame(encoded), g.frame_text);
  }
  EXPECT_EQ(per_message.size(), kMessageCatalog.size()) << "every message has golden frames";
}

}  // namespace
