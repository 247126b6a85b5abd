// ssrbias-dds-bench: load generator and latency probe for ssrbiasd
// (tools/bench_daemon.py drives it; all traffic on the loopback profile of
// the daemon's config).
//
// Publishes synthetic plots of `--aircraft` aircraft on circular tracks seen by
// every configured radar (true geometry + the radar biases + noise), at a
// fixed `--rate` plots/s for `--duration` s (0 = closed loop: at most
// `--window` plots in flight). Data time advances at whatever pace the plot
// rate implies (rate·scan/(radars·aircraft) × real time), so blocks fire often:
// the latency includes block solves. Subscribes tracker/corrected_plots and
// matches each corrected plot to its send time: one writer per radar and one
// processing thread keep each radar's order, so the k-th corrected plot of
// radar r is the k-th plot sent for r (checked against time_s).
//
// Prints one JSON object: sent, received, lost, mismatched, achieved rate,
// latency percentiles (µs, after --warmup s), the daemon's drop/gap counters.
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/service.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/config.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace ssrbias;
using namespace ssrbias::dds;
using Clock = std::chrono::steady_clock;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

struct Args {
  std::string config;
  double rate = 2000.0;     // plots/s; 0 = closed loop
  double duration_s = 10.0;
  double warmup_s = 1.0;
  int aircraft = 200;
  std::uint64_t window = 4096;
  bool sequenced = false;   // replay-style seq numbering (default: live, seq 0)
  double drain_s = 15.0;    // after sending: how long to wait for the last corrected plots
  // Failover: match each corrected plot to its sent plot by (radar, time_s)
  // instead of by order, counting duplicates (a plot delivered twice, by two
  // daemons) and losses (never delivered) rather than calling them mismatches.
  bool match_by_time = false;
  int corrected_writers = 1;  // wait for this many daemons' corrected-plot writers (hot standby: 2)
  int only_radar = -1;        // >= 0: publish only this radar's plots (a flood on one topic); others' are foreign
  int batch = 0;              // > 0: PlotBatch samples of up to this many plots per radar, corrected batches back
  double batch_delay_ms = 1.0;  // a partly filled batch goes out once its first plot is this old
  unsigned seed = 1;
};

/// Synthetic plots in data-time order.
class Generator {
 public:
  Generator(const std::vector<RadarSite>& radars, int aircraft, unsigned seed) : radars_(radars), rng_(seed) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int a = 0; a < aircraft; ++a) {
      Aircraft ac;
      ac.cx = (u(rng_) - 0.5) * 300000.0;
      ac.cy = (u(rng_) - 0.5) * 300000.0;
      ac.radius = 30000.0 + u(rng_) * 100000.0;
      ac.omega = (u(rng_) < 0.5 ? -1.0 : 1.0) * (130.0 + u(rng_) * 120.0) / ac.radius;
      ac.phase = u(rng_) * 2.0 * kPi;
      ac.id = std::to_string(10000 + a);
      aircraft_.push_back(ac);
      for (std::size_t r = 0; r < radars_.size(); ++r) {
        const double T = radars_[r].scan_period_s;
        // distinct phases per radar: unique plot times per radar
        const double t = T * (static_cast<double>(a) + 0.5 * static_cast<double>(r) / radars_.size()) / aircraft;
        heap_.push({t, a, static_cast<int>(r)});
      }
    }
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      const double s = r % 2 ? -1.0 : 1.0;
      bias_.push_back({100.0 * s, 2e-4, s * 0.04 * kDegToRad});
    }
  }

  struct Out {
    int radar;
    double time_s, range_m, azimuth_deg;
    const std::string* track_id;
  };

  Out Next() {
    const Event e = heap_.top();
    heap_.pop();
    heap_.push({e.t + radars_[static_cast<std::size_t>(e.r)].scan_period_s, e.a, e.r});
    const Aircraft& ac = aircraft_[static_cast<std::size_t>(e.a)];
    const RadarSite& site = radars_[static_cast<std::size_t>(e.r)];
    const double th = ac.phase + ac.omega * e.t;
    const double x = ac.cx + ac.radius * std::cos(th), y = ac.cy + ac.radius * std::sin(th);
    const double dx = x - site.x_m, dy = y - site.y_m;
    const double R = std::hypot(dx, dy);
    const RadarBias& b = bias_[static_cast<std::size_t>(e.r)];
    std::normal_distribution<double> n(0.0, 1.0);
    const double rm = (1.0 + b.range_gain) * R + b.range_bias_m + site.sigma_range_m * n(rng_);
    double az = std::atan2(dx, dy) + b.azimuth_bias_rad + site.sigma_azimuth_rad * n(rng_);
    az = std::fmod(az, 2.0 * kPi);
    if (az < 0) az += 2.0 * kPi;
    double deg = az * kRadToDeg;
    if (deg >= 360.0) deg = 0.0;
    return {e.r, e.t, rm, deg, &ac.id};
  }

 private:
  struct Aircraft {
    double cx, cy, radius, omega, phase;
    std::string id;
  };
  struct Event {
    double t;
    int a, r;
    bool operator>(const Event& o) const { return t > o.t; }
  };
  std::vector<RadarSite> radars_;
  std::mt19937 rng_;
  std::vector<Aircraft> aircraft_;
  std::vector<RadarBias> bias_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> heap_;
};

