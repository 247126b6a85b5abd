// The option sections of the configuration: estimation, transponder, adsb
// (the core's options), dds, state, ops and logging (the service's).
#include "config_table.hpp"

#include "ssrbias/io/listen_address.hpp"

namespace ssrbias::io::config_detail {
namespace {

const Table<EstimationOptions>& EstimationTable() {
  using E = EstimationOptions;
  static const Table<E> t = {
      CoreKey(fields::estimation::kBlockPeriod),
      ChoiceKey<E, Estimator>("estimator", &E::estimator,
                              {{"lse", Estimator::kLse}, {"mse", Estimator::kMse}, {"ekf", Estimator::kEkf}}),
      CoreKey(fields::estimation::kScheme),
      ChoiceKey<E, Combination>("combination", &E::combination,
                                {{"mean", Combination::kMean}, {"bayes", Combination::kBayes}}),
      ChoiceKey<E, PairSelection>("pairs", &E::pairs,
                                  {{"all", PairSelection::kAll},
                                   {"disjoint", PairSelection::kDisjoint},
                                   {"adjacent", PairSelection::kAdjacent}}),
      ChoiceKey<E, Coupling>("coupling", &E::coupling,
                             {{"auto", Coupling::kAuto}, {"network", Coupling::kNetwork}, {"pair", Coupling::kPair}}),
      CoreKey(fields::estimation::kPairMaxGap),
      CoreKey(fields::estimation::kGateChi2),
      CoreKey(fields::estimation::kMinPairs),
      CoreKey(fields::estimation::kMaxCondition),
      CoreKey(fields::estimation::kTrackVelocitySigma),
      CoreKey(fields::estimation::kManoeuvreSigma),
      ChoiceKey<E, OwnKinematics>("own_kinematics", &E::own_kinematics,
                                  {{"imm", OwnKinematics::kImm}, {"cv", OwnKinematics::kCv}}),
      BoolKey("manoeuvre_exclusion", &E::manoeuvre_exclusion),
      BoolKey("transponder_nuisance", &E::transponder_nuisance),
      CoreKey(fields::estimation::kTransponderPriorSigma),
      BoolKey("time_bias", &E::time_bias),
      CoreKey(fields::estimation::kTimeBiasPriorSigma),
      CoreKey(fields::estimation::kPriorRangeBias),
      CoreKey(fields::estimation::kPriorRangeGain),
      CoreKey(fields::estimation::kPriorAzimuth),
      CoreKey(fields::estimation::kNoiseRangeBias),
      CoreKey(fields::estimation::kNoiseRangeGain),
      CoreKey(fields::estimation::kNoiseAzimuth),
      CoreKey(fields::estimation::kPlantRangeBias),
      CoreKey(fields::estimation::kPlantRangeGain),
      CoreKey(fields::estimation::kPlantAzimuth),
      CoreKey(fields::estimation::kBootstrap),
      CoreKey(fields::estimation::kAircraftTimeout),
      CoreKey(fields::estimation::kStaleAfter),
      CoreKey(fields::estimation::kClockWindow),
      CoreKey(fields::estimation::kLateTolerance),
      ChoiceKey<E, FixedTransponderMode>(
          "fixed_transponder_mode", &E::fixed_transponder_mode,
          {{"centralised", FixedTransponderMode::kCentralised}, {"distributed", FixedTransponderMode::kDistributed}}),
      CoreKey(fields::estimation::kFixedGainSigma),
      CoreKey(fields::estimation::kPlotCheckChi2),
      CoreKey(fields::estimation::kPlotCheckFloor),
      BoolKey("one_plot_per_scan", &E::one_plot_per_scan),
      BoolKey("identity_check", &E::identity_check),
      CoreKey(fields::estimation::kIdentityWindow),
      ChoiceKey<E, E::RobustLoss>("robust_loss", &E::robust_loss,
                                  {{"none", E::RobustLoss::kNone}, {"huber", E::RobustLoss::kHuber}}),
      CoreKey(fields::estimation::kHuberK),
      BoolKey("jump_detection", &E::jump_detection),
      CoreKey(fields::estimation::kJumpThreshold),
      CoreKey(fields::estimation::kJumpInflation),
      BoolKey("jump_sized", &E::jump_sized),
      CoreKey(fields::estimation::kConsistencyBlocks),
  };
  return t;
}

// adsb: ADS-B as a reference (core/adsb.hpp, adsb_stage.hpp).
const Table<AdsbOptions>& AdsbTable() {
  using A = AdsbOptions;
  static const Table<A> t = {
      BoolKey("enabled", &A::enabled),
      CoreKey(fields::adsb::kMinNacp),
      CoreKey(fields::adsb::kMinNic),
      CoreKey(fields::adsb::kAssumedNacp),
      CoreKey(fields::adsb::kMaxGap),
      CoreKey(fields::adsb::kBadChi2),
      CoreKey(fields::adsb::kBadMinPlots),
      CoreKey(fields::adsb::kBadDelaySigmas),
      BoolKey("in_filter", &A::in_filter),
      CoreKey(fields::adsb::kJudgeWindow),
      CoreKey(fields::adsb::kErrorTau),
  };
  return t;
}

const Table<TransponderOptions>& TransponderTable() {
  using T = TransponderOptions;
  static const Table<T> t = {
      BoolKey("enabled", &T::enabled),
      CoreKey(fields::transponder::kPriorSigma),
      CoreKey(fields::transponder::kApplyBelow),
  };
  return t;
}

// -- dds, state, ops, logging: the service's keys, their ranges stated here --

// Fast DDS maps a domain to UDP ports; 232 is the largest that fits.
constexpr Range kDomainId{0.0, 232.0};
constexpr Range kOwnershipStrength{0.0, 1e9};
// Below 50 ms the liveliness assertions themselves become a load.
constexpr Range kLivelinessLeaseS{0.05, 3600.0};
constexpr Range kInputQueueCapacity{16.0, 16777216.0};
constexpr Range kShedBacklogS{0.001, 3600.0};
constexpr Range kHealthInputTimeoutS{0.1, 86400.0};
constexpr Range kHealthBlockTimeoutS{0.0, 86400.0};  ///< 0 = 3 × estimation.block_period_s
constexpr Range kStatusPeriodS{0.1, 86400.0};

// dds.security: a mapping of six file paths, all required when the block is
// present (a half-configured security is refused, never silently off).
const Table<DdsSecurityConfig>& SecurityTable() {
  using S = DdsSecurityConfig;
  static const Table<S> t = {
      StringKey("identity_ca", &S::identity_ca, true),
      StringKey("certificate", &S::certificate, true),
      StringKey("private_key", &S::private_key, true),
      StringKey("permissions_ca", &S::permissions_ca, true),
      StringKey("governance", &S::governance, true),
      StringKey("permissions", &S::permissions, true),
  };
  return t;
}

const Table<DdsConfig>& DdsTable() {
  using D = DdsConfig;
  static const Table<D> t = {
      IntKey("domain_id", &D::domain_id, kDomainId),
      ChoiceKey<D, DaemonMode>("mode", &D::mode, {{"live", DaemonMode::kLive}, {"replay", DaemonMode::kReplay}}),
      IntKey("ownership_strength", &D::ownership_strength, kOwnershipStrength),
      RealKey("liveliness_lease_s", &D::liveliness_lease_s, kLivelinessLeaseS),
      IntKey("input_queue_capacity", &D::input_queue_capacity, kInputQueueCapacity),
      RealKey("shed_backlog_s", &D::shed_backlog_s, kShedBacklogS),
      // Absent = the installed profile (DefaultDdsProfilesFile); "" is refused.
      StringKey("profiles_file", &D::profiles_file, true),
      StringKey("participant_profile", &D::participant_profile, true),
      // A topic prefix may be "": written as "" so that it does not fall back to the default.
      StringKey("plots_topic_prefix", &D::plots_topic_prefix, false),
      StringKey("tracks_topic", &D::tracks_topic, true),
      StringKey("adsb_topic", &D::adsb_topic, true),
      StringKey("corrected_topic", &D::corrected_topic, true),
      StringKey("plot_batches_topic_prefix", &D::plot_batches_topic_prefix, true),
      StringKey("corrected_batches_topic", &D::corrected_batches_topic, true),
      StringKey("bias_topic_prefix", &D::bias_topic_prefix, false),
      StringKey("status_topic", &D::status_topic, true),
      StringKey("control_topic", &D::control_topic, true),
      {"security",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, D* d) {
         if (!v.IsMap()) p.Fail(k, v, "must be a mapping of identity_ca, certificate, private_key, "
                                      "permissions_ca, governance, permissions");
         d->security = DdsSecurityConfig{};
         const std::set<std::string> seen = p.Map(v, k, Bind(p, SecurityTable(), ctx, &d->security));
         for (const Key<DdsSecurityConfig>& key : SecurityTable()) {
           if (seen.count(key.name) == 0) p.FailKey(k + "." + key.name, "required when dds.security is given");
         }
         d->security.enabled = true;
       },
       [](const D& d, const Context& ctx) {
         return d.security.enabled ? Inline(SecurityTable(), d.security, ctx) : std::string();
       },
       KeyInfo{"mapping", "all six files, or the key absent (no security)", "", {"5", "{identity_ca: a.pem}"}, {}},
       [](const std::string& prefix, std::vector<ConfigKeyInfo>* out) { ListKeys(SecurityTable(), prefix, "", out); }},
  };
  return t;
}

const Table<OpsConfig>& OpsTable() {
  static const Table<OpsConfig> t = {
      // "host:port" of the HTTP endpoint (/metrics, /health); "" = off.
      {"metrics_listen",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, OpsConfig* o) {
         o->metrics_listen = v.IsNull() ? std::string() : p.String(v, k);
         std::string host, error;
         int port = 0;
         if (!o->metrics_listen.empty() && !ParseListenAddress(o->metrics_listen, &host, &port, &error))
           p.Fail(k, v, error);
       },
       [](const OpsConfig& o, const Context&) { return Quoted(o.metrics_listen); },
       KeyInfo{"string", "host:port, or \"\" (off)", "\"0.0.0.0:9100\"", {"9464", "\"host:99999\"", "[1, 2]"}, {}},
       {}},
      RealKey("health_input_timeout_s", &OpsConfig::health_input_timeout_s, kHealthInputTimeoutS),
      RealKey("health_block_timeout_s", &OpsConfig::health_block_timeout_s, kHealthBlockTimeoutS),
  };
  return t;
}

