// Metrics registry and its Prometheus text rendering (metrics.hpp).
#include "ssrbias/ops/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <thread>

#ifndef SSRBIAS_VERSION
#define SSRBIAS_VERSION "unknown"
#endif

namespace ssrbias::ops {
namespace {

std::int64_t Ns(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

/// Age in seconds of a steady-clock stamp, -1 when never set.
double AgeS(std::int64_t stamp_ns, Clock::time_point now) {
  if (stamp_ns == 0) return -1.0;
  return std::max(0.0, static_cast<double>(Ns(now) - stamp_ns) * 1e-9);
}

// Prometheus sample value: Go's float syntax (NaN, +Inf, -Inf), shortest round trip.
std::string Value(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[32];
  if (v == std::trunc(v) && std::fabs(v) < 1e15) {  // counters: "1500", not "1.5e+03"
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Prefer the shortest text that reads back exactly.
  for (int precision = 1; precision < 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", precision, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

// Label value escaping of the exposition format: \ " and newline.
std::string Escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string Label(const char* key, const std::string& value) { return std::string(key) + "=\"" + Escape(value) + "\""; }

constexpr const char* kStatusNames[] = {"no_estimate", "valid", "unobservable", "stale"};

}  // namespace

const char* ToString(Stage s) {
  switch (s) {
    case Stage::kQueue:
      return "queue";
    case Stage::kProcess:
      return "process";
    case Stage::kWrite:
      return "write";
    case Stage::kTotal:
      return "total";
    case Stage::kCount:
      break;
  }
  return "?";
}

// ---- LatencyHistogram --------------------------------------------------------

void LatencyHistogram::Observe(Clock::duration d) {
  const std::int64_t ns = std::max<std::int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
  const double s = static_cast<double>(ns) * 1e-9;
  const auto it = std::lower_bound(kBounds.begin(), kBounds.end(), s);  // first bound >= s: le semantics
  buckets_[static_cast<std::size_t>(it - kBounds.begin())].Add();
  sum_ns_.Add(ns);
  count_.Add();
}

LatencyHistogram::Snapshot LatencyHistogram::Read() const {
  Snapshot s;
  // The count is read first and the buckets after: a scrape racing the writer
  // may see a bucket sum one above the count, never below; the renderer takes
  // +Inf = the bucket sum so the exposition stays self-consistent.
  s.count = count_.Get();
  for (std::size_t i = 0; i < buckets_.size(); ++i) s.counts[i] = buckets_[i].Get();
  s.sum_s = static_cast<double>(sum_ns_.Get()) * 1e-9;
  return s;
}

// ---- Estimates (seqlock) -------------------------------------------------------

struct Metrics::Estimates {
  struct Radar {
    std::array<std::atomic<double>, 3> bias{};   // ΔR [m], K [-], Δθ [deg]
    std::array<std::atomic<double>, 3> sigma{};
    std::atomic<int> status{0};
    std::atomic<int> pairs_in_block{0};
    std::atomic<int> blocks_without_data{0};
  };
  struct Pair {
    std::atomic<bool> present{false};
    std::atomic<int> pairs{0};
    std::atomic<bool> observable{false};
    std::atomic<double> condition{0.0};
  };
  explicit Estimates(std::size_t n) : radars(n), pairs(n * (n > 0 ? n - 1 : 0) / 2) {}
  std::size_t PairIndex(std::size_t i, std::size_t j) const {
    if (i > j) std::swap(i, j);
    const std::size_t n = radars.size();
    return i * (2 * n - i - 1) / 2 + (j - i - 1);  // row-major upper triangle
  }

  std::atomic<std::uint64_t> seq{0};
  std::atomic<std::int64_t> block{-1};
  std::atomic<double> time_s{kNaN};
  std::vector<Radar> radars;
  std::vector<Pair> pairs;

  // Reader copy.
  struct Copy {
    std::int64_t block = -1;
    double time_s = kNaN;
    struct R {
      std::array<double, 3> bias{}, sigma{};
      int status = 0, pairs_in_block = 0, blocks_without_data = 0;
    };
    std::vector<R> radars;
    struct P {
      bool present = false, observable = false;
      int pairs = 0;
      double condition = 0.0;
    };
    std::vector<P> pairs;
  };
  Copy Read() const {
    Copy c;
    c.radars.resize(radars.size());
    c.pairs.resize(pairs.size());
    for (int attempt = 0;; ++attempt) {
      const std::uint64_t s1 = seq.load(std::memory_order_acquire);
      if (s1 % 2 == 0 || attempt > 1000) {
        c.block = block.load(std::memory_order_relaxed);
        c.time_s = time_s.load(std::memory_order_relaxed);
        for (std::size_t r = 0; r < radars.size(); ++r) {
          for (int k = 0; k < 3; ++k) {
            c.radars[r].bias[k] = radars[r].bias[k].load(std::memory_order_relaxed);
            c.radars[r].sigma[k] = radars[r].sigma[k].load(std::memory_order_relaxed);
          }
          c.radars[r].status = radars[r].status.load(std::memory_order_relaxed);
          c.radars[r].pairs_in_block = radars[r].pairs_in_block.load(std::memory_order_relaxed);
          c.radars[r].blocks_without_data = radars[r].blocks_without_data.load(std::memory_order_relaxed);
        }
        for (std::size_t p = 0; p < pairs.size(); ++p) {
          c.pairs[p].present = pairs[p].present.load(std::memory_order_relaxed);
          c.pairs[p].observable = pairs[p].observable.load(std::memory_order_relaxed);
          c.pairs[p].pairs = pairs[p].pairs.load(std::memory_order_relaxed);
          c.pairs[p].condition = pairs[p].condition.load(std::memory_order_relaxed);
        }
        std::atomic_thread_fence(std::memory_order_acquire);
        if (attempt > 1000 || seq.load(std::memory_order_relaxed) == s1) return c;
      }
      std::this_thread::yield();  // the writer is in the middle of a block: microseconds
    }
  }
};

// ---- Metrics ---------------------------------------------------------------------

class Metrics::Writer {
 public:
  void Family(const char* name, const char* type, const char* help) {
    text_ += "# HELP ";
    text_ += name;
    text_ += ' ';
    text_ += help;
    text_ += "\n# TYPE ";
    text_ += name;
    text_ += ' ';
    text_ += type;
    text_ += '\n';
  }
  void Sample(const std::string& name, const std::string& labels, double v) {
    text_ += name;
    if (!labels.empty()) {
      text_ += '{';
      text_ += labels;
      text_ += '}';
    }
    text_ += ' ';
    text_ += Value(v);
    text_ += '\n';
  }
  void Sample(const std::string& name, const std::string& labels, std::int64_t v) {
    Sample(name, labels, static_cast<double>(v));
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
};


Metrics::Metrics(MetricsOptions options) : opt_(std::move(options)) {
  if (opt_.version.empty()) opt_.version = SSRBIAS_VERSION;
  for (std::size_t r = 0; r <= opt_.radars.size(); ++r) {  // + "unknown"
    auto radar = std::make_unique<Radar>();
    radar->rejected = std::vector<Counter>(opt_.reject_reasons.size());
    radars_.push_back(std::move(radar));
  }
  estimates_ = std::make_unique<Estimates>(opt_.radars.size());
  start_unix_s_ = static_cast<std::int64_t>(std::time(nullptr));
}

Metrics::~Metrics() = default;

void Metrics::PlotReceived(RadarIndex radar) {
  PerRadar(radar).received.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t now = Ns(Clock::now());
  last_received_ns_.store(now, std::memory_order_relaxed);
  if (first_received_ns_.load(std::memory_order_relaxed) == 0) {
    std::int64_t expected = 0;
    first_received_ns_.compare_exchange_strong(expected, now, std::memory_order_relaxed);
  }
}

void Metrics::TrackReceived() { service_.Add(ServiceCounter::tracks_received); }

void Metrics::PlotRejected(RadarIndex radar, int reason) {
  Radar& r = PerRadar(radar);
  if (reason >= 0 && static_cast<std::size_t>(reason) < r.rejected.size()) r.rejected[static_cast<std::size_t>(reason)].Add();
}

void Metrics::SetRadarHealth(const std::vector<RadarHealth>& health) {
  for (std::size_t r = 0; r < health.size() && r + 1 < radars_.size(); ++r)
    radars_[r]->served.Set(health[r].plots_served_by_track);
}

void Metrics::LoopIteration(Clock::time_point now, const Counters& n, std::size_t queue_batch,
                            std::int64_t queue_dropped) {
  for (std::size_t i = 0; i < kCounterCount; ++i) pipeline_[i].Set(n.*kCounterTable[i].member);
  const auto batch = static_cast<std::int64_t>(queue_batch);
  queue_batch_.Set(batch);
  if (batch > queue_high_water_.Get()) queue_high_water_.Set(batch);
  service_.Set(ServiceCounter::dropped_queue_full, queue_dropped);
  last_loop_ns_.store(Ns(now), std::memory_order_relaxed);
}

void Metrics::OnBlock(const BlockReport& report, Clock::time_point now) {
  Estimates& e = *estimates_;
  const std::uint64_t s = e.seq.load(std::memory_order_relaxed);
  e.seq.store(s + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  e.block.store(report.block, std::memory_order_relaxed);
  e.time_s.store(report.time_s, std::memory_order_relaxed);
  for (std::size_t r = 0; r < e.radars.size() && r < report.radars.size(); ++r) {
    const RadarEstimate& x = report.radars[r];
    auto& out = e.radars[r];
    const auto sd = [&](int i) { return std::sqrt(std::max(0.0, x.covariance(i, i))); };
    out.bias[0].store(x.bias.range_bias_m, std::memory_order_relaxed);
    out.bias[1].store(x.bias.range_gain, std::memory_order_relaxed);
    out.bias[2].store(x.bias.azimuth_bias_rad * kRadToDeg, std::memory_order_relaxed);
    out.sigma[0].store(sd(kRangeBias), std::memory_order_relaxed);
    out.sigma[1].store(sd(kRangeGain), std::memory_order_relaxed);
    out.sigma[2].store(sd(kAzimuthBias) * kRadToDeg, std::memory_order_relaxed);
    out.status.store(static_cast<int>(x.status), std::memory_order_relaxed);
    out.pairs_in_block.store(x.pairs_in_block, std::memory_order_relaxed);
    out.blocks_without_data.store(x.blocks_without_data, std::memory_order_relaxed);
  }
  for (const PairReport& p : report.pair_reports) {
    if (p.i < 0 || p.j < 0 || p.i == p.j) continue;
    const auto i = static_cast<std::size_t>(p.i);
    const auto j = static_cast<std::size_t>(p.j);
    if (i >= e.radars.size() || j >= e.radars.size()) continue;
    auto& out = e.pairs[e.PairIndex(i, j)];
    out.present.store(true, std::memory_order_relaxed);
    out.pairs.store(p.pairs, std::memory_order_relaxed);
    out.observable.store(p.observable, std::memory_order_relaxed);
    out.condition.store(p.condition, std::memory_order_relaxed);
  }
  e.seq.store(s + 2, std::memory_order_release);
  last_block_ns_.store(Ns(now), std::memory_order_relaxed);
}

std::int64_t Metrics::plots_out_total() const {
  std::int64_t n = 0;
  for (const auto& r : radars_) n += r->out.Get();
  return n;
}

std::int64_t Metrics::plots_received_total() const {
  std::int64_t n = 0;
  for (const auto& r : radars_) n += r->received.load(std::memory_order_relaxed);
  return n;
}

Health Metrics::health(Clock::time_point now) const {
  Health h;
  h.last_plot_age_s = AgeS(last_received_ns_.load(std::memory_order_relaxed), now);
  h.last_block_age_s = AgeS(last_block_ns_.load(std::memory_order_relaxed), now);
  h.loop_age_s = AgeS(last_loop_ns_.load(std::memory_order_relaxed), now);
  h.inputs_live = h.last_plot_age_s >= 0.0 && h.last_plot_age_s <= opt_.health_input_timeout_s;
  const double block_timeout =
      opt_.health_block_timeout_s > 0.0 ? opt_.health_block_timeout_s : 3.0 * opt_.block_period_s;
  if (h.last_block_age_s >= 0.0) {
    h.estimates_fresh = h.last_block_age_s <= block_timeout;
  } else {
    // No block yet: fresh while the first one can still be due.
    const double since_data = AgeS(first_received_ns_.load(std::memory_order_relaxed), now);
    h.estimates_fresh = since_data >= 0.0 && since_data <= block_timeout;
  }
  h.processing_alive = h.loop_age_s >= 0.0 && h.loop_age_s <= 5.0;
  return h;
}

std::string Metrics::RenderHealthJson(Clock::time_point now) const {
  const Health h = health(now);
  const Estimates::Copy e = estimates_->Read();
  std::string radars;
  for (std::size_t r = 0; r < opt_.radars.size(); ++r) {
    const int st = std::clamp(e.radars[r].status, 0, 3);
    radars += (r ? ", \"" : "\"") + opt_.radars[r] + "\": \"" + kStatusNames[st] + "\"";
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"status\": \"%s\", \"inputs_live\": %s, \"last_plot_age_s\": %.3f, \"estimates_fresh\": %s, "
                "\"last_block_age_s\": %.3f, \"block\": %lld, \"processing_alive\": %s, \"radars\": {",
                h.ok() ? "ok" : "unhealthy", h.inputs_live ? "true" : "false", h.last_plot_age_s,
                h.estimates_fresh ? "true" : "false", h.last_block_age_s, static_cast<long long>(e.block),
                h.processing_alive ? "true" : "false");
  return std::string(buf) + radars + "}}\n";
}

std::string Metrics::StatusLine() const {
  const Estimates::Copy e = estimates_->Read();
  std::string line = "plots in " + std::to_string(pipeline_[CounterIndex(&Counters::plots_in)].Get()) + " out " +
                     std::to_string(plots_out_total()) + ", blocks " + std::to_string(blocks()) + ", dropped " +
                     std::to_string(service_.Get(ServiceCounter::dropped_queue_full));
  for (std::size_t r = 0; r < opt_.radars.size(); ++r) {
    line += ", " + opt_.radars[r] + " " + kStatusNames[std::clamp(e.radars[r].status, 0, 3)];
  }
  return line;
}

std::string CountersLine(const Counters& pipeline, const ServiceCounterValues& service) {
  std::string line;
  const auto add = [&](const char* name, std::int64_t v) {
    if (v == 0) return;
    if (!line.empty()) line += ' ';
    line += name;
    line += ' ';
    line += std::to_string(v);
  };
  for (const CounterInfo& k : kCounterTable) add(k.name, pipeline.*k.member);
  add("plots_rejected", pipeline.plots_rejected());
  for (std::size_t i = 0; i < kServiceCounterCount; ++i) add(kServiceCounterTable[i].name, service[i]);
  return line.empty() ? std::string("no counts yet") : line;
}

std::string Metrics::RenderPrometheus(Clock::time_point now) const {
  Writer w;
  w.Family("ssrbias_build_info", "gauge", "Version of the running ssrbiasd (value 1).");
  w.Sample("ssrbias_build_info", Label("version", opt_.version), std::int64_t{1});
  w.Family("ssrbias_start_time_seconds", "gauge", "Start of the daemon, Unix time.");
  w.Sample("ssrbias_start_time_seconds", "", start_unix_s_);
  RenderPerRadar(w);
  RenderCounters(w);
  RenderLatencies(w);
  RenderEstimates(w);
  RenderHealth(w, now);
  return std::move(w.text());
}

void Metrics::RenderPerRadar(Writer& w) const {
  const std::size_t n = opt_.radars.size();
  const auto radar_name = [&](std::size_t r) { return r < n ? opt_.radars[r] : std::string("unknown"); };
  // Per radar. The "unknown" slot only when it holds something.
  const auto per_radar = [&](const char* name, const char* help, auto get) {
    w.Family(name, "counter", help);
    for (std::size_t r = 0; r <= n; ++r) {
      const std::int64_t v = get(*radars_[r]);
      if (r < n || v != 0) w.Sample(name, Label("radar", radar_name(r)), v);
    }
  };
  per_radar("ssrbias_plots_received_total", "Plot samples taken from ssr/plots/<radar> by the DDS listeners.",
            [](const Radar& r) { return r.received.load(std::memory_order_relaxed); });
  per_radar("ssrbias_plots_in_total", "Plots taken by the processing thread.",
            [](const Radar& r) { return r.in.Get(); });
  per_radar("ssrbias_plots_out_total", "Corrected plots published on the corrected-plot topic.",
            [](const Radar& r) { return r.out.Get(); });
  per_radar("ssrbias_plots_served_by_track_total",
            "Plots whose extrapolation had a recent tracker velocity (a linked track): 0 with tracks configured is a dead feed.",
            [](const Radar& r) { return r.served.Get(); });
  w.Family("ssrbias_plots_rejected_total", "counter",
           "Plots refused, by radar and reason (edge_*: at the DDS edge; the others: by the pipeline's validation).");
  for (std::size_t r = 0; r <= n; ++r) {
    for (std::size_t k = 0; k < opt_.reject_reasons.size(); ++k) {
      const std::int64_t v = radars_[r]->rejected[k].Get();
      if (r < n || v != 0) {
        w.Sample("ssrbias_plots_rejected_total", Label("radar", radar_name(r)) + "," + Label("reason", opt_.reject_reasons[k]), v);
      }
    }
  }
}

// The two counter tables (core/counters.hpp, ops/service_counters.hpp): one
// family per entry, named and explained by the entry.
void Metrics::RenderCounters(Writer& w) const {
  const auto counter = [&](const char* name, const char* help, std::int64_t v) {
    w.Family(name, "counter", help);
    w.Sample(name, "", v);
  };
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    counter(kCounterTable[i].metric, kCounterTable[i].help, pipeline_[i].Get());
  }
  const ServiceCounterValues v = service_.Read();
  for (std::size_t i = 0; i < kServiceCounterCount; ++i) {
    counter(kServiceCounterTable[i].metric, kServiceCounterTable[i].help, v[i]);
  }
  w.Family("ssrbias_input_queue_depth", "gauge", "Samples waiting for the processing thread when it last woke.");
  w.Sample("ssrbias_input_queue_depth", "", queue_batch_.Get());
  w.Family("ssrbias_input_queue_depth_max", "gauge", "Largest input_queue_depth seen since start.");
  w.Sample("ssrbias_input_queue_depth_max", "", queue_high_water_.Get());
}

void Metrics::RenderLatencies(Writer& w) const {
  w.Family("ssrbias_stage_latency_seconds", "histogram",
           "Per-plot latency by stage: queue (listener to processing), process (pipeline, incl. a block solve), "
           "write (corrected-plot write), total (plot in to corrected plot out).");
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    const LatencyHistogram::Snapshot h = stages_[s].Read();
    const std::string stage = Label("stage", ToString(static_cast<Stage>(s)));
    std::int64_t cumulative = 0;
    for (std::size_t b = 0; b < LatencyHistogram::kBounds.size(); ++b) {
      cumulative += h.counts[b];
      w.Sample("ssrbias_stage_latency_seconds_bucket", stage + "," + Label("le", Value(LatencyHistogram::kBounds[b])),
               cumulative);
    }
    cumulative += h.counts.back();
    w.Sample("ssrbias_stage_latency_seconds_bucket", stage + ",le=\"+Inf\"", cumulative);
    w.Sample("ssrbias_stage_latency_seconds_sum", stage, h.sum_s);
    w.Sample("ssrbias_stage_latency_seconds_count", stage, cumulative);
  }

}

// Estimates of the last block.
void Metrics::RenderEstimates(Writer& w) const {
  const std::size_t n = opt_.radars.size();
  const Estimates::Copy e = estimates_->Read();
  w.Family("ssrbias_block", "gauge", "Index of the last block (0-based; -1 before the first).");
  w.Sample("ssrbias_block", "", e.block);
  w.Family("ssrbias_block_data_time_seconds", "gauge", "Data time at which the last block closed.");
  w.Sample("ssrbias_block_data_time_seconds", "", e.time_s);
  struct Term {
    const char* value;
    const char* sigma;
    const char* help;
  };
  static constexpr Term kTerms[3] = {
      {"ssrbias_range_bias_meters", "ssrbias_range_bias_sigma_meters", "Range offset (delta R) of each radar"},
      {"ssrbias_range_gain", "ssrbias_range_gain_sigma", "Range gain (K) of each radar"},
      {"ssrbias_azimuth_bias_degrees", "ssrbias_azimuth_bias_sigma_degrees", "Azimuth offset (delta theta) of each radar"}};
  for (int k = 0; k < 3; ++k) {
    const std::string help = std::string(kTerms[k].help) + ", last block.";
    w.Family(kTerms[k].value, "gauge", help.c_str());
    for (std::size_t r = 0; r < n; ++r) w.Sample(kTerms[k].value, Label("radar", opt_.radars[r]), e.radars[r].bias[k]);
    const std::string sigma_help = std::string("Standard deviation of the ") + kTerms[k].help + ".";
    w.Family(kTerms[k].sigma, "gauge", sigma_help.c_str());
    for (std::size_t r = 0; r < n; ++r) w.Sample(kTerms[k].sigma, Label("radar", opt_.radars[r]), e.radars[r].sigma[k]);
  }
  w.Family("ssrbias_estimate_status", "gauge", "Status of each radar's estimate (1 for the current status).");
  for (std::size_t r = 0; r < n; ++r) {
    for (int s = 0; s < 4; ++s) {
      w.Sample("ssrbias_estimate_status", Label("radar", opt_.radars[r]) + "," + Label("status", kStatusNames[s]),
               std::int64_t{e.radars[r].status == s ? 1 : 0});
    }
  }
  w.Family("ssrbias_radar_block_pairs", "gauge", "Measurements of each radar in the last block.");
  for (std::size_t r = 0; r < n; ++r) {
    w.Sample("ssrbias_radar_block_pairs", Label("radar", opt_.radars[r]), std::int64_t{e.radars[r].pairs_in_block});
  }
  w.Family("ssrbias_radar_blocks_without_data", "gauge", "Consecutive blocks without data of each radar (stale after estimation.stale_after_blocks).");
  for (std::size_t r = 0; r < n; ++r) {
    w.Sample("ssrbias_radar_blocks_without_data", Label("radar", opt_.radars[r]), std::int64_t{e.radars[r].blocks_without_data});
  }
  // Consistency / observability of each radar pair's last block.
  const auto pair_label = [&](std::size_t i, std::size_t j) {
    return Label("radar_a", opt_.radars[i]) + "," + Label("radar_b", opt_.radars[j]);
  };
  const auto per_pair = [&](const char* name, const char* help, auto get) {
    w.Family(name, "gauge", help);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const auto& p = e.pairs[estimates_->PairIndex(i, j)];
        if (p.present) w.Sample(name, pair_label(i, j), get(p));
      }
    }
  };
  per_pair("ssrbias_pair_block_pairs", "Measurement pairs of each radar pair in the last block.",
           [](const Estimates::Copy::P& p) { return static_cast<double>(p.pairs); });
  per_pair("ssrbias_pair_observable", "1 when the radar pair's last block passed the observability guard.",
           [](const Estimates::Copy::P& p) { return p.observable ? 1.0 : 0.0; });
  per_pair("ssrbias_pair_condition_number", "Condition number of the radar pair's scaled block information (observability guard: estimation.max_condition_number).",
           [](const Estimates::Copy::P& p) { return p.condition; });

}

void Metrics::RenderHealth(Writer& w, Clock::time_point now) const {
  const auto gauge = [&](const char* name, const char* help, double v) {
    w.Family(name, "gauge", help);
    w.Sample(name, "", v);
  };
  const Health h = health(now);
  gauge("ssrbias_healthy", "1 when /health answers 200 (inputs live, estimates fresh, processing alive).", h.ok() ? 1.0 : 0.0);
  gauge("ssrbias_inputs_live", "1 when a plot was received within ops.health_input_timeout_s.", h.inputs_live ? 1.0 : 0.0);
  gauge("ssrbias_estimates_fresh", "1 when a block fired within the health block timeout.", h.estimates_fresh ? 1.0 : 0.0);
  gauge("ssrbias_last_plot_age_seconds", "Seconds since the last plot was received (-1: none yet).", h.last_plot_age_s);
  gauge("ssrbias_last_block_age_seconds", "Seconds since the last block fired (-1: none yet).", h.last_block_age_s);
}

}  // namespace ssrbias::ops
