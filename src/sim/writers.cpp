// Writers of a simulated run: buffered, std::to_chars for every number.
#include "ssrbias/sim/writers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string_view>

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
  explicit Out(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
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
    n_ = static_cast<std::size_t>(ToChars(buf_.get() + n_, buf_.get() + kSize, v) - buf_.get());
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

void WritePlotsCsv(const SimOutput& out, const std::string& path, std::size_t max_plots) {
  Out f(path);
  f.Put("time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level\n");
  const auto& radars = out.options.network.radars;
  // Per-aircraft tail ",track,mode_s,mode_3a,fl\n" is the same on every plot.
  std::vector<std::string> tails;
  tails.reserve(out.aircraft.size());
  for (const SimAircraft& a : out.aircraft) {
    std::string s = "," + a.spec.track_id + "," + a.spec.mode_s + "," + a.spec.mode_3a + ",";
    if (!std::isnan(a.spec.flight_level)) s += Shortest(a.spec.flight_level);
    tails.push_back(s + "\n");
  }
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
    f.Put(tails[p.aircraft]);
  }
  f.Close();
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

std::string TruthJson(const SimOutput& out) {
  std::string j = "{\n  \"radars\": {";
  const auto& radars = out.options.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const RadarBias& b = out.radar_biases[r];
    j += r == 0 ? "\n" : ",\n";
    j += "    " + JsonString(radars[r].id) + ": {\"range_bias_m\": " + Shortest(b.range_bias_m) +
         ", \"range_gain\": " + Shortest(b.range_gain) +
         ", \"azimuth_bias_deg\": " + Digits15(b.azimuth_bias_rad * kRadToDeg) +
         ", \"sigma_range_bias_m\": 0, \"sigma_range_gain\": 0, \"sigma_azimuth_bias_deg\": 0}";
  }
  j += "\n  },\n  \"transponders\": {";
  for (std::size_t a = 0; a < out.aircraft.size(); ++a) {
    j += a == 0 ? "\n" : ",\n";
    j += "    " + JsonString(out.aircraft_ids[a]) +
         ": {\"bias_m\": " + Shortest(out.transponder_bias_m[a]) +
         ", \"sigma_m\": 0, \"plots\": " + std::to_string(out.aircraft[a].plots) + "}";
  }
  j += "\n  },\n  \"counts\": {\"plots\": " + std::to_string(out.plots.size()) +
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

}  // namespace ssrbias::sim
