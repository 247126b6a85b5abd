// Reader of the ADS-B CSV (docs/design.md "Files", `--adsb`): `time_s,mode_s` and the
// position — `x_m,y_m` (system plane) or `lat_deg,lon_deg` (wgs84 mode,
// converted by the caller's geodetic→plane function) — required; `nacp`,
// `nic` optional (other optional columns of docs/design.md are accepted and not used
// yet). A bad line is skipped, counted by reason (ReadStats, as the plot
// reader) and reported "file:line: what"; only an unusable file is fatal.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <functional>
#include <limits>

namespace ssrbias::io {

/// lat, lon (degrees) → system plane; false when the point cannot be placed.
using GeodeticToPlane = std::function<bool(double lat_deg, double lon_deg, Vec2* p)>;

struct AdsbRecord {
  AdsbReport report;
  std::uint64_t line = 0;
  /// The geodetic position when the source gave one (lat_deg,lon_deg files,
  /// CAT021, the DDS topic), NaN otherwise: what a DDS publisher sends.
  double lat_deg = std::numeric_limits<double>::quiet_NaN();
  double lon_deg = std::numeric_limits<double>::quiet_NaN();
  /// Optional extras (CAT021 I021/140, I021/160; the DDS topic), NaN when not
  /// given: geometric height above the WGS-84 ellipsoid and the ground
  /// velocity east/north (true north). Not used by the estimator yet.
  double geo_alt_m = std::numeric_limits<double>::quiet_NaN();
  double east_mps = std::numeric_limits<double>::quiet_NaN();
  double north_mps = std::numeric_limits<double>::quiet_NaN();
};

class AdsbCsvReader {
 public:
  /// Throws IoError when the file is unusable (no header, time_s or mode_s
  /// missing, neither x_m,y_m nor lat_deg,lon_deg; lat/lon without a
  /// to_plane function).
  AdsbCsvReader(CsvLineSource source, GeodeticToPlane to_plane = {});
  void SetIssueCallback(IssueCallback callback) { on_issue_ = std::move(callback); }
  [[nodiscard]] bool Next(AdsbRecord* out);
  [[nodiscard]] const ReadStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& name() const { return source_.name(); }
  [[nodiscard]] const std::string& read_error() const { return source_.error(); }

 private:
  bool ParseLine(std::string_view line, AdsbRecord* out);
  void Skip(LineError reason, const std::string& what);

  CsvLineSource source_;
  GeodeticToPlane to_plane_;
  int time_ = -1, mode_s_ = -1, x_ = -1, y_ = -1, lat_ = -1, lon_ = -1, nacp_ = -1, nic_ = -1;
  std::size_t field_count_ = 0;
  std::vector<std::string_view> fields_;
  ReadStats stats_;
  IssueCallback on_issue_;
};

}  // namespace ssrbias::io
