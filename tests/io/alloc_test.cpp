// The per-plot read path allocates nothing in steady state (docs/design.md: the
// per-plot path is allocation-free). Counted with a replaced global operator
// new, armed only around the measured loop. Its own executable: the
// replacement must not reach the other tests.
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/io/csv_writer.hpp"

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

TEST(Allocation, SteadyStatePlotReadingAndWritingAllocateNothing) {
  const auto dir = std::filesystem::temp_directory_path() / ("ssrbias_alloc_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plots.csv").string();
  {
    std::ofstream out(path);
    out << "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level\n";
    for (int i = 0; i < 400000; ++i) {  // ~20 MB: many chunk refills
      out << i * 0.01 << ",R" << 1 + i % 2 << "," << 10000 + i % 1000 << "," << (i % 3600) * 0.1 << ",T" << i % 50
          << ",4CA2F1,7421,350\n";
    }
  }
  NetworkOptions network;
  network.radars.resize(2);
  network.radars[0].id = "R1";
  network.radars[1].id = "R2";
  AircraftRegistry registry;
  PlotCsvReader reader(CsvLineSource::OpenFile(path), network, &registry);
  std::array<bool, kPlotColumnCount> present{};
  present.fill(true);
  CorrectedCsvWriter writer((dir / "corrected.csv").string(), present);
  PlotRecord r;
  CorrectedPlot c;
  for (int i = 0; i < 1000; ++i) {  // warm up: every identity interned, buffers grown
    ASSERT_TRUE(reader.Next(&r));
    writer.Write(r.text, c);
  }
  g_counting = true;
  long plots = 0;
  while (reader.Next(&r)) {
    writer.Write(r.text, c);
    ++plots;
  }
  g_counting = false;
  writer.Close();
  EXPECT_EQ(plots, 399000);
  EXPECT_EQ(g_allocations.load(), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ssrbias::io
