// The site sections of the configuration: system, radars[] and
// fixed_transponders[] (their key tables and the two lists).
#include "config_table.hpp"

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ssrbias::io::config_detail {
namespace {

KeyInfo MappingInfo(bool required = false) {
  KeyInfo info{"mapping", "its keys below", "", {"5", "[1, 2]"}, {}};
  info.required = required;
  return info;
}

KeyInfo Required(KeyInfo info) {
  info.required = true;
  return info;
}

// An ASTERIX sac or sic (-1 = not configured, not written). Both or neither
// (ParseRadars); the range is Validate()'s.
Key<RadarSite> SourceKey(const fields::Integer<RadarSite>& row) {
  Key<RadarSite> key = CoreKey(row);
  const auto field = row.member;
  const Range range = row.range;
  key.parse = [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
    r->*field = p.Integer(v, k, range, true);  // here: -1 is Validate()'s "not configured"
  };
  key.write = [field](const RadarSite& r, const Context&) {
    return r.*field >= 0 ? std::to_string(r.*field) : std::string();
  };
  key.info.rule += ", both or neither, the pair unique";
  key.info.example = row.key == std::string("sac") ? "17" : "18";
  return key;
}

bool IsValidRadarId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

// -- system --

const Table<SystemConfig>& OriginTable() {
  static const Table<SystemConfig> t = {
      RealKey("lat_deg", &SystemConfig::origin_lat_deg, limits::kLatitudeDeg),
      RealKey("lon_deg", &SystemConfig::origin_lon_deg, limits::kLongitudeDeg),
  };
  return t;
}

const Table<SystemConfig>& SystemTable() {
  static const Table<SystemConfig> t = {
      ChoiceKey<SystemConfig, Projection>("projection", &SystemConfig::projection,
                                          {{"flat", Projection::kFlat}, {"wgs84", Projection::kWgs84}}),
      {"origin",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, SystemConfig* s) {
         p.Map(v, k, Bind(p, OriginTable(), ctx, s));
         s->origin_given = true;
       },
       // Written only when given (always with wgs84, which requires it): a
       // flat config without one stays without one, so that geodetic inputs
       // are refused as they were, not placed at the default origin.
       [](const SystemConfig& s, const Context& ctx) {
         const bool given = s.origin_given || s.projection == Projection::kWgs84;
         return given ? Inline(OriginTable(), s, ctx) : std::string();
       },
       MappingInfo(),
       [](const std::string& prefix, std::vector<ConfigKeyInfo>* out) { ListKeys(OriginTable(), prefix, "", out); }},
      RealKey("default_height_m", &SystemConfig::default_height_m, limits::kDefaultHeightM),
  };
  return t;
}

// -- radars[] --

const Table<RadarSite>& RadarFlatPositionTable() {
  static const Table<RadarSite> t = {
      CoreKey(fields::radar::kX),
      CoreKey(fields::radar::kY),
      NotWith<RadarSite>("lat_deg", "flat", "x_m, y_m"),
      NotWith<RadarSite>("lon_deg", "flat", "x_m, y_m"),
      NotWith<RadarSite>("alt_m", "flat", "x_m, y_m"),
  };
  return t;
}

const Table<RadarSite>& RadarWgs84PositionTable() {
  static const Table<RadarSite> t = {
      RealKey("lat_deg", &RadarSite::lat_deg, limits::kLatitudeDeg),
      RealKey("lon_deg", &RadarSite::lon_deg, limits::kLongitudeDeg),
      RealKey("alt_m", &RadarSite::alt_m, limits::kSiteHeightM),
      NotWith<RadarSite>("x_m", "wgs84", "lat_deg, lon_deg, alt_m"),
      NotWith<RadarSite>("y_m", "wgs84", "lat_deg, lon_deg, alt_m"),
  };
  return t;
}

const Table<RadarSite>& RadarPositionTable(Projection projection) {
  return projection == Projection::kFlat ? RadarFlatPositionTable() : RadarWgs84PositionTable();
}

// The keys a position needs, by projection (the NotWith rows are never required).
std::vector<std::string> RequiredPositionKeys(Projection projection, bool fixed_transponder) {
  if (projection == Projection::kFlat) return {"x_m", "y_m"};
  if (fixed_transponder) return {"lat_deg", "lon_deg"};  // alt_m optional: a monitor's height may be unknown
  return {"lat_deg", "lon_deg", "alt_m"};
}

void RequirePosition(const Parser& p, const std::set<std::string>& seen, const std::string& key, Projection projection,
                     bool fixed_transponder) {
  for (const std::string& name : RequiredPositionKeys(projection, fixed_transponder)) {
    if (seen.count(name) == 0) {
      p.FailKey(key + "." + name, std::string("required with system.projection ") +
                                      (projection == Projection::kFlat ? "flat" : "wgs84"));
    }
  }
}

// A position table's rows for ConfigKeys, the required ones marked.
template <class S>
void DescribePosition(const Table<S>& table, const std::string& prefix, Projection projection, bool fixed_transponder,
                      std::vector<ConfigKeyInfo>* out) {
  const std::size_t first = out->size();
  ListKeys(table, prefix, projection == Projection::kFlat ? "flat" : "wgs84", out);
  const std::vector<std::string> required = RequiredPositionKeys(projection, fixed_transponder);
  for (std::size_t i = first; i < out->size(); ++i) {
    const std::string leaf = (*out)[i].path.substr(prefix.size());
    (*out)[i].required = std::find(required.begin(), required.end(), leaf) != required.end();
  }
}

const Table<RadarSite>& RadarTable() {
  static const Table<RadarSite> t = {
      {"id",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->id = p.String(v, k);
         if (!IsValidRadarId(r->id)) p.Fail(k, v, "must be 1 to 64 characters of A-Z a-z 0-9 _ - .");
       },
       [](const RadarSite& r, const Context&) { return Quoted(r.id); },
       Required(KeyInfo{"string", "1 to 64 characters of A-Z a-z 0-9 _ - ., unique", "\"R9\"", {"\"R 1\"", "[1, 2]"}, {}}),
       {}},
      // ASTERIX data source, both or neither; -1 (not configured) is not written.
      SourceKey(fields::radar::kSac),
      SourceKey(fields::radar::kSic),
      {"position",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, RadarSite* r) {
         const std::set<std::string> seen = p.Map(v, k, Bind(p, RadarPositionTable(ctx.projection), ctx, r));
         RequirePosition(p, seen, k, ctx.projection, false);
       },
       [](const RadarSite& r, const Context& ctx) { return Inline(RadarPositionTable(ctx.projection), r, ctx); },
       MappingInfo(true),
       [](const std::string& prefix, std::vector<ConfigKeyInfo>* out) {
         DescribePosition(RadarFlatPositionTable(), prefix, Projection::kFlat, false, out);
         DescribePosition(RadarWgs84PositionTable(), prefix, Projection::kWgs84, false, out);
       }},
      CoreKey(fields::radar::kSigmaRange),
      // Degrees in the file, radians inside; written so that it reads back to
      // the same bits. Its range is Validate()'s (on the value in degrees).
      {"sigma_azimuth_deg",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->sigma_azimuth_rad = p.Number(v, k) * kDegToRad;
       },
       [](const RadarSite& r, const Context&) { return DegreesFor(r.sigma_azimuth_rad); },
       NumberInfo(limits::kSigmaAzimuthDeg, RadarSite{}.sigma_azimuth_rad * kRadToDeg, false), {}},
      CoreKey(fields::radar::kMaxRange),
      CoreKey(fields::radar::kScanPeriod),
  };
  return t;
}

