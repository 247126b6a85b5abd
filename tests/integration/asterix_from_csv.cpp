// Writes a plot CSV as an ASTERIX CAT048 recording (raw data blocks, one
// per scan second per radar), and the config with each radar's SAC/SIC, so
// that `ssrbias-replay --asterix` can be compared with the CSV replay of the
// same plots (tests/integration/replay.cmake).
//   asterix_from_csv --config C.yaml --plots P.csv --out-config C2.yaml --out R.ast
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace ssrbias;
  std::string config_path, plots_path, out_config, out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--config") config_path = argv[i + 1];
    else if (k == "--plots") plots_path = argv[i + 1];
    else if (k == "--out-config") out_config = argv[i + 1];
    else if (k == "--out") out = argv[i + 1];
  }
  if (config_path.empty() || plots_path.empty() || out_config.empty() || out.empty()) {
    std::fprintf(stderr, "usage: asterix_from_csv --config C.yaml --plots P.csv --out-config C2.yaml --out R.ast\n");
    return 2;
  }
  io::ServiceConfig config = io::LoadConfig(config_path);
  auto& radars = config.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (radars[r].sac < 0) {
      radars[r].sac = 25;
      radars[r].sic = static_cast<int>(r) + 1;
    }
  }
  std::ofstream(out_config) << io::ConfigToYaml(config);
  AircraftRegistry registry;
  io::PlotCsvReader reader(io::CsvLineSource::OpenFile(plots_path), config.pipeline.network, &registry);
  std::vector<std::uint8_t> bytes, records;
  io::PlotRecord rec;
  int pending_radar = -1;
  double pending_second = -1.0;
  std::string error;
  auto flush = [&] {
    if (records.empty()) return;
    if (!io::asterix::AppendDataBlock(48, records, &bytes)) {
      std::fprintf(stderr, "data block too long\n");
      std::exit(1);
    }
    records.clear();
  };
  std::uint64_t n = 0;
  while (reader.Next(&rec)) {
    const Plot& p = rec.plot;
    const double second = std::floor(p.time_s);
    if (p.radar != pending_radar || second != pending_second) flush();
    pending_radar = p.radar;
    pending_second = second;
    io::asterix::Cat048Report r;
    r.source = io::asterix::DataSource{static_cast<std::uint8_t>(radars[p.radar].sac),
                                       static_cast<std::uint8_t>(radars[p.radar].sic)};
    r.time_of_day_s = std::fmod(p.time_s, 86400.0);
    io::asterix::Cat048Descriptor d;
    d.typ = 5;  // Mode S roll-call
    r.descriptor = d;
    r.range_m = p.range_m;
    r.azimuth_deg = p.azimuth_rad * kRadToDeg;
    const std::string_view ms = rec.text[static_cast<int>(io::PlotColumn::kModeS)];
    if (!ms.empty()) r.aircraft_address = static_cast<std::uint32_t>(std::stoul(std::string(ms), nullptr, 16));
    if (std::isfinite(p.flight_level)) r.flight_level = p.flight_level;
    if (!io::asterix::EncodeCat048(r, &records, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    ++n;
  }
  flush();
  std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                            static_cast<std::streamsize>(bytes.size()));
  std::printf("%llu plots written as CAT048 (%zu bytes)\n", static_cast<unsigned long long>(n), bytes.size());
  return 0;
}
