// libFuzzer harness of the ASTERIX decoder (README "ASTERIX"; the commands
// of every harness are in tests/fuzz/CMakeLists.txt and README "Reliability").
//
// Every input goes (1) through the block decoder as one frame and (2) through
// the Reader (framing detection, pcap/pcapng/final parsing, duplicates,
// unwrapping). Beyond "no crash, no leak, no UB" (ASan/UBSan) it checks
// properties: a record's span lies inside the input, and every decoded CAT048
// record re-encodes (unless its time of day is beyond 24 h, which the encoder
// refuses) and decodes back to the same fields.
#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace ssrbias::io::asterix;

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

void RoundTrip048(const Cat048Report& r) {
  std::vector<std::uint8_t> rec;
  std::string error;
  if (!EncodeCat048(r, &rec, &error)) {
    Check(r.time_of_day_s && *r.time_of_day_s >= kSecondsPerDay);
    return;
  }
  if (rec.size() == 1 && rec[0] == 0) return;  // nothing to encode
  std::vector<std::uint8_t> block;
  Check(AppendDataBlock(48, rec, &block));
  BlockDecoder decoder("roundtrip");
  decoder.Reset(block, 0);
  Record back;
  Check(decoder.Next(&back));
  const Cat048Report& b = back.cat048;
  Check(b.source == r.source);
  Check(b.time_of_day_s == r.time_of_day_s);
  Check(b.range_m == r.range_m && b.azimuth_deg == r.azimuth_deg);
  Check(b.mode_3a == r.mode_3a);
  Check(b.flight_level == r.flight_level);
  Check(b.aircraft_address == r.aircraft_address);
  Check(b.track_number == r.track_number);
  Check(b.ground_speed_mps == r.ground_speed_mps && b.heading_deg == r.heading_deg);
  Check(b.descriptor.has_value() == r.descriptor.has_value());
  if (r.descriptor) Check(*b.descriptor == *r.descriptor);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  {
    BlockDecoder decoder("fuzz");
    decoder.SetIssueCallback([](const Issue& i) { Check(!i.message.empty()); });
    decoder.Reset(input, 0);
    Record r;
    std::size_t records = 0;
    while (decoder.Next(&r)) {
      Check(r.bytes.data() >= data && r.bytes.data() + r.bytes.size() <= data + size);
      Check(++records <= size);
      if (r.category == Category::kCat048) RoundTrip048(r.cat048);
    }
  }
  {
    ReaderOptions options;
    options.require_known_framing = false;
    options.duplicate_capacity = 64;  // the table's size is not what is tested; speed is
    Reader reader(std::vector<std::uint8_t>(data, data + size), "fuzz", options);
    Record r;
    std::size_t records = 0;
    while (reader.Next(&r)) Check(++records <= size);
    Check(reader.bytes_consumed() <= size);
  }
  return 0;
}
