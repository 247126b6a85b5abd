// Checkpoint file: see include/ssrbias/io/checkpoint.hpp.
#include "ssrbias/io/checkpoint.hpp"

#include "ssrbias/io/text.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// Version 3: the counts of all four kinds of record.
std::string EndLine3(const std::string& body, std::size_t radars, std::size_t transponders, std::size_t aircraft,
                     std::size_t states) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "end %zu %zu %zu %zu %016" PRIx64 "\n", radars, transponders, aircraft, states,
                Fnv1a(body));
  return buf;
}

// A double exactly as it is: 17 significant digits (nan, inf, -inf spelled so).
void PutDouble(std::string* out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out->append(buf);
}

// strtod of a whole token (istream >> double reads neither "nan" nor "inf").
bool ParseDouble(const std::string& token, double* v) {
  if (token.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(token.c_str(), &end);
  // ERANGE on underflow still gives the (subnormal) value printed: kept;
  // on overflow the token was not one of ours.
  return end == token.c_str() + token.size() && !(errno == ERANGE && std::isinf(*v));
}

}  // namespace

std::string CheckpointToText(const PipelineCheckpoint& cp) {
  std::ostringstream os;
  os.precision(17);
  os << "ssrbias-checkpoint 4\n";
  std::string dt;
  PutDouble(&dt, cp.data_time);  // -inf before the first plot
  os << "blocks " << cp.blocks << " data_time " << dt << "\n";
  for (const auto& r : cp.radars) {
    const RadarEstimate& e = r.estimate;
    os << "radar " << Escape(r.id) << ' ' << ToString(e.status) << ' ' << e.bias.range_bias_m << ' '
       << e.bias.range_gain << ' ' << e.bias.azimuth_bias_rad;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) os << ' ' << e.covariance(i, j);
    if (e.has_time_bias)  // version 4 (estimation.time_bias)
      os << " time_bias " << e.time_bias_s << ' ' << e.time_bias_var << ' ' << e.relative_time_bias_var << ' '
         << e.common_time_bias_var;
    os << '\n';
  }
  for (const auto& t : cp.transponders) {
    os << "transponder " << Escape(t.aircraft) << ' ' << t.estimate.bias_m << ' ' << t.estimate.sigma_m << ' '
       << t.estimate.plots << ' ' << t.estimate.updates << '\n';
  }
  std::string body = os.str();
  for (std::size_t a = 0; a < cp.aircraft.size(); ++a)
    body += "aircraft " + std::to_string(a) + ' ' + Escape(cp.aircraft[a]) + '\n';
  for (const auto& sec : cp.state) {
    body += "state " + Escape(sec.name) + ' ' + std::to_string(sec.values.size());
    for (double v : sec.values) {
      body.push_back(' ');
      PutDouble(&body, v);
    }
    body.push_back('\n');
  }
  // An end line with the record counts and a checksum of all that precedes
  // it, so a file cut short, missing a line or with trailing bytes is
  // refused instead of resumed silently.
  body += EndLine3(body, cp.radars.size(), cp.transponders.size(), cp.aircraft.size(), cp.state.size());
  return body;
}