/// Per-radar send records and the receive side (listener thread).
struct Tracker {
  struct Sent {
    std::int64_t ns;
    double time_s;
  };
  explicit Tracker(std::size_t radars, std::size_t reserve) : sent(radars), got(radars, 0) {
    for (auto& s : sent) s.reserve(reserve);
    latency_ns.reserve(reserve * radars);
  }
  std::mutex m;  // sender appends, listener reads; uncontended in practice
  std::vector<std::vector<Sent>> sent;
  std::vector<std::size_t> got;
  std::vector<std::int64_t> latency_ns;  // (receive - send) for plots sent after warm-up
  std::vector<std::int64_t> latency_send_ns;
  std::int64_t received = 0, mismatched = 0, foreign = 0, duplicates = 0, warmup_duplicates = 0;
  bool match_by_time = false;
  std::vector<std::vector<char>> delivered;  // match_by_time: per radar, per sent plot
  int only_radar = -1;
  std::int64_t last_receive_ns = 0, max_gap_ns = 0, max_gap_at_ns = 0;  // longest silence of the corrected stream
  std::int64_t warmup_end_ns = 0;
  std::atomic<std::int64_t> received_atomic{0};
};

class CorrectedListener final : public fdds::DataReaderListener {
 public:
  CorrectedListener(Tracker* t, const std::vector<RadarSite>& radars, std::uint32_t stream)
      : t_(t), radars_(radars), stream_(stream) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    if (batches_) {
      while (reader->take_next_sample(&batch_, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) continue;
        const std::int64_t now = NowNs();
        for (const msg::CorrectedPlot& c : batch_.plots()) On(c, now);
      }
      return;
    }
    while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) On(sample_, NowNs());
    }
  }

 private:
  void On(const msg::CorrectedPlot& c, std::int64_t now) {
      {
        std::lock_guard<std::mutex> lock(t_->m);
        if (t_->last_receive_ns != 0 && now - t_->last_receive_ns > t_->max_gap_ns) {
          t_->max_gap_ns = now - t_->last_receive_ns;
          t_->max_gap_at_ns = now;
        }
        t_->last_receive_ns = now;
      }
      const msg::Plot& in = c.input();
      if (in.stream() != stream_) {
        ++t_->foreign;
        return;
      }
      int r = -1;
      for (std::size_t i = 0; i < radars_.size(); ++i) {
        if (in.radar() == radars_[i].id) r = static_cast<int>(i);
      }
      std::lock_guard<std::mutex> lock(t_->m);
      if (r < 0 || (t_->only_radar >= 0 && r != t_->only_radar)) {
        ++t_->foreign;
        return;
      }
      auto& sent = t_->sent[static_cast<std::size_t>(r)];
      if (t_->match_by_time) {
        // Plot times of one radar are increasing: a binary search finds it.
        auto& del = t_->delivered[static_cast<std::size_t>(r)];
        const auto it = std::lower_bound(sent.begin(), sent.end(), in.time_s(),
                                         [](const Tracker::Sent& x, double t) { return x.time_s < t; });
        if (it == sent.end() || it->time_s != in.time_s()) {
          ++t_->mismatched;
          return;
        }
        const auto k = static_cast<std::size_t>(it - sent.begin());
        if (del.size() < sent.size()) del.resize(sent.capacity(), 0);
        if (del[k]) {
          // Exclusive ownership settles on the first samples: the weaker
          // writer's first one may get in before the stronger's. Duplicates
          // of warm-up plots are counted apart.
          if (it->ns < t_->warmup_end_ns) {
            ++t_->warmup_duplicates;
            return;
          }
          ++t_->duplicates;
          std::fprintf(stderr, "duplicate: radar %d plot %zu of %zu sent, delivered %lld\n", r, k, sent.size(),
                       static_cast<long long>(t_->received));
          return;
        }
        del[k] = 1;
        if (it->ns >= t_->warmup_end_ns) t_->latency_ns.push_back(now - it->ns);
        ++t_->received;
        t_->received_atomic.store(t_->received, std::memory_order_relaxed);
        return;
      }
      std::size_t& k = t_->got[static_cast<std::size_t>(r)];
      if (k >= sent.size() || sent[k].time_s != in.time_s()) {
        ++t_->mismatched;
        return;
      }
      if (sent[k].ns >= t_->warmup_end_ns) {
        t_->latency_ns.push_back(now - sent[k].ns);
        t_->latency_send_ns.push_back(sent[k].ns);
      }
      ++k;
      ++t_->received;
      t_->received_atomic.store(t_->received, std::memory_order_relaxed);
  }

  Tracker* t_;
  std::vector<RadarSite> radars_;
  std::uint32_t stream_;
  bool batches_ = false;
  msg::CorrectedPlot sample_;
  msg::CorrectedPlotBatch batch_;

 public:
  void set_batches(bool b) { batches_ = b; }
};

