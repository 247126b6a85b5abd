// ADS-B inside the pipeline: see the header.
#include "ssrbias/core/adsb_stage.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <cmath>
#include <limits>

namespace ssrbias {

namespace {
std::vector<double> SigmaRange(const PipelineOptions& o) {
  std::vector<double> v;
  for (const RadarSite& r : o.network.radars) v.push_back(r.sigma_range_m);
  return v;
}
std::vector<double> SigmaAzimuth(const PipelineOptions& o) {
  std::vector<double> v;
  for (const RadarSite& r : o.network.radars) v.push_back(r.sigma_azimuth_rad);
  return v;
}
AdsbOptions WithPrior(const PipelineOptions& o) {
  AdsbOptions a = o.adsb;
  a.transponder_sigma_m = o.estimation.transponder_prior_sigma_m;
  return a;
}
}  // namespace

AdsbStage::AdsbStage(const PipelineOptions& options, const PlaneProjection& projection)
    : options_(WithPrior(options)),
      enabled_(options.adsb.enabled),
      in_filter_(options.adsb.enabled && options.adsb.in_filter && options.estimation.UsesNetworkFilter()),
      tracks_(options_),
      reference_(projection, SigmaRange(options), SigmaAzimuth(options), options_) {}

AdsbTracks::Add AdsbStage::OnReport(const AdsbReport& r) {
  const AdsbTracks::Add a = enabled_ ? tracks_.Push(r) : AdsbTracks::Add::kOff;
  ++(a == AdsbTracks::Add::kAccepted ? counters_.reports : counters_.reports_refused);
  return a;
}

void AdsbStage::OnPlot(const Plot& plot, double height_m) {
  if (plot.aircraft < 0 || plot.mode_s == 0) return;
  const auto a = static_cast<std::size_t>(plot.aircraft);
  if (a >= address_of_.size()) address_of_.resize(a + 1, 0);
  address_of_[a] = plot.mode_s;
  Drain(plot.time_s - options_.max_gap_s);
  if (tracks_.Newest(plot.mode_s) >= plot.time_s) {
    reference_.OnPlot(plot, plot.mode_s, height_m, tracks_);
  } else {
    pending_.push_back({plot, height_m});
  }
  judged_since_data_ = false;
}

void AdsbStage::Drain(TimeS upto) {
  while (!pending_.empty() && !(pending_.front().plot.time_s > upto)) {
    const Pending p = pending_.front();
    pending_.pop_front();
    reference_.OnPlot(p.plot, p.plot.mode_s, p.height_m, tracks_);
  }
}

void AdsbStage::DrainAll() { Drain(std::numeric_limits<double>::infinity()); }

AdsbStage::Match AdsbStage::ReferenceAt(AircraftIndex a, TimeS t, Vec2* p, double* var) {
  if (!in_filter_ || a < 0 || static_cast<std::size_t>(a) >= address_of_.size()) return Match::kNone;
  const std::uint32_t address = address_of_[static_cast<std::size_t>(a)];
  if (address == 0 || !tracks_.At(address, t, p, var)) return Match::kNone;
  switch (reference_.Judge(address)) {
    case AdsbReference::Verdict::kGood: return Match::kUse;
    case AdsbReference::Verdict::kNotJudged: ++counters_.probation; return Match::kRefused;
    case AdsbReference::Verdict::kExcluded: ++counters_.excluded; return Match::kRefused;
  }
  return Match::kNone;
}

bool AdsbStage::VelocityAt(AircraftIndex a, TimeS t, Vec2* v) const {
  if (a < 0 || static_cast<std::size_t>(a) >= address_of_.size()) return false;
  const std::uint32_t address = address_of_[static_cast<std::size_t>(a)];
  return address != 0 && tracks_.Velocity(address, t, v);
}

void AdsbStage::Judge() {
  if (judged_since_data_) return;
  reference_.Solve();
  counters_.aircraft_excluded = reference_.stats().aircraft_excluded;
  judged_since_data_ = true;
}

void AdsbStage::Save(StateOut* out) const {
  const AdsbCounters& c = counters_;
  for (std::int64_t v : {c.reports, c.reports_refused, c.members, c.members_gated, c.probation, c.excluded,
                         c.aircraft_excluded})
    out->PutInt(v);
  out->PutInt(judged_since_data_ ? 1 : 0);
  out->PutInt(static_cast<std::int64_t>(address_of_.size()));
  for (std::uint32_t a : address_of_) out->PutInt(a);
  tracks_.Save(out);
  reference_.Save(out);
  out->PutInt(static_cast<std::int64_t>(pending_.size()));
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Pending& p = pending_[i];
    out->Put(p.plot.time_s);
    out->PutInt(p.plot.radar);
    out->Put(p.plot.range_m);
    out->Put(p.plot.azimuth_rad);
    out->PutInt(p.plot.aircraft);
    out->Put(p.plot.flight_level);
    out->PutInt(p.plot.mode_s);
    out->Put(p.height_m);
  }
}

bool AdsbStage::Load(StateIn* in) {
  constexpr std::int64_t kMaxCount = std::int64_t{1} << 52;
  AdsbCounters& c = counters_;
  for (std::int64_t* v : {&c.reports, &c.reports_refused, &c.members, &c.members_gated, &c.probation, &c.excluded,
                          &c.aircraft_excluded})
    *v = in->GetInt(0, kMaxCount);
  judged_since_data_ = in->GetBool();
  address_of_.resize(static_cast<std::size_t>(in->GetInt(0, 1 << 26)));
  for (std::uint32_t& a : address_of_) a = static_cast<std::uint32_t>(in->GetInt(0, 0xFFFFFF));
  if (!(in->ok() && tracks_.Load(in) && reference_.Load(in))) return false;
  pending_.clear();
  const std::int64_t n = in->GetInt(0, 1 << 26);
  for (std::int64_t k = 0; k < n && in->ok(); ++k) {
    Pending p;
    p.plot.time_s = in->Get();
    p.plot.radar = static_cast<RadarIndex>(in->GetInt(0, 1 << 20));
    p.plot.range_m = in->Get();
    p.plot.azimuth_rad = in->Get();
    p.plot.aircraft = static_cast<AircraftIndex>(in->GetInt(0, 1 << 26));
    p.plot.flight_level = in->Get();
    p.plot.mode_s = static_cast<std::uint32_t>(in->GetInt(1, 0xFFFFFF));
    p.height_m = in->Get();
    if (!std::isfinite(p.plot.time_s) || !std::isfinite(p.plot.range_m) || !std::isfinite(p.plot.azimuth_rad)) in->Fail();
    pending_.push_back(p);
  }
  return in->ok();
}

}  // namespace ssrbias
