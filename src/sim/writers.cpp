// Writers of a simulated run: buffered, std::to_chars for every number.
#include "ssrbias/sim/writers.hpp"

#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/sim/adsb_sim.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace ssrbias::sim {
namespace {

// Shortest fixed-notation text that reads back to the same double ("-100000",
// not "-1e+05"); values this program writes are far from the fixed format's
// awkward extremes.
char* ToChars(char* first, char* last, double v) {
  const auto r = std::to_chars(first, last, v, std::chars_format::fixed);
  return r.ec == std::errc() ? r.ptr : std::to_chars(first, last, v).ptr;
}
std::string Shortest(double v) {
  char buf[400];
  return std::string(buf, ToChars(buf, buf + sizeof buf, v));
}
// 15 significant digits: for unit-converted values (0.04° → rad → deg gives
// 0.04000000000000001), which are exact only to that many digits anyway.
std::string Digits15(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 15);
  return std::string(buf, r.ptr);
}

double AzimuthDeg(double rad) {
  double d = rad * kRadToDeg;
  if (d >= 360.0) d -= 360.0;
  if (d < 0.0) d += 360.0;
  return d >= 360.0 ? 0.0 : d;
}

// Minimal buffered file writer (1 MiB chunks).
class Out {
 public:
  /// general: numbers in the shortest round-trip form std::to_chars picks
  /// ("1e+05"), else in fixed notation ("100000").
  explicit Out(const std::string& path, bool general = false)
      : path_(path), f_(std::fopen(path.c_str(), "wb")), general_(general) {
    if (f_ == nullptr) throw std::runtime_error(path + ": cannot open for writing");
    buf_ = std::make_unique<char[]>(kSize);
  }
  ~Out() {
    if (f_ != nullptr) std::fclose(f_);
  }
  Out(const Out&) = delete;
  Out& operator=(const Out&) = delete;

  void Put(std::string_view s) {
    if (n_ + s.size() > kSize) Flush();
    if (s.size() > kSize) {
      Write(s.data(), s.size());
      return;
    }
    std::copy(s.begin(), s.end(), buf_.get() + n_);
    n_ += s.size();
  }
  void Put(char c) {
    if (n_ + 1 > kSize) Flush();
    buf_[n_++] = c;
  }
  void Num(double v) {
    if (n_ + 400 > kSize) Flush();  // fixed notation of any double fits in 400
    char* end = general_ ? std::to_chars(buf_.get() + n_, buf_.get() + kSize, v).ptr
                         : ToChars(buf_.get() + n_, buf_.get() + kSize, v);
    n_ = static_cast<std::size_t>(end - buf_.get());
  }
  void Int(long long v) {
    if (n_ + 24 > kSize) Flush();
    n_ = static_cast<std::size_t>(std::to_chars(buf_.get() + n_, buf_.get() + kSize, v).ptr - buf_.get());
  }
  void Close() {
    Flush();
    if (std::fclose(f_) != 0) {
      f_ = nullptr;
      throw std::runtime_error(path_ + ": write failed");
    }
    f_ = nullptr;
  }

 private:
  static constexpr std::size_t kSize = 1 << 20;
  void Flush() {
    Write(buf_.get(), n_);
    n_ = 0;
  }
  void Write(const char* p, std::size_t n) {
    if (n != 0 && std::fwrite(p, 1, n, f_) != n) throw std::runtime_error(path_ + ": write failed");
  }
  std::string path_;
  std::FILE* f_;
  bool general_ = false;
  std::unique_ptr<char[]> buf_;
  std::size_t n_ = 0;
};

std::string JsonString(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

}  // namespace

std::string ServiceConfigYaml(const Scenario& sc, const io::ServiceConfig* base,
                              const std::string& header_comment) {
  io::ServiceConfig c = base != nullptr ? *base : io::ServiceConfig{};
  c.system.projection = io::Projection::kFlat;  // the paper's 2-D model, as simulated
  c.pipeline.network.radars.clear();
  for (const SimRadar& r : sc.radars) c.pipeline.network.radars.push_back(r.site);
  c.pipeline.estimation = sc.estimation;
  c.pipeline.transponder = sc.transponder;
  std::string text;
  if (!header_comment.empty()) text = "# " + header_comment + "\n";
  return text + io::ConfigToYaml(c);
}