// -- fixed_transponders[] --

/// A fixed transponder as the file gives it: the core's site, and its lat/lon
/// in wgs84 mode (the plane position is filled by the application).
struct FixedEntry {
  FixedTransponderSite site;
  GeodeticPoint geodetic;
};

KeyInfo IdentityInfo(const std::string& which) {
  KeyInfo info{"string", "", "", {"\"\"", "[1, 2]"}, {}};
  for (const char* other : {"track_id", "mode_s", "mode_3a"}) {
    if (which != other) info.exclusive.emplace_back(other);
  }
  if (which == "track_id") {
    info.rule = "non-empty string";
    info.example = "\"T42\"";
  } else if (which == "mode_s") {
    info.rule = "6 hex digits";
    info.example = "\"ABC123\"";
    info.bad.emplace_back("\"3C0F0\"");
  } else {
    info.rule = "4 octal digits";
    info.example = "\"1234\"";
    info.bad.emplace_back("\"7778\"");
  }
  info.rule += "; one of track_id, mode_s, mode_3a, the identity unique";
  return info;
}

// track_id | mode_s | mode_3a: exactly one, stored as the identity the plot
// reader builds ("mode_s:3C0F01"), written back to the key it came from.
Key<FixedEntry> IdentityKey(const char* name) {
  const std::string which = name;
  const std::string prefix = which == "track_id" ? "track:" : which + ":";
  return {name,
          [which](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            if (!f->site.identity.empty()) {
              const std::string& id = f->site.identity;
              const std::string also = id.rfind("track:", 0) == 0 ? "track_id" : id.substr(0, id.find(':'));
              p.FailKey(k, "give one of track_id, mode_s, mode_3a (also " + also + ")");
            }
            const std::string text = p.NonEmptyString(v, k);
            if (which == "mode_s" && !IsHexDigits(text, 6)) p.Fail(k, v, "must be 6 hex digits");
            if (which == "mode_3a" && !IsOctalDigits(text, 4)) p.Fail(k, v, "must be 4 octal digits");
            f->site.identity = which == "track_id" ? AircraftIdentity(text, {}, {})
                               : which == "mode_s" ? AircraftIdentity({}, text, {})
                                                   : AircraftIdentity({}, {}, text);
          },
          [prefix](const FixedEntry& f, const Context&) {
            const std::string& id = f.site.identity;
            return id.rfind(prefix, 0) == 0 ? Quoted(id.substr(prefix.size())) : std::string();
          },
          IdentityInfo(which), {}};
}

