// Service configuration (docs/design.md "Configuration"): YAML → plain structs.
// LoadConfig throws ConfigError whose what() is one line naming the key, the
// value and the rule it breaks; main() turns it into a message and exit 2.
#pragma once

#include "ssrbias/core/options.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace ssrbias::io {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Projection { kFlat, kWgs84 };

struct SystemConfig {
  Projection projection = Projection::kFlat;
  double origin_lat_deg = 40.0;  ///< wgs84: system-plane tangent point
  double origin_lon_deg = -3.5;
  /// system.origin was written in the file. flat: the geodetic point of the
  /// plane's x = y = 0, so that geodetic inputs (CAT021, the DDS ADS-B topic)
  /// can be placed (oblique stereographic tangent there, as wgs84's plane).
  bool origin_given = false;
  /// wgs84: height used for a plot without Mode C (m above the ellipsoid) when
  /// no track height is known.
  double default_height_m = 6000.0;
};

/// What a daemon serves (docs/design.md "Replay isolation"): live traffic for the
/// tracker, or replayed streams (ssrbias-replay --dds) for a test or a study.
enum class DaemonMode { kLive, kReplay };

/// dds.security (docs/design.md "Configuration"): DDS Security 1.1 with
/// Fast DDS's builtin PKI-DH, Access-Permissions and AES-GCM-GMAC plugins for
/// every participant the program creates. Absent (`enabled` false): no
/// security, as on a closed LAN. Present: all six files are required; paths
/// as written (relative ones are resolved against the config file's
/// directory by ResolveSecurityFiles).
struct DdsSecurityConfig {
  bool enabled = false;
  std::string identity_ca;     ///< CA that signs every participant's certificate (PEM)
  std::string certificate;     ///< this participant's certificate (PEM)
  std::string private_key;     ///< its private key (PEM, unencrypted)
  std::string permissions_ca;  ///< CA that signs the governance and permissions (PEM)
  std::string governance;      ///< domain governance, S/MIME signed by permissions_ca
  std::string permissions;     ///< this participant's permissions, S/MIME signed by permissions_ca
};

struct DdsConfig {
  int domain_id = 0;
  /// live: replayed streams are refused (they would mix test plots into the
  /// live estimates, checkpoint and tracker feed); replay: they are served.
  DaemonMode mode = DaemonMode::kLive;
  /// > 0: the outputs are EXCLUSIVE-ownership writers of this strength (hot
  /// standby: the tracker reads the strongest live daemon); 0: shared.
  int ownership_strength = 0;
  /// The outputs' liveliness lease when ownership_strength > 0: a dead
  /// primary is replaced by the standby within this (wall clock).
  double liveliness_lease_s = 0.5;
  /// Samples each input queue holds (one per radar topic, one for tracks and
  /// control): a flood on one radar cannot fill another's.
  int input_queue_capacity = 32768;
  /// Overload: when the oldest queued plot has waited longer than this
  /// (wall clock), plots are corrected and forwarded but kept out of
  /// estimation (status shed) until the backlog is gone.
  double shed_backlog_s = 0.25;
  /// Fast DDS XML profiles. Empty (the key absent) = DefaultDdsProfilesFile();
  /// a relative path is taken from the config file's directory.
  std::string profiles_file;
  std::string participant_profile = "ssrbias_participant";
  std::string plots_topic_prefix = "ssr/plots/";
  std::string tracks_topic = "tracker/tracks";
  std::string adsb_topic = "ssr/adsb";  ///< AdsbReport, ADS-B ground station (or a bridge) -> daemon
  std::string corrected_topic = "tracker/corrected_plots";
  std::string plot_batches_topic_prefix = "ssr/plot_batches/";        ///< PlotBatch, front-end -> daemon
  std::string corrected_batches_topic = "tracker/corrected_plot_batches";  ///< CorrectedPlotBatch
  std::string bias_topic_prefix = "ssr/bias/";
  std::string status_topic = "ssrbias/status";    ///< ServiceStatus, daemon -> anyone
  std::string control_topic = "ssrbias/control";  ///< StreamControl, replay -> daemon
  DdsSecurityConfig security;
};

struct StateConfig {
  std::string checkpoint;  ///< empty = no checkpoint
};

/// Operations: the metrics / health endpoint.
struct OpsConfig {
  std::string metrics_listen = "127.0.0.1:9464";  ///< host:port of /metrics and /health; "" = off
  double health_input_timeout_s = 30.0;  ///< /health: inputs live while a plot came within this
  double health_block_timeout_s = 0.0;   ///< /health: estimates fresh while a block fired within this; 0 = 3 × block_period_s
};

struct LoggingConfig {
  std::string level = "info";      ///< trace|debug|info|warn|error|critical|off
  double status_period_s = 10.0;   ///< wall-clock period of the daemon status line
};

/// A geodetic position (degrees), NaN when not given.
struct GeodeticPoint {
  double lat_deg = kNaN;
  double lon_deg = kNaN;
};

struct ServiceConfig {
  std::string path;                ///< the file it was loaded from
  SystemConfig system;
  PipelineOptions pipeline;
  /// system.projection wgs84: the lat/lon of each fixed transponder, parallel
  /// to pipeline.network.fixed_transponders (whose x_m, y_m are then 0: the
  /// application fills them with the geo layer, as it does the radars'
  /// x_m, y_m). Empty positions (NaN) in flat mode.
  std::vector<GeodeticPoint> fixed_transponder_geodetic;
  DdsConfig dds;
  StateConfig state;
  OpsConfig ops;
  LoggingConfig logging;
};

/// Loads and validates a config file. Throws ConfigError.
ServiceConfig LoadConfig(const std::string& path);
/// Same from YAML text (path only names the source in messages).
ServiceConfig ParseConfig(const std::string& yaml_text, const std::string& path = "<string>");
/// Writes a config back as YAML (round-trips through ParseConfig). With
/// system.projection wgs84 the fixed transponders' positions are written from
/// fixed_transponder_geodetic (x_m, y_m cannot be turned back into lat/lon
/// here): leave it empty and the file will not load ("nan" positions).
std::string ConfigToYaml(const ServiceConfig& config);

/// Field-by-field equality (NaN equals NaN; `path` is not compared). On a
/// difference, *difference (if given) names the first differing key.
bool SameConfig(const ServiceConfig& a, const ServiceConfig& b, std::string* difference = nullptr);

/// `file` as named in the config: relative paths are taken from the config
/// file's directory (e.g. dds.profiles_file).
std::string ResolveConfigPath(const ServiceConfig& config, const std::string& file);

/// The profile file used when dds.profiles_file is absent: the installed
/// `<sysconfdir>/ssrbias/dds_profiles.xml` (path fixed at build time), or,
/// when that file does not exist — a program run from the build tree before
/// `cmake --install` — the source tree's `config/dds_profiles.xml`.
std::string DefaultDdsProfilesFile();

/// dds.security with every path resolved against the config file's directory.
DdsSecurityConfig ResolveSecurityFiles(const ServiceConfig& config);

/// dds.profiles_file as the DDS layer opens it: DefaultDdsProfilesFile() when
/// absent, else resolved against the config file's directory.
std::string ResolveDdsProfilesFile(const ServiceConfig& config);

/// One of trace|debug|info|warn|error|critical|off (logging.level, --log-level).
bool IsValidLogLevel(const std::string& level);

}  // namespace ssrbias::io
