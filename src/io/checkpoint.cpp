// Checkpoint file: see include/ssrbias/io/checkpoint.hpp.
#include "ssrbias/io/checkpoint.hpp"

#include "ssrbias/io/text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ssrbias::io {

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c <= 0x20 || c == '%' || c >= 0x7f) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  return out;
}

bool Unescape(const std::string& s, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out->push_back(s[i]);
      continue;
    }
    if (i + 2 >= s.size()) return false;
    unsigned v = 0;
    if (std::sscanf(s.substr(i + 1, 2).c_str(), "%2X", &v) != 1) return false;
    out->push_back(static_cast<char>(v));
    i += 2;
  }
  return true;
}

EstimateStatus StatusFrom(const std::string& s, bool* ok) {
  *ok = true;
  for (auto st : {EstimateStatus::kNoEstimate, EstimateStatus::kValid, EstimateStatus::kUnobservable,
                  EstimateStatus::kStale})
    if (s == ToString(st)) return st;
  *ok = false;
  return EstimateStatus::kNoEstimate;
}

}  // namespace

std::string CheckpointToText(const PipelineCheckpoint& cp) {
  std::ostringstream os;
  os.precision(17);
  os << "ssrbias-checkpoint 1\n";
  os << "blocks " << cp.blocks << " data_time " << cp.data_time << "\n";
  for (const auto& r : cp.radars) {
    const RadarEstimate& e = r.estimate;
    os << "radar " << Escape(r.id) << ' ' << ToString(e.status) << ' ' << e.bias.range_bias_m << ' '
       << e.bias.range_gain << ' ' << e.bias.azimuth_bias_rad;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) os << ' ' << e.covariance(i, j);
    os << '\n';
  }
  for (const auto& t : cp.transponders) {
    os << "transponder " << Escape(t.aircraft) << ' ' << t.estimate.bias_m << ' ' << t.estimate.sigma_m << ' '
       << t.estimate.plots << ' ' << t.estimate.updates << '\n';
  }
  return os.str();
}

std::optional<PipelineCheckpoint> ParseCheckpoint(const std::string& text, const std::string& source,
                                                  std::string* error) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& why) -> std::optional<PipelineCheckpoint> {
    if (error) *error = "state.checkpoint " + source + ":" + std::to_string(n) + ": " + why;
    return std::nullopt;
  };
  PipelineCheckpoint cp;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (!header) {
      int version = 0;
      if (kind != "ssrbias-checkpoint" || !(ls >> version)) return fail("not an ssrbias checkpoint");
      if (version != 1) return fail("version " + std::to_string(version) + " not supported (1)");
      header = true;
      continue;
    }
    if (kind == "blocks") {
      std::string dt;
      if (!(ls >> cp.blocks >> dt >> cp.data_time) || dt != "data_time" || cp.blocks < 0)
        return fail("malformed blocks line");
    } else if (kind == "radar") {
      std::string id, status;
      PipelineCheckpoint::Radar r;
      RadarEstimate& e = r.estimate;
      if (!(ls >> id >> status >> e.bias.range_bias_m >> e.bias.range_gain >> e.bias.azimuth_bias_rad))
        return fail("malformed radar line");
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (!(ls >> e.covariance(i, j))) return fail("malformed radar covariance");
      bool ok = false;
      e.status = StatusFrom(status, &ok);
      if (!ok) return fail("unknown status " + QuoteForMessage(status));
      if (!Unescape(id, &r.id) || r.id.empty()) return fail("bad radar id");
      if (!e.bias.vec().allFinite() || !e.covariance.allFinite()) return fail("radar " + QuoteForMessage(r.id) + ": not finite");
      cp.radars.push_back(std::move(r));
    } else if (kind == "transponder") {
      std::string id;
      PipelineCheckpoint::Transponder t;
      if (!(ls >> id >> t.estimate.bias_m >> t.estimate.sigma_m >> t.estimate.plots >> t.estimate.updates))
        return fail("malformed transponder line");
      if (!Unescape(id, &t.aircraft) || t.aircraft.empty()) return fail("bad aircraft id");
      if (!std::isfinite(t.estimate.bias_m) || !(t.estimate.sigma_m > 0.0) || !std::isfinite(t.estimate.sigma_m))
        return fail("transponder " + QuoteForMessage(t.aircraft) + ": bias or sigma not finite / not positive");
      cp.transponders.push_back(std::move(t));
    } else {
      return fail("unknown line " + QuoteForMessage(kind));
    }
  }
  if (!header) return fail("empty file");
  return cp;
}

bool SaveCheckpoint(const std::string& path, const PipelineCheckpoint& cp, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << CheckpointToText(cp);
    out.flush();
    if (!out) {
      if (error) *error = "state.checkpoint " + path + ": cannot write " + tmp + ": " + std::strerror(errno);
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = "state.checkpoint " + path + ": rename failed: " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

std::optional<PipelineCheckpoint> LoadCheckpoint(const std::string& path, std::string* error) {
  if (error) error->clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;  // no checkpoint yet: a first start
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseCheckpoint(ss.str(), path, error);
}

}  // namespace ssrbias::io
