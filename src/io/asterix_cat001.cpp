// CAT001 monoradar target reports (edition 1.4): the plot/track UAP choice by
// I001/020 TYP, the plot items ssrbias uses, and the expansion of I001/141's
// truncated time (see ssrbias/io/asterix.hpp).
#include "asterix_fields.hpp"
#include "asterix_uap.hpp"

#include <cmath>
#include <limits>

namespace ssrbias::io::asterix {

namespace {

/// The last time of day of a day whose truncated time is `truncated_s`: the
/// day's last period is partial (86400 s is 168.75 periods).
double LastOfDay(double truncated_s) {
  const double last_period = kSecondsPerDay - std::fmod(kSecondsPerDay, kTruncatedTimePeriodS);  // 86016
  const double t = last_period + truncated_s;
  return t < kSecondsPerDay ? t : t - kTruncatedTimePeriodS;
}

}  // namespace

double ExpandTruncatedTime(double truncated_s, double reference_s) {
  constexpr double kPeriod = kTruncatedTimePeriodS;
  double ref = std::fmod(reference_s, kSecondsPerDay);
  if (ref < 0) ref += kSecondsPerDay;
  const double base = ref - std::fmod(ref, kPeriod);
  double best = 0.0;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const double b : {base - kPeriod, base, base + kPeriod}) {
    double c = b + truncated_s;
    if (c < 0) c = LastOfDay(truncated_s) - kSecondsPerDay;  // the day before
    if (c >= kSecondsPerDay) c = kSecondsPerDay + truncated_s;  // the day after
    if (std::abs(c - ref) < best_gap) {
      best_gap = std::abs(c - ref);
      best = c;
    }
  }
  if (best < 0) return best + kSecondsPerDay;
  return best >= kSecondsPerDay ? best - kSecondsPerDay : best;
}

namespace detail {
namespace {

Cat001Descriptor Descriptor001(const std::uint8_t* q, std::size_t len) {  // I001/020
  Cat001Descriptor d;
  d.track = (q[0] & 0x80U) != 0;
  d.sim = (q[0] & 0x40U) != 0;
  d.ssrpsr = static_cast<std::uint8_t>((q[0] >> 4) & 3U);
  d.ant2 = (q[0] & 0x08U) != 0;
  d.spi = (q[0] & 0x04U) != 0;
  d.rab = (q[0] & 0x02U) != 0;
  if (len >= 2) {
    d.has_second_octet = true;
    d.tst = (q[1] & 0x80U) != 0;
    d.ds1ds2 = static_cast<std::uint8_t>((q[1] >> 5) & 3U);
    d.me = (q[1] & 0x10U) != 0;
    d.mi = (q[1] & 0x08U) != 0;
  }
  return d;
}

void Item001Plot(int frn, const std::uint8_t* q, std::size_t len, Cat001Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;                  // I001/010
    case 2: r->descriptor = Descriptor001(q, len); break;               // I001/020
    case 3: ReadPolar(q, kRho128Lsb, r); break;                       // I001/040
    case 4: r->mode_3a = Mode3AWithBits(q); break;                      // I001/070
    case 5: ReadModeC(q, r); break;                                   // I001/090
    case 7: r->truncated_time_s = U16(q) * kTodLsb; break;              // I001/141
    default: break;  // I001/130, /050, /120, /131, /080, /100, /060, /030, /150, SP: stepped over
  }
}

void Item001Track(int frn, const std::uint8_t* q, std::size_t len, Cat001Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;     // I001/010
    case 2: r->descriptor = Descriptor001(q, len); break;  // I001/020
    default: break;                                        // a track: passed through, not decoded
  }
}

}  // namespace

const Uap& Cat001UapOf(const std::uint8_t* p, std::size_t n) {
  // I001/010 and /020 are FRN 1 and 2 in both variations: TYP is the first
  // bit of the octet after the FSPEC and, when present, the 2-byte I001/010.
  const Uap& plot = *UapOf(1);
  std::size_t fspec = 0;
  while (fspec < n && fspec < 3 && (p[fspec] & 1U)) ++fspec;
  ++fspec;
  if (fspec > n || !(p[0] & 0x40U)) return plot;  // malformed or no I001/020: the walk reports it
  const std::size_t at = fspec + ((p[0] & 0x80U) ? 2U : 0U);
  return at < n && (p[at] & 0x80U) ? Cat001TrackUap() : plot;
}

bool DecodeCat001(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat001Report* out) {
  if (&uap == &Cat001TrackUap()) return DecodeWith<Item001Track>(uap, p, n, used, fault, out);
  return DecodeWith<Item001Plot>(uap, p, n, used, fault, out);
}

}  // namespace detail
}  // namespace ssrbias::io::asterix
