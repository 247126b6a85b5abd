// ASTERIX decoding throughput (README "ASTERIX"): CAT048 and CAT001 records
// through the block decoder, and whole recordings (pcap framing, A/B duplicate filter,
// midnight unwrapping) through the Reader.
//   build/tests/bench/asterix_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <vector>

namespace {

using namespace ssrbias::io::asterix;
using Bytes = std::vector<std::uint8_t>;

constexpr int kRecordsPerBlock = 25;  // a datagram of one scan sector

/// A Mode S plot as a radar sends it: the fields ssrbias decodes.
Cat048Report Plot(std::mt19937* rng, int i) {
  Cat048Report r;
  r.source = DataSource{25, 11};
  r.time_of_day_s = std::fmod(36000.0 + i * 0.004, 86400.0);
  r.descriptor = Cat048Descriptor{};
  r.descriptor->typ = 5;
  r.range_m = 5000.0 + (*rng)() % 400000;
  r.azimuth_deg = ((*rng)() % 36000) / 100.0;
  r.mode_3a = Mode3A{static_cast<std::uint16_t>((*rng)() % 4096), false, false, false};
  r.flight_level = static_cast<double>((*rng)() % 1600) / 4.0;
  r.aircraft_address = (*rng)() % (1U << 24);
  r.track_number = static_cast<std::uint16_t>((*rng)() % 4096);
  r.ground_speed_mps = 100.0 + (*rng)() % 200;
  r.heading_deg = ((*rng)() % 3600) / 10.0;
  return r;
}

/// The same plots with the items a real Mode S plot also carries and the
/// decoder must step over: I048/130 (compound, 3 subfields), /240, /250 (two
/// BDS registers), /170 (extended), /230.
void Put(Bytes* out, std::initializer_list<std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) out->push_back(b);
}

Bytes RichRecord(const Bytes& plain) {
  // FSPEC: 010 140 020 040 070 090 130 | 220 240 250 161 200 170 | 230.
  Bytes r{0xFF, 0x80 | 0x40 | 0x20 | 0x10 | 0x04 | 0x02 | 0x01, 0x02};
  std::size_t p = 2;  // the plain record's FSPEC is two octets (0xFD 0x95)
  auto copy = [&](std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) r.push_back(plain[p + k]);
    p += n;
  };
  copy(2 + 3 + 1 + 4 + 2 + 2);                  // 010 140 020 040 070 090
  Put(&r, {0xE0, 0x22, 0x05, 0xBE});  // 130: SRL, SRR, SAM
  copy(3);                                      // 220
  Put(&r, {0x0C, 0x34, 0x71, 0xC7, 0x2C, 0x30});  // 240
  Put(&r, {0x02, 1, 2, 3, 4, 5, 6, 7, 0x40, 8, 9, 10, 11, 12, 13, 14, 0x50});  // 250
  copy(2);                                      // 161
  copy(4);                                      // 200
  Put(&r, {0x40});                    // 170
  Put(&r, {0x20, 0x40});              // 230
  return r;
}

Bytes Blocks(int records, bool rich) {
  std::mt19937 rng(7);
  Bytes out;
  Bytes block;
  for (int i = 0; i < records; ++i) {
    Bytes rec;
    std::string error;
    if (!EncodeCat048(Plot(&rng, i), &rec, &error)) std::abort();
    if (rich) rec = RichRecord(rec);
    block.insert(block.end(), rec.begin(), rec.end());
    if ((i + 1) % kRecordsPerBlock == 0 || i + 1 == records) {
      if (!AppendDataBlock(48, block, &out)) std::abort();
      block.clear();
    }
  }
  return out;
}

