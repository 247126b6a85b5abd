// Validation of the core options: each message names the field (as its
// configuration key), the value and the rule (ceres-solver style).
#include "ssrbias/core/options.hpp"

#include "ssrbias/core/option_fields.hpp"

#include "ssrbias/core/radar_set.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace ssrbias {

const char* ToString(Estimator e) {
  switch (e) {
    case Estimator::kLse: return "lse";
    case Estimator::kMse: return "mse";
    case Estimator::kEkf: return "ekf";
  }
  return "?";
}
const char* ToString(Combination c) { return c == Combination::kMean ? "mean" : "bayes"; }
const char* ToString(PairSelection p) {
  switch (p) {
    case PairSelection::kAll: return "all";
    case PairSelection::kDisjoint: return "disjoint";
    case PairSelection::kAdjacent: return "adjacent";
  }
  return "?";
}

const char* ToString(OwnKinematics k) {
  switch (k) {
    case OwnKinematics::kImm: return "imm";
    case OwnKinematics::kCv: return "cv";
  }
  return "?";
}

const char* ToString(Coupling c) {
  switch (c) {
    case Coupling::kAuto: return "auto";
    case Coupling::kNetwork: return "network";
    case Coupling::kPair: return "pair";
  }
  return "?";
}
const char* ToString(FixedTransponderMode m) {
  return m == FixedTransponderMode::kCentralised ? "centralised" : "distributed";
}

namespace {
// Text people read: whole numbers as integers ("100000", not "1e+05"),
// others in the shortest form that reads back as `v` ("1e-09", "0.001").
std::string Shortest(double v) {
  char buf[64];
  const bool whole = std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15;
  const auto [end, ec] = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                               : std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;  // 64 bytes hold any double in either form
  return std::string(buf, end);
}
}  // namespace

std::string Range::Rule() const {
  return std::string("must be in ") + (lo_open ? "(" : "[") + Shortest(lo) + ", " + Shortest(hi) + "]";
}

std::string EstimationOptions::PairRobustnessNote() const {
  if (UsesNetworkFilter() || (robust_loss == RobustLoss::kNone && !jump_detection)) return {};
  const std::string jump = jump_detection ? "; the bias-jump detection and the consistency figure run in the network "
                                            "coupling only (README \"Robustness\")"
                                          : " (README \"Robustness\")";
  if (scheme == 4 && estimator != Estimator::kLse && robust_loss == RobustLoss::kHuber)
    return "estimation: the pair couplings (scheme 4, pair filters, estimator " + std::string(ToString(estimator)) +
           ") have the plot screen, the chi2 gate of each pair against the current estimate and the Huber loss "
           "(huber_k " + (std::ostringstream() << huber_k).str() + ", cold start as IRLS)" + jump;
  return "estimation: the robust loss runs in the network coupling and the scheme-4 pair couplings with estimator "
         "mse or ekf; this configuration (scheme " + std::to_string(scheme) + ", estimator " + ToString(estimator) +
         ", pair filters) has the plot screen and the chi2 gate alone" + jump;
}

bool EstimationOptions::UsesNetworkFilter() const {
  if (scheme != 4) return false;
  switch (coupling) {
    case Coupling::kNetwork: return true;
    case Coupling::kPair: return false;
    case Coupling::kAuto: return estimator == Estimator::kMse && pairs == PairSelection::kAll;
  }
  return false;
}

namespace {

template <class T>
bool Fail(std::string* error, const std::string& key, T value, const char* rule) {
  if (error != nullptr) {
    std::ostringstream os;
    os.precision(10);
    os << key << " = " << value << ": " << rule;
    *error = os.str();
  }
  return false;
}

bool InRange(std::string* err, const std::string& key, double v, const Range& range) {
  return range.Contains(v) ? true : Fail(err, key, v, range.Rule().c_str());
}

// Every row of a field list (option_fields.hpp) against its range.
template <class S, class T, std::size_t N>
bool AllInRange(std::string* err, const std::string& prefix, const S& s, const std::array<fields::Field<S, T>, N>& rows) {
  for (const fields::Field<S, T>& f : rows) {
    const T v = s.*(f.member);
    if (!f.range.Contains(static_cast<double>(v))) return Fail(err, prefix + f.key, v, f.range.Rule().c_str());
  }
  return true;
}

// An ASTERIX sac/sic: -1 (not configured) or in its range.
bool SourceInRange(std::string* err, const std::string& prefix, const RadarSite& r, const fields::Integer<RadarSite>& f) {
  const int v = r.*(f.member);
  return v == -1 || f.range.Contains(v) ? true : Fail(err, prefix + f.key, v, f.range.Rule().c_str());
}

}  // namespace