namespace {
// A plot's identity columns are its aircraft's unless an identity fault
// changed them (Simulate fills Plot::mode_s / mode_3a; a plot built without
// them, identity_kind kNone, has its aircraft's).
struct OwnColumns {
  std::vector<std::uint32_t> mode_s;
  std::vector<std::uint16_t> mode_3a;
  explicit OwnColumns(const SimOutput& out) {
    for (const SimAircraft& a : out.aircraft) {
      mode_s.push_back(ParseModeS(a.spec.mode_s));
      mode_3a.push_back(a.spec.mode_3a.size() == 4 ? static_cast<std::uint16_t>(std::stoul(a.spec.mode_3a, nullptr, 8))
                                                   : kNoMode3A);
    }
  }
  bool operator()(const Plot& p) const {
    if (p.identity_kind == IdentityKind::kNone) return true;
    const auto a = static_cast<std::size_t>(p.aircraft);
    return p.mode_s == mode_s[a] && p.mode_3a == mode_3a[a];
  }
};

// ",track,mode_s,mode_3a," of a plot whose address or code is not its
// identity's aircraft's: the track number (if its identity is one) and the
// plot's own address and code.
std::string FaultColumns(const SimOutput& out, const Plot& p) {
  const AircraftSpec& a = out.aircraft[static_cast<std::size_t>(p.aircraft)].spec;
  char ms[12] = "", m3[12] = "";
  if (p.mode_s != 0) std::snprintf(ms, sizeof ms, "%06X", static_cast<unsigned>(p.mode_s));
  if (p.mode_3a != kNoMode3A) std::snprintf(m3, sizeof m3, "%04o", static_cast<unsigned>(p.mode_3a));
  return "," + (p.identity_kind == IdentityKind::kTrack ? a.track_id : std::string()) + "," + ms + "," + m3 + ",";
}
}  // namespace

void WritePlotsCsv(const SimOutput& out, const std::string& path, std::size_t max_plots, const PlotsCsvStyle& style) {
  Out f(path, style.general_numbers);
  f.Put("time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level\n");
  const auto& radars = out.options.network.radars;
  // Per-aircraft ",track,mode_s,mode_3a," is the same on every plot.
  std::vector<std::string> columns;
  columns.reserve(out.aircraft.size());
  for (const SimAircraft& a : out.aircraft)
    columns.push_back("," + a.spec.track_id + "," + a.spec.mode_s + "," + a.spec.mode_3a + ",");
  const OwnColumns own(out);
  const std::size_t n = std::min(max_plots, out.plots.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Plot& p = out.plots[i];
    f.Num(p.time_s);
    f.Put(',');
    f.Put(radars[p.radar].id);
    f.Put(',');
    f.Num(p.range_m);
    f.Put(',');
    f.Num(AzimuthDeg(p.azimuth_rad));
    f.Put(own(p) ? columns[p.aircraft] : FaultColumns(out, p));
    const double fl = style.plot_mode_c ? p.flight_level : out.aircraft[p.aircraft].spec.flight_level;
    if (!std::isnan(fl)) f.Num(fl);
    f.Put('\n');
  }
  f.Close();
}

void WritePlotsCsv(const SimOutput& out, const std::string& path, std::size_t max_plots) {
  WritePlotsCsv(out, path, max_plots, PlotsCsvStyle{});
}

void WriteTracksCsv(const SimOutput& out, const std::string& path) {
  Out f(path);
  f.Put("time_s,track_id,mode_s,mode_3a,vx_mps,vy_mps,x_m,y_m\n");
  std::vector<std::string> ids;
  ids.reserve(out.aircraft.size());
  for (const SimAircraft& a : out.aircraft)
    ids.push_back("," + a.spec.track_id + "," + a.spec.mode_s + "," + a.spec.mode_3a + ",");
  for (std::size_t i = 0; i < out.tracks.size(); ++i) {
    const TrackState& t = out.tracks[i];
    f.Num(t.time_s);
    f.Put(ids[t.aircraft]);
    f.Num(t.vx_mps);
    f.Put(',');
    f.Num(t.vy_mps);
    f.Put(',');
    f.Num(out.track_positions[i].x());
    f.Put(',');
    f.Num(out.track_positions[i].y());
    f.Put('\n');
  }
  f.Close();
}