/// The same plots as CAT001 plots: I001/010, 020, 040, 070, 090, 130 (two
/// octets, stepped over), 141.
Bytes Blocks001(int records) {
  std::mt19937 rng(7);
  Bytes out;
  Bytes block;
  for (int i = 0; i < records; ++i) {
    const Cat048Report p = Plot(&rng, i);
    Cat001Report r;
    r.source = p.source;
    r.descriptor = Cat001Descriptor{};
    r.descriptor->ssrpsr = 2;
    r.range_m = p.range_m;
    r.azimuth_deg = p.azimuth_deg;
    r.mode_3a = p.mode_3a;
    r.flight_level = p.flight_level;
    r.truncated_time_s = std::fmod(*p.time_of_day_s, 512.0);
    Bytes rec;
    std::string error;
    if (!EncodeCat001(r, &rec, &error)) std::abort();
    rec[0] |= 0x04;  // FRN 6, I001/130, before I001/141's two octets at the end
    rec.insert(rec.end() - 2, {0x03, 0x40});
    block.insert(block.end(), rec.begin(), rec.end());
    if ((i + 1) % kRecordsPerBlock == 0 || i + 1 == records) {
      if (!AppendDataBlock(1, block, &out)) std::abort();
      block.clear();
    }
  }
  return out;
}

double Range(const Record& r) { return r.category == Category::kCat001 ? *r.cat001.range_m : *r.cat048.range_m; }

void DecodeAll(benchmark::State& state, const Bytes& data, int records) {
  BlockDecoder decoder("bench");
  Record r;
  std::int64_t decoded = 0;
  double sum = 0.0;
  for (auto _ : state) {
    decoder.Reset(data, 0);
    while (decoder.Next(&r)) {
      sum += Range(r);
      ++decoded;
    }
    benchmark::DoNotOptimize(sum);
  }
  if (decoder.stats().total_errors() != 0 || decoded != static_cast<std::int64_t>(state.iterations()) * records) {
    state.SkipWithError("decode errors");
  }
  state.SetItemsProcessed(decoded);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(data.size()));
  state.counters["bytes_per_record"] = static_cast<double>(data.size()) / records;
}

void BM_DecodeCat048(benchmark::State& state) {
  const int records = 100000;
  const Bytes data = Blocks(records, false);
  DecodeAll(state, data, records);
}
BENCHMARK(BM_DecodeCat048)->Unit(benchmark::kMillisecond);

void BM_DecodeCat048ModeSItems(benchmark::State& state) {
  const int records = 100000;
  const Bytes data = Blocks(records, true);
  DecodeAll(state, data, records);
}
BENCHMARK(BM_DecodeCat048ModeSItems)->Unit(benchmark::kMillisecond);

void BM_DecodeCat001(benchmark::State& state) {
  const int records = 100000;
  const Bytes data = Blocks001(records);
  DecodeAll(state, data, records);
}
BENCHMARK(BM_DecodeCat001)->Unit(benchmark::kMillisecond);

/// Whole recording: pcap framing, duplicate filter (every datagram twice,
/// A and B), time unwrapping.
void BM_ReadPcapWithABDuplicates(benchmark::State& state) {
  const int records = 100000;
  const Bytes blocks = Blocks(records, false);
  Bytes pcap;
  AppendPcapHeader(&pcap);
  std::size_t pos = 0;
  double t = 1.7e9;
  while (pos < blocks.size()) {
    const std::size_t len = (std::size_t{blocks[pos + 1]} << 8) | blocks[pos + 2];
    const std::span<const std::uint8_t> dgram(blocks.data() + pos, len);
    AppendPcapUdp(t, dgram, &pcap, 8600);
    AppendPcapUdp(t + 0.001, dgram, &pcap, 8601);
    t += 0.1;
    pos += len;
  }
  std::int64_t delivered = 0;
  for (auto _ : state) {
    Reader reader(Bytes(pcap), "bench");
    Record r;
    while (reader.Next(&r)) ++delivered;
    if (reader.stats().duplicates != static_cast<std::uint64_t>(records)) state.SkipWithError("duplicates");
  }
  state.SetItemsProcessed(delivered);  // records delivered (each read twice)
}
BENCHMARK(BM_ReadPcapWithABDuplicates)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
