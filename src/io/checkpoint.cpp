// Checkpoint file: see include/ssrbias/io/checkpoint.hpp.
#include "ssrbias/io/checkpoint.hpp"

#include "ssrbias/io/text.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cinttypes>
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

// FNV-1a, 64 bit: the completeness check of the end line (not a security
// measure — a torn or truncated write, a lost line, trailing garbage).
std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string EndLine(const std::string& body, std::size_t radars, std::size_t transponders) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "end %zu %zu %016" PRIx64 "\n", radars, transponders, Fnv1a(body));
  return buf;
}

}  // namespace

std::string CheckpointToText(const PipelineCheckpoint& cp) {
  std::ostringstream os;
  os.precision(17);
  os << "ssrbias-checkpoint 2\n";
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
  // Version 2: an end line with the record counts and a checksum of all that
  // precedes it, so a file cut short, missing a line or with trailing bytes
  // is refused instead of resumed silently.
  std::string body = os.str();
  body += EndLine(body, cp.radars.size(), cp.transponders.size());
  return body;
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
  int version = 0;
  bool ended = false;
  std::size_t consumed = 0;  // bytes of text before the current line
  while (std::getline(in, line)) {
    ++n;
    const std::size_t line_start = consumed;
    consumed += line.size() + 1;
    if (ended) return fail("data after the end line (trailing bytes)");
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (!header) {
      if (kind != "ssrbias-checkpoint" || !(ls >> version)) return fail("not an ssrbias checkpoint");
      if (version != 1 && version != 2) return fail("version " + std::to_string(version) + " not supported (1, 2)");
      header = true;
      continue;
    }
    if (kind == "end") {
      std::size_t radars = 0, transponders = 0;
      std::string sum;
      if (version < 2 || !(ls >> radars >> transponders >> sum)) return fail("malformed end line");
      if (radars != cp.radars.size() || transponders != cp.transponders.size())
        return fail("incomplete: " + std::to_string(cp.radars.size()) + " radar and " +
                    std::to_string(cp.transponders.size()) + " transponder lines, the end line says " +
                    std::to_string(radars) + " and " + std::to_string(transponders));
      if (EndLine(text.substr(0, line_start), radars, transponders) != line + "\n")
        return fail("checksum mismatch (the file was altered or torn)");
      ended = true;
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
  // Version 1 files (before the end line) are read as they are, once: the next
  // save writes version 2.
  if (version >= 2 && !ended) return fail("incomplete: no end line (cut short?)");
  return cp;
}

bool SaveCheckpoint(const std::string& path, const PipelineCheckpoint& cp, std::string* error) {
  // A temporary name of our own (two writers never share one), the data and
  // the file's metadata on disk (fsync) before the rename, and the directory
  // entry on disk after it: a crash at any moment leaves the old or the new
  // checkpoint, never a torn one.
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  auto fail = [&](const std::string& what) {
    if (error) *error = "state.checkpoint " + path + ": " + what + ": " + std::strerror(errno);
    return false;
  };
  const std::string text = CheckpointToText(cp);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail("cannot create " + tmp);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int saved = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = saved;
      return fail("cannot write " + tmp);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = saved;
    return fail("fsync " + tmp);
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    return fail("rename failed");
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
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