class StatusListener final : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(m);
      latest = sample_;
    }
  }
  std::mutex m;
  std::optional<msg::ServiceStatus> latest;

 private:
  msg::ServiceStatus sample_;
};

double Percentile(std::vector<std::int64_t> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                           std::floor(q * static_cast<double>(v.size()))));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]) / 1000.0;
}

int Run(const Args& args) {
  const io::ServiceConfig cfg = io::LoadConfig(args.config);
  const auto& radars = cfg.pipeline.network.radars;
  spdlog::set_default_logger(spdlog::stderr_color_mt("ssrbias-dds-bench"));  // stdout is for the JSON
  RouteFastDdsLogToSpdlog();
  const std::uint32_t stream = args.sequenced ? (std::random_device{}() | 1u) : 0u;
  const double max_plots = (args.rate > 0 ? args.rate : 200000.0) * args.duration_s * 1.05 + 1000.0;
  Tracker tracker(radars.size(), static_cast<std::size_t>(max_plots / static_cast<double>(radars.size())) + 1000);
  tracker.match_by_time = args.match_by_time;
  tracker.only_radar = args.only_radar;
  tracker.delivered.assign(radars.size(), {});
  CorrectedListener corrected_listener(&tracker, radars, stream);
  corrected_listener.set_batches(args.batch > 0);
  StatusListener status_listener;
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-bench"));
  std::vector<fdds::DataWriter*> writers, batch_writers;
  std::vector<msg::PlotBatch> pending(radars.size());
  std::vector<std::int64_t> pending_since(radars.size(), 0);
  for (const RadarSite& r : radars) {
    if (args.batch > 0) {
      batch_writers.push_back(p.CreateWriter(p.Topic<msg::PlotBatchPubSubType>(PlotBatchesTopic(cfg.dds, r.id)),
                                             args.sequenced ? kBatchWriterProfile : kFrontendBatchWriterProfile));
      pending[batch_writers.size() - 1].plots().reserve(static_cast<std::size_t>(args.batch));
      continue;
    }
    // A live front-end never blocks on a reader (a dead primary); a replay-style stream wants zero loss.
    writers.push_back(p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg.dds, r.id)),
                                     args.sequenced ? kInputWriterProfile : kFrontendWriterProfile));
  }
  auto* corrected_reader =
      args.batch > 0
          ? p.CreateOutputReader(p.Topic<msg::CorrectedPlotBatchPubSubType>(cfg.dds.corrected_batches_topic),
                                 kCorrectedBatchReaderProfile, &corrected_listener, fdds::StatusMask::data_available())
          : p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic),
                                 kCorrectedReaderProfile, &corrected_listener, fdds::StatusMask::data_available());
  auto* status_reader = p.CreateOutputReader(p.Topic<msg::ServiceStatusPubSubType>(cfg.dds.status_topic), kStatusReaderProfile,
                                       &status_listener, fdds::StatusMask::data_available());
  const auto wait = std::chrono::seconds{15};
  for (auto* w : writers) {
    if (!WaitForReaders(w, 1, wait)) throw std::runtime_error("no ssrbiasd (plot topic unmatched)");
  }
  for (auto* w : batch_writers) {
    if (!WaitForReaders(w, 1, wait)) throw std::runtime_error("no ssrbiasd (plot batch topic unmatched)");
  }
  std::uint64_t batches_sent = 0;
  const auto flush = [&](std::size_t r) {
    if (pending[r].plots().empty()) return;
    const WriteResult w = WriteReliable(batch_writers[r], &pending[r], nullptr, std::chrono::milliseconds{5000});
    if (!w.ok) throw std::runtime_error("batch write failed for 5 s");
    pending[r].plots().clear();
    ++batches_sent;
  };
  const auto delay_ns = static_cast<std::int64_t>(args.batch_delay_ms * 1e6);
  if (!WaitForWriters(corrected_reader, args.corrected_writers, wait) || !WaitForWriters(status_reader, 1, wait)) {
    throw std::runtime_error("no ssrbiasd (corrected/status unmatched)");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds{700});

  Generator gen(radars, args.aircraft, args.seed);
  msg::Plot plot;
  plot.stream(stream);
  plot.flight_level(std::numeric_limits<double>::quiet_NaN());
  std::uint64_t seq = 0, sent = 0, write_retries = 0;
  const std::int64_t t0 = NowNs();
  tracker.warmup_end_ns = t0 + static_cast<std::int64_t>(args.warmup_s * 1e9);
  const std::int64_t t_end = t0 + static_cast<std::int64_t>(args.duration_s * 1e9);
  const double ns_per_plot = args.rate > 0 ? 1e9 / args.rate : 0.0;
  std::int64_t now = t0;
  while ((now = NowNs()) < t_end) {
    std::uint64_t due = 0;
    if (args.rate > 0) {
      due = static_cast<std::uint64_t>(static_cast<double>(now - t0) / ns_per_plot) + 1;
    } else {
      const auto in_flight = sent - static_cast<std::uint64_t>(tracker.received_atomic.load());
      due = sent + (in_flight < args.window ? args.window - in_flight : 0);
      if (due == sent) {
        std::this_thread::sleep_for(std::chrono::microseconds{100});
        continue;
      }
    }
    while (sent < due) {
      Generator::Out o = gen.Next();
      while (args.only_radar >= 0 && o.radar != args.only_radar) o = gen.Next();
      plot.time_s(o.time_s);
      plot.radar(radars[static_cast<std::size_t>(o.radar)].id);
      plot.range_m(o.range_m);
      plot.azimuth_deg(o.azimuth_deg);
      plot.track_id(*o.track_id);
      if (args.sequenced) plot.seq(++seq);
      {
        std::lock_guard<std::mutex> lock(tracker.m);
        tracker.sent[static_cast<std::size_t>(o.radar)].push_back({NowNs(), o.time_s});
      }
      ++sent;
      if (args.batch > 0) {
        // A batch's latency counts from its first plot (its send time above).
        const auto r = static_cast<std::size_t>(o.radar);
        if (pending[r].plots().empty()) pending_since[r] = NowNs();
        pending[r].plots().push_back(plot);
        if (pending[r].plots().size() >= static_cast<std::size_t>(args.batch)) flush(r);
        continue;
      }
      const WriteResult w = WriteReliable(writers[static_cast<std::size_t>(o.radar)], &plot, nullptr,
                                          std::chrono::milliseconds{5000});
      write_retries += static_cast<std::uint64_t>(w.retries);
      if (!w.ok) throw std::runtime_error("write failed for 5 s");
    }
    if (args.batch > 0) {
      const std::int64_t t = NowNs();
      for (std::size_t r = 0; r < pending.size(); ++r) {
        if (!pending[r].plots().empty() && (args.rate <= 0 || t - pending_since[r] >= delay_ns)) flush(r);
      }
    }
    if (args.rate > 0) {
      const std::int64_t next = t0 + static_cast<std::int64_t>(static_cast<double>(sent) * ns_per_plot);
      const std::int64_t dt = next - NowNs();
      // With batches, wake at least every batch delay to send the partial ones.
      const std::int64_t nap = args.batch > 0 ? std::min<std::int64_t>(dt, delay_ns) : dt;
      if (nap > 20000) std::this_thread::sleep_for(std::chrono::nanoseconds{nap});
    }
  }
  for (std::size_t r = 0; r < pending.size() && args.batch > 0; ++r) flush(r);
  const double send_s = static_cast<double>(NowNs() - t0) / 1e9;
  // Drain: everything sent must come back.
  const std::int64_t drain_deadline = NowNs() + static_cast<std::int64_t>(args.drain_s * 1e9);
  while (static_cast<std::uint64_t>(tracker.received_atomic.load()) < sent && NowNs() < drain_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds{5});
  }
  const double total_s = static_cast<double>(NowNs() - t0) / 1e9;
  std::this_thread::sleep_for(std::chrono::milliseconds{1200});  // a fresh status (≥ 1 per status period)
  p.DeleteEndpoints();

  std::lock_guard<std::mutex> lock(tracker.m);
  std::optional<msg::ServiceStatus> st;
  {
    std::lock_guard<std::mutex> l2(status_listener.m);
    st = status_listener.latest;
  }
  const auto& lat = tracker.latency_ns;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double client_cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                              static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
  std::printf(
      "{\"rate_target\": %.0f, \"duration_s\": %.3f, \"aircraft\": %d, \"radars\": %zu, \"sequenced\": %s, "
      "\"sent\": %llu, \"received\": %lld, \"lost\": %lld, \"mismatched\": %lld, \"duplicates\": %lld, "
      "\"warmup_duplicates\": %lld, \"foreign\": %lld, "
      "\"batch\": %d, \"batch_delay_ms\": %.3f, \"batches_sent\": %llu, "
      "\"send_rate\": %.1f, \"throughput\": %.1f, \"write_retries\": %llu, \"latency_samples\": %zu, "
      "\"latency_us\": {\"p50\": %.1f, \"p90\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}, "
      "\"max_gap_ms\": %.1f, \"max_gap_at_s\": %.3f, \"daemon\": {\"plots_in\": %lld, \"plots_out\": %lld, \"blocks\": %lld, \"pairs\": %lld, "
      "\"dropped_queue_full\": %lld, \"invalid\": %lld, \"rejected\": %lld}, \"client_cpu_s\": %.3f}\n",
      args.rate, send_s, args.aircraft, radars.size(), args.sequenced ? "true" : "false",
      static_cast<unsigned long long>(sent), static_cast<long long>(tracker.received),
      static_cast<long long>(static_cast<std::int64_t>(sent) - tracker.received),
      static_cast<long long>(tracker.mismatched), static_cast<long long>(tracker.duplicates),
      static_cast<long long>(tracker.warmup_duplicates), static_cast<long long>(tracker.foreign),
      args.batch, args.batch_delay_ms, static_cast<unsigned long long>(batches_sent),
      static_cast<double>(sent) / send_s, static_cast<double>(tracker.received) / total_s,
      static_cast<unsigned long long>(write_retries), lat.size(), Percentile(lat, 0.50), Percentile(lat, 0.90),
      Percentile(lat, 0.99), Percentile(lat, 0.999), Percentile(lat, 1.0),
      static_cast<double>(tracker.max_gap_ns) / 1e6, static_cast<double>(tracker.max_gap_at_ns - t0) / 1e9,
      st ? static_cast<long long>(st->plots_in()) : -1LL, st ? static_cast<long long>(st->plots_out()) : -1LL,
      st ? static_cast<long long>(st->blocks()) : -1LL, st ? static_cast<long long>(st->pairs()) : -1LL,
      st ? static_cast<long long>(st->dropped_queue_full()) : -1LL,
      st ? static_cast<long long>(st->invalid_samples()) : -1LL,
      st ? static_cast<long long>(st->plots_rejected()) : -1LL, client_cpu_s);
  std::fflush(stdout);
  return static_cast<std::int64_t>(sent) == tracker.received && tracker.mismatched == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ssrbias-dds-bench: %s needs a value\n", s.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (s == "--config") a.config = next();
    else if (s == "--rate") a.rate = std::atof(next());
    else if (s == "--duration") a.duration_s = std::atof(next());
    else if (s == "--warmup") a.warmup_s = std::atof(next());
    else if (s == "--aircraft") a.aircraft = std::atoi(next());
    else if (s == "--window") a.window = std::strtoull(next(), nullptr, 10);
    else if (s == "--seed") a.seed = static_cast<unsigned>(std::atoi(next()));
    else if (s == "--sequenced") a.sequenced = true;
    else if (s == "--drain") a.drain_s = std::atof(next());
    else if (s == "--match-by-time") a.match_by_time = true;
    else if (s == "--corrected-writers") a.corrected_writers = std::atoi(next());
    else if (s == "--only-radar") a.only_radar = std::atoi(next());
    else if (s == "--batch") a.batch = std::atoi(next());
    else if (s == "--batch-delay-ms") a.batch_delay_ms = std::atof(next());
    else if (s == "--help") {
      std::puts("usage: ssrbias-dds-bench --config C.yaml [--rate R (0 = closed loop)] [--duration S] [--warmup S]\n"
                "                         [--aircraft N] [--window W] [--sequenced] [--seed K] [--drain S]\n"
                "                         [--match-by-time] [--corrected-writers N] [--only-radar R]\n"
                "                         [--batch N (<= 256)] [--batch-delay-ms D]");
      return 0;
    } else {
      std::fprintf(stderr, "ssrbias-dds-bench: unknown argument %s\n", s.c_str());
      return 2;
    }
  }
  if (a.config.empty()) {
    std::fprintf(stderr, "ssrbias-dds-bench: --config is required\n");
    return 2;
  }
  try {
    return Run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ssrbias-dds-bench: %s\n", e.what());
    return 2;
  }
}
