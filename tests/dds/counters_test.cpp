// The counter tables (core/counters.hpp, ops/service_counters.hpp) against
// every surface generated from them: each counter is set to a value no other
// counter has, then the summary JSON, the /metrics text, the ServiceStatus
// message and the status line are rendered and parsed back, and each entry
// must be found under its own name with its own value.
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/status_counters.hpp"
#include "ssrbias/io/summary.hpp"
#include "ssrbias/ops/metrics.hpp"
#include "ssrbias/ops/service_counters.hpp"

#include "two_radars.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace ssrbias {
namespace {

using ops::ServiceCounter;

// Distinct values: counter i of the pipeline table, reason r, service counter i.
std::int64_t PipelineValue(std::size_t i) { return 1000 + 37 * static_cast<std::int64_t>(i); }
std::int64_t ReasonValue(int r) { return 3 + 5 * r; }
std::int64_t ServiceValue(std::size_t i) { return 50000 + 41 * static_cast<std::int64_t>(i); }

Counters Distinct() {
  Counters c;
  for (std::size_t i = 0; i < kCounterCount; ++i) c.*kCounterTable[i].member = PipelineValue(i);
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) c.rejected[static_cast<std::size_t>(r)] = ReasonValue(r);
  return c;
}

std::int64_t RejectedSum() {
  std::int64_t n = 0;
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) n += ReasonValue(r);
  return n;
}

ops::ServiceCounterValues DistinctService() {
  ops::ServiceCounterValues v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = ServiceValue(i);
  return v;
}

ops::MetricsOptions TwoRadars() {
  ops::MetricsOptions o;
  o.radars = {"R1", "R2"};
  o.reject_reasons = {"not_finite"};
  return o;
}

// "name value" sample lines (no labels) → value; "# HELP name text" → text.
struct Exposition {
  std::map<std::string, double> samples;
  std::map<std::string, std::string> help;
  std::multiset<std::string> families;  // every "# TYPE" name, to find a family declared twice
};

Exposition Parse(const std::string& text) {
  Exposition e;
  std::istringstream in(text);
  std::string line;
  const std::regex sample(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*) (\S+)$)");
  const std::regex help(R"(^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) (.*)$)");
  const std::regex type(R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) \S+$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, help)) {
      e.help[m[1]] = m[2];
    } else if (std::regex_match(line, m, type)) {
      e.families.insert(m[1]);
    } else if (std::regex_match(line, m, sample)) {
      e.samples[m[1]] = std::strtod(m[2].str().c_str(), nullptr);
    }
  }
  return e;
}

TEST(CounterTable, EntriesAreWellFormedAndUnique) {
  std::set<std::string> names, keys, metrics;
  const std::regex metric(R"(^ssrbias_[a-z0-9_]+_total$)");
  for (const CounterInfo& k : kCounterTable) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name;
    EXPECT_TRUE(keys.insert(k.summary_key).second) << k.summary_key;
    EXPECT_TRUE(metrics.insert(k.metric).second) << k.metric;
    EXPECT_TRUE(std::regex_match(std::string(k.metric), metric)) << k.metric;
    EXPECT_NE(std::string(k.unit), "") << k.name;
    EXPECT_EQ(std::string(k.help).back(), '.') << k.name;
    EXPECT_EQ(CounterIndex(k.member), static_cast<std::size_t>(&k - kCounterTable));
  }
  for (const ops::ServiceCounterInfo& k : ops::kServiceCounterTable) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name;  // one ServiceStatus field each
    EXPECT_TRUE(metrics.insert(k.metric).second) << k.metric;
    EXPECT_TRUE(std::regex_match(std::string(k.metric), metric)) << k.metric;
    EXPECT_NE(std::string(k.unit), "") << k.name;
    EXPECT_EQ(std::string(k.help).back(), '.') << k.name;
  }
  // The summary's two keys outside the table.
  EXPECT_EQ(keys.count("rejected"), 0u);
  EXPECT_EQ(keys.count("rejected_by_reason"), 0u);
}