// Optional height: NaN (unknown) is not written.
Key<FixedEntry> HeightKey(const char* name) {
  return {name,
          [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->site.height_m = p.Real(v, k, limits::kSiteHeightM);
          },
          [](const FixedEntry& f, const Context&) {
            return std::isfinite(f.site.height_m) ? Num(f.site.height_m) : std::string();
          },
          NumberInfo(limits::kSiteHeightM, kNaN, false), {}};
}

// A core option of the site (its range is Validate()'s).
Key<FixedEntry> SiteKey(const fields::Real<FixedTransponderSite>& row) {
  const auto field = row.member;
  return {row.key,
          [field](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->site.*field = p.Number(v, k);
          },
          [field](const FixedEntry& f, const Context&) { return Num(f.site.*field); },
          NumberInfo(row.range, FixedTransponderSite{}.*field, false), {}};
}

Key<FixedEntry> GeodeticKey(const char* name, double GeodeticPoint::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->geodetic.*field = p.Real(v, k, range);
          },
          [field](const FixedEntry& f, const Context&) { return Num(f.geodetic.*field); },
          NumberInfo(range, kNaN, false), {}};
}

const Table<FixedEntry>& FixedPositionTable(Projection projection) {
  static const Table<FixedEntry> flat = {
      SiteKey(fields::fixed::kX),
      SiteKey(fields::fixed::kY),
      HeightKey("height_m"),
  };
  static const Table<FixedEntry> wgs84 = {
      GeodeticKey("lat_deg", &GeodeticPoint::lat_deg, limits::kLatitudeDeg),
      GeodeticKey("lon_deg", &GeodeticPoint::lon_deg, limits::kLongitudeDeg),
      HeightKey("alt_m"),
  };
  return projection == Projection::kFlat ? flat : wgs84;
}

const Table<FixedEntry>& FixedTable() {
  static const Table<FixedEntry> t = {
      {"id",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
         f->site.id = p.NonEmptyString(v, k);
       },
       [](const FixedEntry& f, const Context&) { return Quoted(f.site.id); },
       Required(KeyInfo{"string", "non-empty string, unique", "\"P9\"", {"\"\"", "[1, 2]"}, {}}), {}},
      IdentityKey("track_id"),
      IdentityKey("mode_s"),
      IdentityKey("mode_3a"),
      {"position",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, FixedEntry* f) {
         const std::set<std::string> seen = p.Map(v, k, Bind(p, FixedPositionTable(ctx.projection), ctx, f));
         RequirePosition(p, seen, k, ctx.projection, true);
       },
       [](const FixedEntry& f, const Context& ctx) { return Inline(FixedPositionTable(ctx.projection), f, ctx); },
       MappingInfo(true),
       [](const std::string& prefix, std::vector<ConfigKeyInfo>* out) {
         DescribePosition(FixedPositionTable(Projection::kFlat), prefix, Projection::kFlat, true, out);
         DescribePosition(FixedPositionTable(Projection::kWgs84), prefix, Projection::kWgs84, true, out);
       }},
      SiteKey(fields::fixed::kDelay),
      SiteKey(fields::fixed::kSigmaDelay),
      SiteKey(fields::fixed::kSigmaPosition),
  };
  return t;
}