namespace {

// One line of each kind of a checkpoint, read into cp: "" when it is good,
// else why not (ParseCheckpoint adds the file and line).

// The end line (starting at byte line_start of text): the counts of the
// lines before it, and their checksum.
std::string ParseEndLine(std::istringstream& ls, const std::string& line, const std::string& text,
                         std::size_t line_start, int version, const PipelineCheckpoint& cp) {
  std::size_t radars = 0, transponders = 0, aircraft = 0, states = 0;
  std::string sum;
  if (version < 2 || !(ls >> radars >> transponders)) return "malformed end line";
  if (version >= 3 && !(ls >> aircraft >> states)) return "malformed end line";
  if (!(ls >> sum)) return "malformed end line";
  if (radars != cp.radars.size() || transponders != cp.transponders.size() || aircraft != cp.aircraft.size() ||
      states != cp.state.size())
    return "incomplete: " + std::to_string(cp.radars.size()) + " radar, " + std::to_string(cp.transponders.size()) +
           " transponder, " + std::to_string(cp.aircraft.size()) + " aircraft and " +
           std::to_string(cp.state.size()) + " state lines, the end line says " + std::to_string(radars) + ", " +
           std::to_string(transponders) + ", " + std::to_string(aircraft) + " and " + std::to_string(states);
  const std::string body = text.substr(0, line_start);
  const std::string expect = version >= 3 ? EndLine3(body, radars, transponders, aircraft, states)
                                          : EndLine(body, radars, transponders);
  if (expect != line + "\n") return "checksum mismatch (the file was altered or torn)";
  return {};
}

std::string ParseBlocksLine(std::istringstream& ls, PipelineCheckpoint* cp) {
  std::string dt, tv;
  if (!(ls >> cp->blocks >> dt >> tv) || dt != "data_time" || cp->blocks < 0 || !ParseDouble(tv, &cp->data_time) ||
      std::isnan(cp->data_time))
    return "malformed blocks line";
  return {};
}

// The optional time-stamp bias after a radar's covariance (version 4).
std::string ParseRadarTimeBias(std::istringstream& ls, const std::string& tb, RadarEstimate* e) {
  if (tb != "time_bias" ||
      !(ls >> e->time_bias_s >> e->time_bias_var >> e->relative_time_bias_var >> e->common_time_bias_var))
    return "malformed radar time bias";
  if (!std::isfinite(e->time_bias_s) || !(e->time_bias_var >= 0.0) || !(e->relative_time_bias_var >= 0.0) ||
      !(e->common_time_bias_var >= 0.0) || !std::isfinite(e->time_bias_var))
    return "radar time bias: not finite / negative variance";
  e->has_time_bias = true;
  return {};
}

std::string ParseRadarLine(std::istringstream& ls, int version, PipelineCheckpoint* cp) {
  std::string id, status;
  PipelineCheckpoint::Radar r;
  RadarEstimate& e = r.estimate;
  if (!(ls >> id >> status >> e.bias.range_bias_m >> e.bias.range_gain >> e.bias.azimuth_bias_rad))
    return "malformed radar line";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!(ls >> e.covariance(i, j))) return "malformed radar covariance";
  std::string tb;
  if (ls >> tb) {
    if (version < 4) return "malformed radar line: " + QuoteForMessage(tb) + " after the covariance";
    if (std::string why = ParseRadarTimeBias(ls, tb, &e); !why.empty()) return why;
  }
  bool ok = false;
  e.status = StatusFrom(status, &ok);
  if (!ok) return "unknown status " + QuoteForMessage(status);
  if (!Unescape(id, &r.id) || r.id.empty()) return "bad radar id";
  if (!e.bias.vec().allFinite() || !e.covariance.allFinite()) return "radar " + QuoteForMessage(r.id) + ": not finite";
  cp->radars.push_back(std::move(r));
  return {};
}

std::string ParseTransponderLine(std::istringstream& ls, PipelineCheckpoint* cp) {
  std::string id;
  PipelineCheckpoint::Transponder t;
  if (!(ls >> id >> t.estimate.bias_m >> t.estimate.sigma_m >> t.estimate.plots >> t.estimate.updates))
    return "malformed transponder line";
  if (!Unescape(id, &t.aircraft) || t.aircraft.empty()) return "bad aircraft id";
  if (!std::isfinite(t.estimate.bias_m) || !(t.estimate.sigma_m > 0.0) || !std::isfinite(t.estimate.sigma_m))
    return "transponder " + QuoteForMessage(t.aircraft) + ": bias or sigma not finite / not positive";
  cp->transponders.push_back(std::move(t));
  return {};
}