TEST(CounterTable, EveryCounterIsInTheSummaryJsonWithItsValue) {
  io::Summary s;
  s.counters = Distinct();
  const auto j = nlohmann::json::parse(io::SummaryToJson(s));
  const auto& counts = j.at("counts");
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    ASSERT_TRUE(counts.contains(kCounterTable[i].summary_key)) << kCounterTable[i].name;
    EXPECT_EQ(counts.at(kCounterTable[i].summary_key).get<std::int64_t>(), PipelineValue(i)) << kCounterTable[i].name;
  }
  EXPECT_EQ(counts.at("rejected").get<std::int64_t>(), RejectedSum());
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) {
    EXPECT_EQ(counts.at("rejected_by_reason").at(ToString(static_cast<Reject>(r))).get<std::int64_t>(), ReasonValue(r));
  }
  EXPECT_EQ(counts.size(), kCounterCount + 2) << "a count outside the table";
}

TEST(CounterTable, ReaderSkipsAddToTheirCountsInTheSummary) {
  io::Summary s;
  s.counters = Distinct();
  s.plot_file.skipped[static_cast<int>(io::LineError::kMalformed)] = 4;
  s.track_file.skipped[static_cast<int>(io::LineError::kMalformed)] = 2;
  const auto counts = nlohmann::json::parse(io::SummaryToJson(s)).at("counts");
  EXPECT_EQ(counts.at("plots").get<std::int64_t>(), s.counters.plots_in + 4);
  EXPECT_EQ(counts.at("rejected").get<std::int64_t>(), RejectedSum() + 4);
  EXPECT_EQ(counts.at("rejected_by_reason").at("malformed").get<std::int64_t>(), 4);
  EXPECT_EQ(counts.at("tracks").get<std::int64_t>(), s.counters.tracks_in + 2);
  EXPECT_EQ(counts.at("tracks_rejected").get<std::int64_t>(), s.counters.tracks_rejected + 2);
  EXPECT_EQ(counts.at("pairs").get<std::int64_t>(), s.counters.pairs);
}

TEST(CounterTable, EveryCounterIsInMetricsWithItsValueAndHelp) {
  ops::Metrics m(TwoRadars());
  const ops::ServiceCounterValues v = DistinctService();
  for (std::size_t i = 0; i < v.size(); ++i) m.service_counters().Add(static_cast<ServiceCounter>(i), v[i]);
  // The input queue's drops are copied in with each loop iteration.
  m.LoopIteration(ops::Clock::now(), Distinct(), 0,
                  v[static_cast<std::size_t>(ServiceCounter::dropped_queue_full)]);
  const Exposition e = Parse(m.RenderPrometheus(ops::Clock::now()));
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    const CounterInfo& k = kCounterTable[i];
    ASSERT_EQ(e.samples.count(k.metric), 1u) << k.metric;
    EXPECT_EQ(e.samples.at(k.metric), static_cast<double>(PipelineValue(i))) << k.metric;
    EXPECT_EQ(e.help.at(k.metric), k.help);
  }
  for (std::size_t i = 0; i < ops::kServiceCounterCount; ++i) {
    const ops::ServiceCounterInfo& k = ops::kServiceCounterTable[i];
    ASSERT_EQ(e.samples.count(k.metric), 1u) << k.metric;
    EXPECT_EQ(e.samples.at(k.metric), static_cast<double>(v[i])) << k.metric;
    EXPECT_EQ(e.help.at(k.metric), k.help);
  }
  for (const std::string& f : e.families) EXPECT_EQ(e.families.count(f), 1u) << f << " declared twice";
}

TEST(CounterTable, EveryCounterRoundTripsThroughServiceStatus) {
  const Counters c = Distinct();
  msg::ServiceStatus s;
  dds::FillCounters(c, &s);
  EXPECT_EQ(s.plots_rejected(), RejectedSum());
  EXPECT_EQ(s.plots_same_scan(), c.plots_same_scan);  // the field of the entry's name
  const Counters back = dds::CountersFromStatus(s);
  for (const CounterInfo& k : kCounterTable) EXPECT_EQ(back.*k.member, c.*k.member) << k.name;
  EXPECT_EQ(back.rejected, c.rejected);

  const ops::ServiceCounterValues v = DistinctService();
  dds::FillServiceCounters(v, &s);
  EXPECT_EQ(s.adsb_in(), v[static_cast<std::size_t>(ServiceCounter::adsb_in)]);
  EXPECT_EQ(dds::ServiceCountersFromStatus(s), v);
  // The two tables share the message without overwriting each other.
  EXPECT_EQ(dds::CountersFromStatus(s).pairs, c.pairs);
}