bool EstimationOptions::Validate(std::string* error) const {
  const std::string p = "estimation.";
  if (!AllInRange(error, p, *this, fields::estimation::kReals) ||
      !AllInRange(error, p, *this, fields::estimation::kIntegers))
    return false;
  if (late_tolerance_s > clock_window_s)
    return Fail(error, p + "late_tolerance_s", late_tolerance_s, "must be in [0, clock_window_s]");
  if (time_bias && !UsesNetworkFilter())
    return Fail(error, p + "time_bias", "true",
                "needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all)");
  if (coupling == Coupling::kNetwork) {
    if (scheme != 4) return Fail(error, p + "coupling", "network", "applies to scheme 4 only");
    if (estimator != Estimator::kMse)
      return Fail(error, p + "coupling", "network",
                  "needs estimator mse (the joint filter works on information sums; lse and ekf run with coupling pair)");
    if (pairs != PairSelection::kAll)
      return Fail(error, p + "coupling", "network", "needs pairs all (disjoint and adjacent are pair-wise by definition)");
  }
  return true;
}

bool TransponderOptions::Validate(std::string* error) const {
  return AllInRange(error, "transponder.", *this, fields::transponder::kReals);
}

bool AdsbOptions::Validate(std::string* error) const {
  return AllInRange(error, "adsb.", *this, fields::adsb::kReals) &&
         AllInRange(error, "adsb.", *this, fields::adsb::kIntegers);
}

RadarIndex NetworkOptions::Find(const std::string& id) const {
  for (std::size_t i = 0; i < radars.size(); ++i)
    if (radars[i].id == id) return static_cast<RadarIndex>(i);
  return -1;
}

bool NetworkOptions::Validate(std::string* error) const {
  if (radars.empty()) return Fail(error, "radars", "[]", "at least one radar is required");
  if (radars.size() > static_cast<std::size_t>(kMaxRadars))
    return Fail(error, "radars", radars.size(), ("at most " + std::to_string(kMaxRadars) + " radars per service").c_str());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < radars.size(); ++i) {
    const RadarSite& r = radars[i];
    const std::string k = "radars[" + std::to_string(i) + "].";
    if (r.id.empty()) return Fail(error, k + "id", "\"\"", "must not be empty");
    if (!ids.insert(r.id).second) return Fail(error, k + "id", r.id, "duplicate radar id");
    if (!AllInRange(error, k + "position.", r, fields::radar::kPosition) || !AllInRange(error, k, r, fields::radar::kReals))
      return false;
    if (!InRange(error, k + "sigma_azimuth_deg", r.sigma_azimuth_rad * kRadToDeg, limits::kSigmaAzimuthDeg)) return false;
    if (!SourceInRange(error, k, r, fields::radar::kSac) || !SourceInRange(error, k, r, fields::radar::kSic)) return false;
  }
  std::set<std::string> ft_ids, ft_identities;
  for (std::size_t i = 0; i < fixed_transponders.size(); ++i) {
    const FixedTransponderSite& f = fixed_transponders[i];
    const std::string k = "fixed_transponders[" + std::to_string(i) + "].";
    if (f.id.empty()) return Fail(error, k + "id", "\"\"", "must not be empty");
    if (!ft_ids.insert(f.id).second) return Fail(error, k + "id", f.id, "duplicate fixed transponder id");
    if (f.identity.empty()) return Fail(error, k + "identity", "\"\"", "must not be empty (mode_s, mode_3a or track_id)");
    if (!ft_identities.insert(f.identity).second)
      return Fail(error, k + "identity", f.identity, "duplicate fixed transponder identity");
    if (!AllInRange(error, k + "position.", f, fields::fixed::kPosition) || !AllInRange(error, k, f, fields::fixed::kReals))
      return false;
  }
  return true;
}

bool PipelineOptions::Validate(std::string* error) const {
  if (!(network.Validate(error) && estimation.Validate(error) && transponder.Validate(error) && adsb.Validate(error)))
    return false;
  if (!network.fixed_transponders.empty() &&
      estimation.fixed_transponder_mode == FixedTransponderMode::kCentralised && !estimation.UsesNetworkFilter())
    return Fail(error, "estimation.fixed_transponder_mode", "centralised",
                "needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all); "
                "use distributed");
  return true;
}

}  // namespace ssrbias