void ParseRadars(const Parser& p, const YAML::Node& node, const Context& ctx, std::vector<RadarSite>* radars) {
  if (!node.IsSequence()) p.Fail("radars", node, "must be a list of radars");
  if (node.size() == 0) p.Fail("radars", node, "must list at least one radar");
  std::map<std::string, std::size_t> ids;
  std::map<std::pair<int, int>, std::size_t> sources;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "radars[" + std::to_string(i) + "]";
    RadarSite r;
    const std::set<std::string> seen = p.Map(node[i], prefix, Bind(p, RadarTable(), ctx, &r));
    if (!node[i].IsMap()) p.Fail(prefix, node[i], "must be a mapping");
    if (seen.count("id") == 0) p.FailKey(prefix + ".id", "required");
    if (seen.count("position") == 0) {
      p.FailKey(prefix + ".position", ctx.projection == Projection::kFlat
                                          ? "required ({x_m, y_m} with system.projection flat)"
                                          : "required ({lat_deg, lon_deg, alt_m} with system.projection wgs84)");
    }
    // ASTERIX identifies a source by the pair: half of it is a mistake.
    const bool has_sac = seen.count("sac") > 0;
    if (has_sac != (seen.count("sic") > 0)) {
      p.FailKey(prefix + (has_sac ? ".sic" : ".sac"), std::string("required when ") + (has_sac ? "sac" : "sic") + " is given");
    }
    if (const auto [it, fresh] = ids.emplace(r.id, i); !fresh) {
      p.Fail(prefix + ".id", node[i]["id"], "duplicate radar id (also radars[" + std::to_string(it->second) + "])");
    }
    if (r.sac >= 0) {
      if (const auto [it, fresh] = sources.emplace(std::make_pair(r.sac, r.sic), i); !fresh) {
        p.FailKey(prefix + ".sac/sic = " + std::to_string(r.sac) + "/" + std::to_string(r.sic),
                  "duplicate ASTERIX data source (also radars[" + std::to_string(it->second) + "])");
      }
    }
    radars->push_back(std::move(r));
  }
}

// Fixed transponders (site monitors): a surveyed position and the identity
// their plots carry, given as exactly one of track_id, mode_s, mode_3a.
void ParseFixedTransponders(const Parser& p, const YAML::Node& node, const Context& ctx,
                            std::vector<FixedTransponderSite>* sites, std::vector<GeodeticPoint>* geodetic) {
  if (node.IsNull()) return;
  if (!node.IsSequence()) p.Fail("fixed_transponders", node, "must be a list");
  std::map<std::string, std::size_t> ids;
  std::map<std::string, std::size_t> identities;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "fixed_transponders[" + std::to_string(i) + "]";
    FixedEntry f;
    const std::set<std::string> seen = p.Map(node[i], prefix, Bind(p, FixedTable(), ctx, &f));
    if (!node[i].IsMap()) p.Fail(prefix, node[i], "must be a mapping");
    if (seen.count("id") == 0) p.FailKey(prefix + ".id", "required");
    std::string identity_key;
    for (const char* k : {"track_id", "mode_s", "mode_3a"}) {
      if (seen.count(k) > 0) identity_key = k;
    }
    if (identity_key.empty()) p.FailKey(prefix, "needs the identity of its plots: one of track_id, mode_s, mode_3a");
    if (seen.count("position") == 0) p.FailKey(prefix + ".position", "required");
    if (const auto [it, fresh] = ids.emplace(f.site.id, i); !fresh) {
      p.Fail(prefix + ".id", node[i]["id"], "duplicate fixed transponder id (also fixed_transponders[" +
                                               std::to_string(it->second) + "])");
    }
    if (const auto [it, fresh] = identities.emplace(f.site.identity, i); !fresh) {
      p.Fail(prefix + "." + identity_key, node[i][identity_key],
             "duplicate fixed transponder identity (also fixed_transponders[" + std::to_string(it->second) + "])");
    }
    sites->push_back(std::move(f.site));
    geodetic->push_back(f.geodetic);
  }
}

