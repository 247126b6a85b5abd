// libFuzzer harness of the ASTERIX decoder (README "ASTERIX"; the commands
// of every harness are in tests/fuzz/CMakeLists.txt and README "Reliability").
//
// Every input goes (1) through the block decoder as one frame and (2) through
// the Reader (framing detection, pcap/pcapng/final parsing, duplicates,
// unwrapping). Beyond "no crash, no leak, no UB" (ASan/UBSan) it checks
// properties: a record's span lies inside the input, and every decoded CAT048
// record re-encodes (unless its time of day is beyond 24 h, which the encoder
// refuses) and decodes back to the same fields; so does every CAT021 record,
// which also becomes an ADS-B report or a counted reason (Cat021ToAdsb), and
// every CAT001 plot (RoundTrip001);
// (3) checks the raw framing's run search and the pass-through (PassThrough).
#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include <cmath>
#include <limits>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace ssrbias::io::asterix;

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

/// One encoded record of `cat` decoded back (it must decode).
Record DecodeBack(int cat, const std::vector<std::uint8_t>& rec) {
  std::vector<std::uint8_t> block;
  Check(AppendDataBlock(cat, rec, &block));
  BlockDecoder decoder("roundtrip");
  decoder.Reset(block, 0);
  Record back;
  Check(decoder.Next(&back));
  back.bytes = {};  // the block is gone
  return back;
}

void RoundTrip048(const Cat048Report& r) {
  std::vector<std::uint8_t> rec;
  std::string error;
  if (!EncodeCat048(r, &rec, &error)) {
    Check(r.time_of_day_s && *r.time_of_day_s >= kSecondsPerDay);
    return;
  }
  if (rec.size() == 1 && rec[0] == 0) return;  // nothing to encode
  const Record back = DecodeBack(48, rec);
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

// CAT001: a plot re-encodes to the same fields (a track is not encoded) and
// its I001/141 expands to a time of day in the period nearest any reference.
void RoundTrip001(const Cat001Report& r) {
  if (r.is_track()) return;
  std::vector<std::uint8_t> rec;
  std::string error;
  Check(EncodeCat001(r, &rec, &error));  // every decoded plot field fits its item
  if (rec.size() == 1 && rec[0] == 0) return;
  const Record back = DecodeBack(1, rec);
  const Cat001Report& b = back.cat001;
  Check(b.source == r.source && b.descriptor == r.descriptor);
  Check(b.range_m == r.range_m && b.azimuth_deg == r.azimuth_deg);
  Check(b.mode_3a == r.mode_3a && b.flight_level == r.flight_level);
  Check(b.truncated_time_s == r.truncated_time_s);
  if (r.truncated_time_s) {
    const double reference = r.range_m ? *r.range_m : 0.0;  // any reference, from the record itself
    const double t = ExpandTruncatedTime(*r.truncated_time_s, reference);
    Check(t >= 0.0 && t < kSecondsPerDay);
  }
}

// CAT021: re-encodes (unless a time of day is beyond 24 h or the position is
// outside WGS-84's range, which the encoder refuses) to the same fields, and
// becomes an ADS-B report or a counted reason, never anything else.
void RoundTrip021(const Record& rec) {
  const Cat021Report& r = rec.cat021;
  std::vector<std::uint8_t> bytes;
  std::string error;
  if (!EncodeCat021(r, &bytes, &error)) {
    const auto beyond = [](const std::optional<double>& t) { return t && *t >= kSecondsPerDay; };
    Check(beyond(r.time_of_applicability_position_s) || beyond(r.time_of_reception_position_s) ||
          (r.lat_deg && !(std::abs(*r.lat_deg) <= 90.0)) || (r.lon_deg && !(*r.lon_deg >= -180.0 && *r.lon_deg < 180.0)));
  } else if (!(bytes.size() == 1 && bytes[0] == 0)) {
    std::vector<std::uint8_t> block;
    Check(AppendDataBlock(21, bytes, &block));
    BlockDecoder decoder("roundtrip");
    decoder.Reset(block, 0);
    Record back;
    Check(decoder.Next(&back));
    const Cat021Report& b = back.cat021;
    Check(b.source == r.source && b.descriptor == r.descriptor && b.mops == r.mops);
    Check(b.time_of_applicability_position_s == r.time_of_applicability_position_s);
    Check(b.time_of_reception_position_s == r.time_of_reception_position_s);
    Check(b.lat_deg == r.lat_deg && b.lon_deg == r.lon_deg && b.target_address == r.target_address);
    Check(b.mode_3a == r.mode_3a && b.flight_level == r.flight_level && b.track_angle_deg == r.track_angle_deg);
    Check(b.quality.has_value() == r.quality.has_value());
    if (r.quality) Check(b.quality->nacp == r.quality->nacp && b.quality->nucp_nic == r.quality->nucp_nic);
  }
  ssrbias::io::AdsbRecord out;
  ssrbias::io::AsterixSkip why = ssrbias::io::AsterixSkip::kCount;
  Record timed = rec;
  timed.time_s = r.position_time_s() ? *r.position_time_s() : std::numeric_limits<double>::quiet_NaN();
  const ssrbias::io::GeodeticToPlane plane = [](double lat, double lon, ssrbias::Vec2* p) {
    *p = ssrbias::Vec2(lon, lat);
    return true;
  };
  if (ssrbias::io::Cat021ToAdsb(timed, plane, &out, &why)) {
    Check(out.report.address <= 0xFFFFFFU && out.report.nacp >= -1 && out.report.nacp <= 11);
    Check(out.report.nic >= -1 && out.report.nic <= 11 && out.report.p.allFinite());
    Check(std::abs(out.lat_deg) <= 90.0 && std::isfinite(out.report.time_s));
  } else {
    Check(why != ssrbias::io::AsterixSkip::kCount);
  }
}

// Framing and pass-through: where FirstBlockRun says a run starts, one does;
// in pass-block mode every whole block is one well-formed data block of the
// input (CAT, LEN = its size) other than CAT048, and goes out of the
// in-line output byte-identical.
void PassThrough(std::span<const std::uint8_t> input) {
  const std::size_t start = FirstBlockRun(input);
  Check(start <= input.size());
  if (start < input.size()) Check(BlockRunAt(input, start));
  ReaderOptions options;
  options.require_known_framing = false;
  options.duplicate_window_s = 0.0;
  options.pass_blocks = true;
  Reader reader(std::vector<std::uint8_t>(input.begin(), input.end()), "fuzz", options);
  std::vector<std::uint8_t> in, out;
  OutputStream stream({}, DataSource{}, [&out](std::span<const std::uint8_t> b) { out.insert(out.end(), b.begin(), b.end()); });
  Record r;
  std::size_t n = 0;
  while (reader.Next(&r)) {
    Check(++n <= input.size());
    if (!r.whole_block) continue;
    Check(r.bytes.size() >= 3 && r.bytes[0] == static_cast<std::uint8_t>(r.category) && r.bytes[0] != 48);
    Check(((std::size_t{r.bytes[1]} << 8) | r.bytes[2]) == r.bytes.size());
    in.insert(in.end(), r.bytes.begin(), r.bytes.end());
    stream.PassBlock(r.bytes);
  }
  Check(in == out && stream.stats().passed == reader.stats().blocks_passed);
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
      if (r.category == Category::kCat021) RoundTrip021(r);
      if (r.category == Category::kCat001) RoundTrip001(r.cat001);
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
  PassThrough(input);
  return 0;
}