const Table<StateConfig>& StateTable() {
  static const Table<StateConfig> t = {
      {"checkpoint",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, StateConfig* s) {
         s->checkpoint = v.IsNull() ? std::string() : p.String(v, k);  // empty = no checkpoint
       },
       [](const StateConfig& s, const Context&) { return s.checkpoint.empty() ? std::string() : Quoted(s.checkpoint); },
       KeyInfo{"string", "file path; empty = no checkpoint", "\"state/ckpt.bin\"", {"[1, 2]"}, {}}, {}},
  };
  return t;
}

const Table<LoggingConfig>& LoggingTable() {
  static const Table<LoggingConfig> t = {
      {"level",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, LoggingConfig* l) {
         l->level = p.String(v, k);
         if (!IsValidLogLevel(l->level)) p.Fail(k, v, "must be one of trace|debug|info|warn|error|critical|off");
       },
       [](const LoggingConfig& l, const Context&) { return l.level; },
       KeyInfo{"choice", "trace|debug|info|warn|error|critical|off", "debug", {"verbose", "[1, 2]"}, {}}, {}},
      RealKey("status_period_s", &LoggingConfig::status_period_s, kStatusPeriodS),
  };
  return t;
}

}  // namespace

std::vector<Section> OptionSections() {
  return {
      MappingSection("estimation", &EstimationTable, [](auto& c) -> auto& { return c.pipeline.estimation; }),
      MappingSection("transponder", &TransponderTable, [](auto& c) -> auto& { return c.pipeline.transponder; }),
      MappingSection("adsb", &AdsbTable, [](auto& c) -> auto& { return c.pipeline.adsb; }),
      MappingSection("dds", &DdsTable, [](auto& c) -> auto& { return c.dds; }),
      MappingSection("state", &StateTable, [](auto& c) -> auto& { return c.state; }),
      MappingSection("ops", &OpsTable, [](auto& c) -> auto& { return c.ops; }),
      MappingSection("logging", &LoggingTable, [](auto& c) -> auto& { return c.logging; }),
  };
}

}  // namespace ssrbias::io::config_detail