// The i-th fixed transponder as a table row (its lat/lon when known).
FixedEntry FixedEntryOf(const ServiceConfig& c, std::size_t i) {
  FixedEntry f;
  f.site = c.pipeline.network.fixed_transponders[i];
  if (i < c.fixed_transponder_geodetic.size()) f.geodetic = c.fixed_transponder_geodetic[i];
  return f;
}

// The first difference of two lists of table rows, as "<name>[i].<key>: a != b".
template <class S, class Entry>
void CompareList(const std::string& name, const Table<S>& table, std::size_t na, std::size_t nb, Entry entry_a,
                 Entry entry_b, const Context& ctx, std::string* diff) {
  if (!diff->empty()) return;
  if (na != nb) {
    *diff = name + " (count): " + std::to_string(na) + " != " + std::to_string(nb);
    return;
  }
  for (std::size_t i = 0; i < na && diff->empty(); ++i) {
    Compare(table, entry_a(i), entry_b(i), ctx, name + "[" + std::to_string(i) + "].", diff);
  }
}

Section SystemSection() {
  Section s = MappingSection("system", &SystemTable, [](auto& c) -> auto& { return c.system; });
  const auto parse = s.parse;
  s.parse = [parse](const Parser& p, const YAML::Node& v, Context* ctx, ServiceConfig* c) {
    parse(p, v, ctx, c);
    ctx->projection = c->system.projection;  // the sites below are read by it
  };
  return s;
}

Section RadarsSection() {
  return {"radars",
          [](const Parser& p, const YAML::Node& v, Context* ctx, ServiceConfig* c) {
            ParseRadars(p, v, *ctx, &c->pipeline.network.radars);
          },
          [](std::ostringstream* y, const ServiceConfig& c, const Context& ctx) {
            *y << "radars:\n";
            for (const RadarSite& r : c.pipeline.network.radars) WriteBlock(y, RadarTable(), r, ctx, "    ", "  - ");
          },
          [](const ServiceConfig& a, const ServiceConfig& b, const Context& ctx, std::string* diff) {
            const auto& ra = a.pipeline.network.radars;
            const auto& rb = b.pipeline.network.radars;
            const auto at = [](const std::vector<RadarSite>& v) { return [&v](std::size_t i) -> const RadarSite& { return v[i]; }; };
            CompareList("radars", RadarTable(), ra.size(), rb.size(), at(ra), at(rb), ctx, diff);
          },
          [](std::vector<ConfigKeyInfo>* out) { ListKeys(RadarTable(), "radars[].", "", out); },
          "required (a list of at least one radar)"};
}

Section FixedTranspondersSection() {
  return {"fixed_transponders",
          [](const Parser& p, const YAML::Node& v, Context* ctx, ServiceConfig* c) {
            ParseFixedTransponders(p, v, *ctx, &c->pipeline.network.fixed_transponders, &c->fixed_transponder_geodetic);
          },
          [](std::ostringstream* y, const ServiceConfig& c, const Context& ctx) {
            const std::size_t n = c.pipeline.network.fixed_transponders.size();
            if (n > 0) *y << "fixed_transponders:\n";
            for (std::size_t i = 0; i < n; ++i) WriteBlock(y, FixedTable(), FixedEntryOf(c, i), ctx, "    ", "  - ");
          },
          [](const ServiceConfig& a, const ServiceConfig& b, const Context& ctx, std::string* diff) {
            const auto at = [](const ServiceConfig& c) { return [&c](std::size_t i) { return FixedEntryOf(c, i); }; };
            CompareList("fixed_transponders", FixedTable(), a.pipeline.network.fixed_transponders.size(),
                        b.pipeline.network.fixed_transponders.size(), at(a), at(b), ctx, diff);
          },
          [](std::vector<ConfigKeyInfo>* out) { ListKeys(FixedTable(), "fixed_transponders[].", "", out); },
          ""};
}

}  // namespace

std::vector<Section> SiteSections() { return {SystemSection(), RadarsSection(), FixedTranspondersSection()}; }

}  // namespace ssrbias::io::config_detail
