// The ASTERIX read path allocates nothing per record in steady state (docs/design.md:
// the per-plot path is allocation-free). Counted with a replaced global operator
// new, armed only around the measured loop; its own executable.
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

#include "../common/counting_new.hpp"

namespace ssrbias::io {
namespace {

TEST(AsterixAllocation, SteadyStateRecordingReadAllocatesNothing) {
  // 40,000 plots of 2 radars and 100 aircraft in pcap datagrams of 20, each
  // datagram twice (A/B), with a foreign category in every datagram.
  using namespace asterix;
  std::vector<std::uint8_t> pcap;
  AppendPcapHeader(&pcap);
  std::vector<std::uint8_t> plots;
  std::string error;
  for (int i = 0; i < 40000; ++i) {
    Cat048Report r;
    r.source = DataSource{25, static_cast<std::uint8_t>(11 + i % 2)};
    r.time_of_day_s = 36000.0 + i * 0.01;
    r.descriptor = Cat048Descriptor{};
    r.descriptor->typ = 5;
    r.range_m = 20000.0 + i % 1000;
    r.azimuth_deg = (i % 3600) * 0.1;
    r.aircraft_address = 0x400000U + static_cast<std::uint32_t>(i % 100);
    r.mode_3a = Mode3A{static_cast<std::uint16_t>(i % 100), false, false, false};
    r.flight_level = 350.0;
    ASSERT_TRUE(EncodeCat048(r, &plots, &error)) << error;
    if (i % 20 == 19) {
      std::vector<std::uint8_t> dgram{240, 0, 5, 1, 2};
      ASSERT_TRUE(AppendDataBlock(48, plots, &dgram));
      AppendPcapUdp(1000.0 + i * 0.01, dgram, &pcap, 8600);
      AppendPcapUdp(1000.001 + i * 0.01, dgram, &pcap, 8601);
      plots.clear();
    }
  }
  NetworkOptions network;
  network.radars.resize(2);
  network.radars[0].id = "R1";
  network.radars[0].sac = 25;
  network.radars[0].sic = 11;
  network.radars[1].id = "R2";
  network.radars[1].sac = 25;
  network.radars[1].sic = 12;
  Reader reader(std::move(pcap), "alloc.pcap");
  AircraftRegistry registry;
  AsterixFeed feed(&reader, network, &registry);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(feed.Next(), AsterixFeed::Kind::kPlot);  // every identity seen
  g_counting = true;
  long n = 0;
  while (feed.Next() == AsterixFeed::Kind::kPlot) ++n;
  g_counting = false;
  EXPECT_EQ(n, 39000);
  EXPECT_EQ(reader.stats().duplicates, 40000U);
  EXPECT_EQ(g_allocations.load(), 0) << "allocations while reading " << n << " plots";
}

}  // namespace
}  // namespace ssrbias::io