TEST(CounterTable, FillStatusCountersCarriesBothTablesAndPlotsOut) {
  ops::Metrics m(TwoRadars());
  const ops::ServiceCounterValues v = DistinctService();
  for (std::size_t i = 0; i < v.size(); ++i) m.service_counters().Add(static_cast<ServiceCounter>(i), v[i]);
  for (int i = 0; i < 3; ++i) m.PlotOut(0);
  m.PlotOut(1);
  // A pipeline that refused a plot of an unconfigured radar.
  PipelineOptions o;
  o.network = test::TwoRadarNetwork();
  Pipeline pipeline(o);
  Plot bad;
  bad.radar = 7;
  bad.time_s = 1.0;
  bad.range_m = 1000.0;
  CorrectedPlot out;
  EXPECT_EQ(pipeline.Process(bad, &out), Reject::kUnknownRadar);
  msg::ServiceStatus s;
  dds::FillStatusCounters(pipeline, m, &s);
  EXPECT_EQ(s.plots_out(), 4);
  EXPECT_EQ(dds::ServiceCountersFromStatus(s), v);
  const Counters back = dds::CountersFromStatus(s);
  EXPECT_EQ(back.plots_in, 1);
  EXPECT_EQ(s.plots_rejected(), 1);
  for (const CounterInfo& k : kCounterTable) EXPECT_EQ(back.*k.member, pipeline.counters().*k.member) << k.name;
  EXPECT_EQ(back.rejected, pipeline.counters().rejected);
  EXPECT_EQ(s.adsb_reports(), 0);
  EXPECT_EQ(s.adsb_in_filter(), pipeline.adsb().enabled_in_filter());
}

TEST(CounterTable, AdsbCountersRoundTripThroughServiceStatus) {
  dds::AdsbStatusCounters a;
  a.filter = {11, 12, 13, 14, 15, 16, 17};
  a.stats = {21, 22, 17, 24};  // aircraft_excluded: one figure, the judge's
  a.in_filter = true;
  msg::ServiceStatus s;
  dds::FillAdsbCounters(a, &s);
  const dds::AdsbStatusCounters b = dds::AdsbCountersFromStatus(s);
  EXPECT_EQ(b.filter.reports, 11);
  EXPECT_EQ(b.filter.reports_refused, 12);
  EXPECT_EQ(b.filter.members, 13);
  EXPECT_EQ(b.filter.members_gated, 14);
  EXPECT_EQ(b.filter.probation, 15);
  EXPECT_EQ(b.filter.excluded, 16);
  EXPECT_EQ(b.filter.aircraft_excluded, 17);
  EXPECT_EQ(b.stats.plots_matched, 21);
  EXPECT_EQ(b.stats.plots_unmatched, 22);
  EXPECT_EQ(b.stats.aircraft_excluded, 17);
  EXPECT_EQ(b.stats.plots_excluded, 24);
  EXPECT_TRUE(b.in_filter);
}

TEST(CounterTable, StatusLineNamesEveryNonZeroCounter) {
  const std::string line = ops::CountersLine(Distinct(), DistinctService());
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    const std::string pair = std::string(kCounterTable[i].name) + " " + std::to_string(PipelineValue(i));
    EXPECT_NE((" " + line + " ").find(" " + pair + " "), std::string::npos) << pair << " in " << line;
  }
  for (std::size_t i = 0; i < ops::kServiceCounterCount; ++i) {
    const std::string pair = std::string(ops::kServiceCounterTable[i].name) + " " + std::to_string(ServiceValue(i));
    EXPECT_NE((" " + line + " ").find(" " + pair + " "), std::string::npos) << pair << " in " << line;
  }
  Counters one;
  one.pairs = 2;
  EXPECT_EQ(ops::CountersLine(one, {}), "pairs 2");
  EXPECT_EQ(ops::CountersLine(Counters{}, {}), "no counts yet");
}

}  // namespace
}  // namespace ssrbias
