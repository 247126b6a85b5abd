// libFuzzer harness of the checkpoint loader (io::ParseCheckpoint, the entry
// point LoadCheckpoint reads a file through): any bytes as the file's text.
// A checkpoint is read at start from disk, where a torn write, a full disk or
// an operator's editor may have left anything. Checks:
//  - a refusal sets *error, one line naming the source;
//  - an accepted checkpoint round-trips: CheckpointToText → ParseCheckpoint
//    gives the same values (bit for bit: 17 digits);
//  - a Pipeline resumed from it either refuses it or then corrects plots to
//    finite positions (a checkpoint must not make the in-line output NaN).
#include "fuzz_util.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace {

using namespace ssrbias;
using namespace ssrbias::io;
using fuzz::Require;

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool Same(const PipelineCheckpoint& a, const PipelineCheckpoint& b) {
  if (a.blocks != b.blocks || !Same(a.data_time, b.data_time)) return false;
  if (a.radars.size() != b.radars.size() || a.transponders.size() != b.transponders.size()) return false;
  for (std::size_t k = 0; k < a.radars.size(); ++k) {
    const auto& x = a.radars[k];
    const auto& y = b.radars[k];
    if (x.id != y.id || x.estimate.status != y.estimate.status) return false;
    for (int i = 0; i < 3; ++i) {
      if (!Same(x.estimate.bias.vec()[i], y.estimate.bias.vec()[i])) return false;
      for (int j = 0; j < 3; ++j)
        if (!Same(x.estimate.covariance(i, j), y.estimate.covariance(i, j))) return false;
    }
  }
  for (std::size_t k = 0; k < a.transponders.size(); ++k) {
    const auto& x = a.transponders[k];
    const auto& y = b.transponders[k];
    if (x.aircraft != y.aircraft || !Same(x.estimate.bias_m, y.estimate.bias_m) ||
        !Same(x.estimate.sigma_m, y.estimate.sigma_m) || x.estimate.plots != y.estimate.plots ||
        x.estimate.updates != y.estimate.updates)
      return false;
  }
  return true;
}

PipelineOptions Options() {
  PipelineOptions o;
  const double xy[3][2] = {{0.0, 0.0}, {100e3, 0.0}, {50e3, 80e3}};
  for (int r = 0; r < 3; ++r) {
    RadarSite s;
    s.id = "R" + std::to_string(r + 1);
    s.x_m = xy[r][0];
    s.y_m = xy[r][1];
    o.network.radars.push_back(s);
  }
  return o;
}

// Resumes and corrects a plot of each radar for the aircraft of the
// checkpoint's first transponders and for none.
void ResumeAndCorrect(const PipelineCheckpoint& cp) {
  static const PipelineOptions options = Options();
  Pipeline pipeline(options);
  std::string error;
  if (!pipeline.Resume(cp, &error)) {
    Require(!error.empty(), "a refused resume says why");
    return;
  }
  std::vector<AircraftIndex> aircraft = {kNoAircraft};
  for (std::size_t k = 0; k < cp.transponders.size() && k < 4; ++k)
    aircraft.push_back(pipeline.aircraft().Find(cp.transponders[k].aircraft));
  double t = 1000.0;
  std::uint64_t seq = 0;
  for (const AircraftIndex a : aircraft) {
    for (RadarIndex r = 0; r < 3; ++r) {
      for (const double range : {0.0, 1.0, 150e3, 900e3}) {
        Plot p;
        p.time_s = t;
        t += 0.5;
        p.radar = r;
        p.range_m = range;
        p.azimuth_rad = 1.0 + 0.1 * r;
        p.aircraft = a;
        p.flight_level = 300.0;
        p.seq = seq++;
        CorrectedPlot c;
        (void)pipeline.Process(p, &c);
        Require(c.plot.seq == p.seq, "the plot leaves");
        Require(std::isfinite(c.x_m) && std::isfinite(c.y_m), "a finite plot leaves with a finite position");
        if (IsCorrected(c.status))
          Require(std::isfinite(c.range_corrected_m) && std::isfinite(c.azimuth_corrected_rad) &&
                      std::isfinite(c.transponder_bias_m),
                  "a corrected plot is finite");
      }
    }
  }
  pipeline.Finish();
  (void)pipeline.TakeReports();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string error;
  const auto cp = ParseCheckpoint(text, "fuzz", &error);
  if (!cp) {
    Require(error.rfind("state.checkpoint fuzz:", 0) == 0, "a refusal names the source");
    Require(error.find('\n') == std::string::npos, "a refusal is one line");
    return 0;
  }
  const std::string written = CheckpointToText(*cp);
  std::string error2;
  const auto back = ParseCheckpoint(written, "written", &error2);
  if (!back) std::fprintf(stderr, "%s\n--- written:\n%s", error2.c_str(), written.c_str());
  Require(back.has_value(), "a written checkpoint loads");
  Require(Same(*cp, *back), "a checkpoint round-trips");
  ResumeAndCorrect(*cp);
  return 0;
}