namespace {

namespace ax = io::asterix;

double TimeOfDay(double t) { return t - ax::kSecondsPerDay * std::floor(t / ax::kSecondsPerDay); }

// A decimal, hex or octal identity column as a number (false: empty or not one).
bool ParseColumn(const std::string& s, int base, std::uint32_t* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  const unsigned long x = std::strtoul(s.c_str(), &end, base);
  if (*end != '\0' || x > 0xFFFFFFUL) return false;
  *v = static_cast<std::uint32_t>(x);
  return true;
}

// The records of a recording in data blocks (one per category, radar and
// second, at most 1400 bytes), framed by the file name: ".pcap", ".pcapng"
// or raw blocks.
class BlockWriter {
 public:
  explicit BlockWriter(const std::string& path) : path_(path) {
    auto ends = [&path](std::string_view suffix) {
      return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (ends(".pcap")) framing_ = Framing::kPcap;
    if (ends(".pcapng")) framing_ = Framing::kPcapng;
    if (framing_ == Framing::kPcap) ax::AppendPcapHeader(&file_);
    if (framing_ == Framing::kPcapng) ax::AppendPcapngHeader(&file_);
  }
  // One record of category `cat` from `radar` (-1 tracks, -3 ADS-B) at time t.
  void Add(int cat, int radar, double t, const std::vector<std::uint8_t>& rec) {
    const double s = std::floor(t);
    if (cat != cat_ || radar != radar_ || s != second_ || records_.size() + rec.size() + 3 > 1400) {
      Flush();
      cat_ = cat;
      radar_ = radar;
      second_ = s;
      block_time_ = t;
    }
    records_.insert(records_.end(), rec.begin(), rec.end());
  }
  void Close() {
    Flush();
    Out f(path_);
    f.Put(std::string_view(reinterpret_cast<const char*>(file_.data()), file_.size()));
    f.Close();
  }

 private:
  enum class Framing { kRaw, kPcap, kPcapng };
  void Flush() {
    if (records_.empty()) return;
    block_.clear();
    if (!ax::AppendDataBlock(cat_, records_, &block_)) throw std::runtime_error(path_ + ": data block too long");
    if (framing_ == Framing::kRaw) file_.insert(file_.end(), block_.begin(), block_.end());
    if (framing_ == Framing::kPcap) ax::AppendPcapUdp(block_time_, block_, &file_);
    if (framing_ == Framing::kPcapng) ax::AppendPcapngUdp(block_time_, block_, &file_);
    records_.clear();
  }
  std::string path_;
  Framing framing_ = Framing::kRaw;
  std::vector<std::uint8_t> file_, records_, block_;
  int cat_ = -1, radar_ = -2;  // pending block: category, radar
  double second_ = kNaN, block_time_ = 0.0;
};

// CAT062 of track update i.
void EncodeTrack(const SimOutput& out, std::size_t i, int sdps_sac, int sdps_sic, const std::string& path,
                 std::vector<std::uint8_t>* rec) {
  const TrackState& t = out.tracks[i];
  const AircraftSpec& a = out.aircraft[static_cast<std::size_t>(t.aircraft)].spec;
  ax::Cat062Track r;
  r.source = ax::DataSource{static_cast<std::uint8_t>(sdps_sac), static_cast<std::uint8_t>(sdps_sic)};
  r.time_of_day_s = TimeOfDay(t.time_s);
  r.x_m = out.track_positions[i].x();
  r.y_m = out.track_positions[i].y();
  r.vx_mps = t.vx_mps;
  r.vy_mps = t.vy_mps;
  std::uint32_t v = 0;
  if (ParseColumn(a.mode_s, 16, &v)) r.aircraft_address = v;
  if (ParseColumn(a.mode_3a, 8, &v) && v <= 07777) r.mode_3a = ax::Mode3A{static_cast<std::uint16_t>(v)};
  if (ParseColumn(a.track_id, 10, &v) && v <= 0xFFFF) r.track_number = static_cast<std::uint16_t>(v);
  rec->clear();
  std::string error;
  if (!ax::EncodeCat062(r, rec, &error)) throw std::runtime_error(path + ": track " + a.track_id + ": " + error);
}

// CAT021 of one ADS-B report.
void EncodeAdsb(const AdsbReport& a, const AsterixAdsb& adsb, const std::string& path, std::vector<std::uint8_t>* rec) {
  ax::Cat021Report r;
  r.source = ax::DataSource{static_cast<std::uint8_t>(adsb.sac), static_cast<std::uint8_t>(adsb.sic)};
  r.descriptor = ax::Cat021Descriptor{};  // ATP 0: 24-bit ICAO address
  r.time_of_applicability_position_s = TimeOfDay(a.time_s);
  r.time_of_reception_position_s = TimeOfDay(a.time_s);
  double lat = 0.0, lon = 0.0;
  if (!adsb.plane_to_geodetic(a.p, &lat, &lon)) {
    throw std::runtime_error(path + ": ADS-B report at " + Shortest(a.time_s) + " s: position cannot be placed");
  }
  r.lat_deg = lat;
  r.lon_deg = lon;
  r.high_resolution_position = true;
  r.target_address = a.address;
  if (a.nacp >= 0 || a.nic >= 0) {
    ax::Cat021Quality k;
    k.nucp_nic = static_cast<std::uint8_t>(a.nic >= 0 ? a.nic : 0);
    k.has_second_octet = true;
    k.nacp = static_cast<std::uint8_t>(a.nacp >= 0 ? a.nacp : 0);
    r.quality = k;
  }
  r.mops = ax::Cat021Mops{false, 2, 2};
  rec->clear();
  std::string error;
  if (!ax::EncodeCat021(r, rec, &error)) {
    throw std::runtime_error(path + ": ADS-B report at " + Shortest(a.time_s) + " s: " + error);
  }
}

// CAT048 of one plot: its aircraft's address and code, or the plot's own
// after an identity fault.
void EncodePlot(const SimOutput& out, const Plot& p, const OwnColumns& own_columns, const std::string& path,
                std::vector<std::uint8_t>* rec) {
  const AircraftSpec& a = out.aircraft[static_cast<std::size_t>(p.aircraft)].spec;
  const RadarSite& site = out.options.network.radars[static_cast<std::size_t>(p.radar)];
  ax::Cat048Report r;
  r.source = ax::DataSource{static_cast<std::uint8_t>(site.sac), static_cast<std::uint8_t>(site.sic)};
  r.time_of_day_s = TimeOfDay(p.time_s);
  ax::Cat048Descriptor d;
  std::uint32_t v = 0;
  const bool own = own_columns(p);
  const bool has_address = own ? ParseColumn(a.mode_s, 16, &v) : (v = p.mode_s) != 0;
  if (has_address) r.aircraft_address = v;
  d.typ = has_address ? 5 : 2;
  r.descriptor = d;
  r.range_m = p.range_m;
  r.azimuth_deg = AzimuthDeg(p.azimuth_rad);
  if (own ? ParseColumn(a.mode_3a, 8, &v) && v <= 07777 : p.mode_3a != kNoMode3A) {
    r.mode_3a = ax::Mode3A{static_cast<std::uint16_t>(own ? v : p.mode_3a)};
  }
  if (!std::isnan(p.flight_level)) r.flight_level = p.flight_level;
  rec->clear();
  std::string error;
  if (!ax::EncodeCat048(r, rec, &error)) {
    throw std::runtime_error(path + ": plot at " + Shortest(p.time_s) + " s of radar " + site.id + ": " + error);
  }
}

}  // namespace

std::pair<std::size_t, std::size_t> WriteAsterixRecording(const SimOutput& out, const std::string& path,
                                                          int sdps_sac, int sdps_sic, AsterixAdsb* adsb) {
  for (const RadarSite& r : out.options.network.radars) {
    if (r.sac < 0 || r.sac > 255 || r.sic < 0 || r.sic > 255)
      throw std::runtime_error("radar " + r.id + " has no sac/sic: cannot write it as ASTERIX");
  }
  const std::vector<AdsbReport>* adsb_reports = adsb != nullptr ? adsb->reports : nullptr;
  if (adsb_reports != nullptr && (adsb->sac < 0 || adsb->sac > 255 || adsb->sic < 0 || adsb->sic > 255 ||
                                  !adsb->plane_to_geodetic)) {
    throw std::runtime_error(path + ": ADS-B as CAT021 needs a ground station sac/sic and a plane → geodetic function");
  }
  BlockWriter blocks(path);
  std::vector<std::uint8_t> rec;
  std::size_t n48 = 0, n62 = 0, ti = 0, ai = 0;
  auto write_track = [&](std::size_t i) {
    EncodeTrack(out, i, sdps_sac, sdps_sic, path, &rec);
    blocks.Add(62, -1, out.tracks[i].time_s, rec);
    ++n62;
  };
  auto write_adsb = [&](std::size_t i) {  // one data block per second (radar key -3), like the tracks
    EncodeAdsb((*adsb_reports)[i], *adsb, path, &rec);
    blocks.Add(21, -3, (*adsb_reports)[i].time_s, rec);
    ++adsb->written;
  };
  const std::size_t n_adsb = adsb_reports != nullptr ? adsb_reports->size() : 0;
  const OwnColumns own_columns(out);
  for (const Plot& p : out.plots) {
    for (; ti < out.tracks.size() && out.tracks[ti].time_s <= p.time_s; ++ti) write_track(ti);
    for (; ai < n_adsb && (*adsb_reports)[ai].time_s <= p.time_s; ++ai) write_adsb(ai);
    EncodePlot(out, p, own_columns, path, &rec);
    blocks.Add(48, p.radar, p.time_s, rec);
    ++n48;
  }
  for (; ti < out.tracks.size(); ++ti) write_track(ti);
  for (; ai < n_adsb; ++ai) write_adsb(ai);
  blocks.Close();
  return {n48, n62};
}

std::string TruthJson(const SimOutput& out) {
  std::string j = "{\n  \"radars\": {";
  const auto& radars = out.options.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    // With bias steps: the biases after the last step (what the estimator
    // must end at); the steps are listed below.
    RadarBias b = out.radar_biases[r];
    if (r < out.radar_bias_steps.size())
      for (const SimRadar::BiasStep& s : out.radar_bias_steps[r]) b = RadarBias::FromVec(b.vec() + s.delta.vec());
    j += r == 0 ? "\n" : ",\n";
    j += "    " + JsonString(radars[r].id) + ": {\"range_bias_m\": " + Shortest(b.range_bias_m) +
         ", \"range_gain\": " + Shortest(b.range_gain) +
         ", \"azimuth_bias_deg\": " + Digits15(b.azimuth_bias_rad * kRadToDeg) +
         ", \"sigma_range_bias_m\": 0, \"sigma_range_gain\": 0, \"sigma_azimuth_bias_deg\": 0";
    if (r < out.radar_time_biases_s.size() && out.radar_time_biases_s[r] != 0.0)  // only when simulated
      j += ", \"time_bias_s\": " + Shortest(out.radar_time_biases_s[r]) + ", \"sigma_time_bias_s\": 0";
    j += "}";
  }
  j += "\n  },\n  \"transponders\": {";
  for (std::size_t a = 0; a < out.aircraft.size(); ++a) {
    j += a == 0 ? "\n" : ",\n";
    j += "    " + JsonString(out.aircraft_ids[a]) +
         ": {\"bias_m\": " + Shortest(out.transponder_bias_m[a]) +
         ", \"sigma_m\": 0, \"plots\": " + std::to_string(out.aircraft[a].plots) + "}";
  }
  j += "\n  },\n  \"bias_steps\": [";
  bool first_step = true;
  for (std::size_t r = 0; r < out.radar_bias_steps.size(); ++r) {
    for (const SimRadar::BiasStep& s : out.radar_bias_steps[r]) {
      j += first_step ? "\n" : ",\n";
      first_step = false;
      const RadarBias& b0 = out.radar_biases[r];
      j += "    {\"radar\": " + JsonString(radars[r].id) + ", \"time_s\": " + Shortest(s.time_s) +
           ", \"range_bias_m\": " + Shortest(s.delta.range_bias_m) + ", \"range_gain\": " +
           Shortest(s.delta.range_gain) + ", \"azimuth_bias_deg\": " + Digits15(s.delta.azimuth_bias_rad * kRadToDeg) +
           ", \"before\": {\"range_bias_m\": " + Shortest(b0.range_bias_m) + ", \"range_gain\": " +
           Shortest(b0.range_gain) + ", \"azimuth_bias_deg\": " + Digits15(b0.azimuth_bias_rad * kRadToDeg) + "}}";
    }
  }
  j += first_step ? "]" : "\n  ]";
  j += ",\n  \"faults\": {\"reflections\": " + std::to_string(out.faults[1]) +
       ", \"misassociations\": " + std::to_string(out.faults[2]) +
       ", \"range_garbles\": " + std::to_string(out.faults[3]) + ", \"splits\": " + std::to_string(out.faults[4]) +
       ", \"identity_swaps\": " + std::to_string(out.faults[5]) +
       ", \"duplicate_squawks\": " + std::to_string(out.faults[6]) +
       "}";
  j += ",\n  \"counts\": {\"plots\": " + std::to_string(out.plots.size()) +
       ", \"tracks\": " + std::to_string(out.tracks.size()) +
       ", \"aircraft\": " + std::to_string(out.aircraft.size()) + "},\n";
  j += "  \"seed\": " + std::to_string(out.seed) + "\n}\n";
  return j;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  Out f(path);
  f.Put(text);
  f.Close();
}

std::string GeneratedComment(const std::string& mode, const std::string& scenario_path, std::uint64_t seed) {
  return "Generated by ssrbias-sim" + (mode.empty() ? std::string() : " (" + mode + ")") + " from " + scenario_path +
         " (seed " + std::to_string(seed) + "); the truth is in truth.json.";
}

bool MakeOutputDirectory(const std::string& dir, std::ostream& err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    err << "ssrbias-sim: --out " << dir << ": cannot create directory\n";
    return false;
  }
  return true;
}

int CheckConfigLoads(const std::string& config_path, std::ostream& err) {
  try {
    (void)io::LoadConfig(config_path);
  } catch (const std::exception& e) {
    err << "ssrbias-sim: generated config.yaml is refused by the service: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace ssrbias::sim