std::string ParseAircraftLine(std::istringstream& ls, PipelineCheckpoint* cp) {
  std::size_t index = 0;
  std::string id, name;
  if (!(ls >> index >> id) || index != cp->aircraft.size()) return "malformed aircraft line (index out of order)";
  if (!Unescape(id, &name) || name.empty()) return "bad aircraft id";
  cp->aircraft.push_back(std::move(name));
  return {};
}

// A state section: its name, its count of values (at most one per byte of
// the file), and the values.
std::string ParseStateLine(std::istringstream& ls, std::size_t text_size, PipelineCheckpoint* cp) {
  std::string id, tok;
  std::size_t count = 0;
  PipelineCheckpoint::Section sec;
  if (!(ls >> id >> count) || !Unescape(id, &sec.name) || sec.name.empty()) return "malformed state line";
  if (count > text_size) return "malformed state line (count)";
  sec.values.reserve(count);
  while (ls >> tok) {
    double v = 0.0;
    if (!ParseDouble(tok, &v)) return "state " + QuoteForMessage(sec.name) + ": not a number " + QuoteForMessage(tok);
    sec.values.push_back(v);
  }
  if (sec.values.size() != count)
    return "state " + QuoteForMessage(sec.name) + ": " + std::to_string(sec.values.size()) +
           " values, the line says " + std::to_string(count);
  cp->state.push_back(std::move(sec));
  return {};
}

}  // namespace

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
      if (version < 1 || version > 4) return fail("version " + std::to_string(version) + " not supported (1, 2, 3, 4)");
      header = true;
      continue;
    }
    std::string why;
    if (kind == "end") {
      why = ParseEndLine(ls, line, text, line_start, version, cp);
      ended = why.empty();
    } else if (kind == "blocks") {
      why = ParseBlocksLine(ls, &cp);
    } else if (kind == "radar") {
      why = ParseRadarLine(ls, version, &cp);
    } else if (kind == "transponder") {
      why = ParseTransponderLine(ls, &cp);
    } else if (kind == "aircraft" && version >= 3) {
      why = ParseAircraftLine(ls, &cp);
    } else if (kind == "state" && version >= 3) {
      why = ParseStateLine(ls, text.size(), &cp);
    } else {
      why = "unknown line " + QuoteForMessage(kind);
    }
    if (!why.empty()) return fail(why);
  }
  if (!header) return fail("empty file");
  // Version 1 files (before the end line) are read as they are, once; versions
  // 1 and 2 carry no full state and are resumed conservatively (Resume).
  // Version 3 is version 4 of a network of at most 64 radars (radar sets of
  // one 64-bit word). The next save writes version 4.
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
  static const long pause_ms = [] {
    const char* v = std::getenv("SSRBIAS_TEST_CHECKPOINT_PAUSE_MS");
    return v != nullptr ? std::max(0L, std::strtol(v, nullptr, 10)) : 0L;
  }();
  if (pause_ms > 0) ::usleep(static_cast<useconds_t>(std::min(pause_ms, 10000L) * 1000));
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

int RemoveStaleCheckpointTemporaries(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + ".tmp.";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return 0;
  int removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
      if (::unlink((dir + "/" + name).c_str()) == 0) ++removed;
    }
  }
  ::closedir(d);
  return removed;
}

std::string MoveCheckpointAside(const std::string& path, std::string* error) {
  if (error) error->clear();
  for (int n = 1; n < 100000; ++n) {
    const std::string aside = path + ".rejected-" + std::to_string(n);
    struct stat st {};
    if (::lstat(aside.c_str(), &st) == 0 || errno != ENOENT) continue;
    if (std::rename(path.c_str(), aside.c_str()) != 0) {
      if (error) *error = "state.checkpoint " + path + ": cannot move aside to " + aside + ": " + std::strerror(errno);
      return {};
    }
    return aside;
  }
  if (error) *error = "state.checkpoint " + path + ": cannot move aside (no free .rejected-<n> name)";
  return {};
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
