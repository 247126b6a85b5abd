// Conversions between the DDS types (idl/ssrbias_msgs.idl, generated) and the
// core types. Units: the wire carries degrees, the core radians; everything
// else is the same number. Identities travel as text (track_id, mode_s,
// mode_3a) and are interned on the processing thread, the one that owns the
// AircraftRegistry (docs/design.md: track_id, else mode_s, else mode_3a).
//
// Azimuths: deg → rad is `deg * kDegToRad`, the same expression as the CSV
// reader, so a plot replayed over DDS reaches the core with the same bits as
// the offline replay when the replay sends the degrees it read.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/io/adsb_csv.hpp"

#include "ssrbias_msgs.h"

#include <string>
#include <string_view>

namespace ssrbias::dds {

/// The identity columns of a plot or track as text ("" = absent).
struct Identity {
  std::string track_id;
  std::string mode_s;
  std::string mode_3a;
};

/// Why a DDS sample could not be mapped to the core (counted by the daemon).
enum class EdgeError : int {
  kNone = 0,
  kUnknownRadar,    ///< radar id not configured
  kRadarMismatch,   ///< the sample's radar differs from its topic's
  kFieldTooLong,    ///< a string does not fit its IDL bound (sender side)
  kCount
};
const char* ToString(EdgeError e);

// ---- Plot ------------------------------------------------------------------

/// Core plot (+ its radar id and identity text) → wire. kFieldTooLong when a
/// string exceeds its bound (fixed_string would silently truncate it).
/// `azimuth_deg`: the degrees as read, when known (NaN: from plot.azimuth_rad).
EdgeError ToMsg(const Plot& plot, std::string_view radar_id, const Identity& identity,
                msg::Plot* out, double azimuth_deg = kNaN);

/// Wire → core. `topic_radar` is the radar of the topic the sample came on
/// (-1: take it from the sample's radar field). Interns the identity.
/// Numbers are not checked here: the Pipeline refuses NaN / out-of-range
/// values with its own counted Reject reasons, as offline.
EdgeError FromMsg(const msg::Plot& in, RadarIndex topic_radar, const NetworkOptions& network,
                  AircraftRegistry* aircraft, Plot* out);

/// Identity text of a wire plot / track.
Identity IdentityOf(const msg::Plot& in);
Identity IdentityOf(const msg::TrackState& in);
/// Interned identity string ("track:1234", ...), empty when none.
std::string IdentityString(const Identity& id);
/// The wire identity of a track a reader interned in `aircraft`: its interned
/// name as the bare value ("track:<id>" from a CSV or a CAT062 with I062/040;
/// "mode_s:<hex>" / "mode_3a:<oct>" for a track without a number), with the
/// address and code the tracker gives it besides, so that the daemon links it
/// to plots that carry only those (core/track_links.hpp). The replay and the
/// ASTERIX bridge publish their tracks with it.
Identity TrackIdentity(const AircraftRegistry& aircraft, const TrackState& track);

// ---- TrackState ------------------------------------------------------------

EdgeError ToMsg(const TrackState& track, const Identity& identity, msg::TrackState* out,
                double x_m = kNaN, double y_m = kNaN);
/// Wire → core; interns the identity (an empty identity gives kNoAircraft,
/// which the Pipeline counts as a rejected track).
void FromMsg(const msg::TrackState& in, AircraftRegistry* aircraft, TrackState* out);

// ---- AdsbReport ---------------------------------------------------------------

/// Why an AdsbReport sample is refused at the edge (counted and logged by the
/// daemon; never reaches the core).
enum class AdsbEdgeError : int {
  kNone = 0,
  kNotFinite,       ///< time, latitude or longitude NaN/inf
  kLatLonRange,     ///< |lat| > 90 or |lon| > 180
  kAddress,         ///< address 0 or beyond 24 bits
  kQualityRange,    ///< nacp or nic outside [-1, 11]
  kExtraNotFinite,  ///< geo_alt_m / east_mps / north_mps infinite (NaN = absent is fine)
  kNotPlaced,       ///< the daemon's geodetic → plane function refused the position (or there is none)
  kCount
};
const char* ToString(AdsbEdgeError e);

/// ADS-B record (io/adsb_csv.hpp: geodetic position in lat_deg/lon_deg) → wire.
/// kLatLonRange when the record has no geodetic position (a plane-only report:
/// the caller converts it first).
AdsbEdgeError ToMsg(const io::AdsbRecord& record, msg::AdsbReport* out);
/// Wire → core report, checked (AdsbEdgeError), placed on the system plane by
/// `to_plane` (empty: kNotPlaced). *extras (optional) gets the record.
AdsbEdgeError FromMsg(const msg::AdsbReport& in, const io::GeodeticToPlane& to_plane, AdsbReport* out,
                      io::AdsbRecord* extras = nullptr);

// ---- AdsbRadarStatus (ServiceStatus.adsb_radars) ----------------------------

void ToMsg(const AdsbRadarEstimate& e, msg::AdsbRadarStatus* out);
[[nodiscard]] AdsbRadarEstimate FromMsg(const msg::AdsbRadarStatus& in);

// ---- CorrectedPlot -----------------------------------------------------------

/// Core corrected plot → wire; `input` is the plot as received (forwarded unchanged).
void ToMsg(const CorrectedPlot& corrected, const msg::Plot& input, msg::CorrectedPlot* out);
/// Wire → core (the recorder side).
EdgeError FromMsg(const msg::CorrectedPlot& in, const NetworkOptions& network,
                  AircraftRegistry* aircraft, CorrectedPlot* out);

// ---- BiasEstimate ------------------------------------------------------------

/// Internal covariance (m, –, rad) ↔ interface covariance (m, –, deg), row-major.
void CovarianceToWire(const Mat3& internal, std::array<double, 9>* wire);
Mat3 CovarianceFromWire(const std::array<double, 9>& wire);

msg::EstimateStatus ToMsg(EstimateStatus s);
EstimateStatus FromMsg(msg::EstimateStatus s);

void ToMsg(const RadarEstimate& estimate, std::string_view radar_id, std::int64_t block,
           TimeS time_s, msg::BiasEstimate* out);
/// Wire → core estimate; block and time in *block / *time_s when not null.
RadarEstimate FromMsg(const msg::BiasEstimate& in, std::int64_t* block = nullptr,
                      TimeS* time_s = nullptr);

}  // namespace ssrbias::dds
