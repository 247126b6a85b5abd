#include "ssrbias/sim/adsb_sim.hpp"

#include "ssrbias/sim/random_streams.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias::sim {

namespace {
constexpr std::uint64_t kStreamAdsb = 31;  ///< ADS-B noise and equipage of an aircraft (a = aircraft)
}

std::uint32_t ParseModeS(const std::string& hex) {
  if (hex.size() != 6) return 0;
  std::uint32_t v = 0;
  for (const char c : hex) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return 0;
    v = v * 16 + static_cast<std::uint32_t>(d);
  }
  return v;
}

std::vector<AdsbReport> SimulateAdsb(const Scenario& sc, const SimOutput& run, const AdsbSimOptions& o) {
  std::vector<AdsbReport> out;
  for (std::size_t ai = 0; ai < run.aircraft.size(); ++ai) {
    const AircraftSpec& spec = run.aircraft[ai].spec;
    const std::uint32_t address = ParseModeS(spec.mode_s);
    if (address == 0) continue;
    std::mt19937_64 g = Stream(o.seed, kStreamAdsb, ai);
    if (!(U01(g) < o.equipage)) continue;
    const auto q = o.nacp_of.find(address);
    const int nacp = q == o.nacp_of.end() ? o.nacp : q->second;
    const double sigma = NacpSigmaM(nacp);
    const auto off = o.offset_m.find(address);
    const Vec2 offset = off == o.offset_m.end() ? Vec2::Zero() : off->second;
    std::normal_distribution<double> n01(0.0, 1.0);
    const Trajectory path(spec);
    const double t_end = std::isfinite(spec.end_s) ? std::min(spec.end_s, sc.duration_s) : sc.duration_s;
    // First-order Gauss–Markov error (error_tau_s > 0): the first report's
    // from the stationary law, then ρ = exp(−period/τ) from report to report.
    const double rho = o.error_tau_s > 0.0 ? std::exp(-o.period_s / o.error_tau_s) : 0.0;
    const double innovation = std::sqrt(1.0 - rho * rho);
    Vec2 e = Vec2::Zero();
    bool first = true;
    // A random phase: reports are not aligned with the radars' scans.
    for (double t = std::max(0.0, spec.start_s) + o.period_s * U01(g); t < t_end; t += o.period_s) {
      AdsbReport r;
      r.time_s = sc.start_time_s + t;
      r.address = address;
      r.p = path.At(t).p + offset;
      if (std::isfinite(sigma)) {
        const Vec2 w(n01(g), n01(g));
        e = first || rho == 0.0 ? w : Vec2(rho * e + innovation * w);
        first = false;
        r.p += sigma * e;
      }
      r.nacp = nacp;
      out.push_back(r);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const AdsbReport& a, const AdsbReport& b) { return a.time_s < b.time_s; });
  return out;
}

}  // namespace ssrbias::sim
