// ssrbias-dds-probe: a small DDS peer of ssrbiasd for the integration test
// (tests/dds/dds_loopback_test.py). Uses the daemon's config (domain, QoS
// profile file, topic names). Prints one JSON object per result on stdout.
//
//   late-bias [--timeout S]  a front-end started after the first block: a
//                            TRANSIENT_LOCAL keep-last-1 reader of every
//                            ssr/bias/<radar>; prints the sample each radar
//                            delivered and how long after the reader was
//                            created. Exit 0 when every radar delivered one.
//   bad-input [--timeout S]  live (unsequenced) samples the daemon must refuse
//                            and count without stopping — a plot whose radar
//                            field contradicts its topic, NaN range, azimuth
//                            400°, negative range, a track with NaN velocity —
//                            and one good live plot that must come out
//                            corrected. Exit 0 when the status shows them
//                            counted and the good plot came back.
//   sink [--timeout S]       a consumer of tracker/corrected_plots that takes
//                            samples for S seconds, printing "matched" once
//                            its reader matched; the test stops it with
//                            SIGSTOP (a stuck tracker) to show the daemon's
//                            writer is not blocked by it. Prints the count.
// DDS Security (tests/dds/security_test.py), credentials from the
// config's dds.security (absent: none):
//   publish-plots --radar R [--count N]  a live front-end: N plots on
//                            ssr/plots/R once matched. Prints whether the
//                            writer was created (a secured participant whose
//                            permissions do not allow the topic is refused
//                            there) and matched. Exit 0 when it wrote them.
//   forge-control --stream HEX           StreamControl END_OF_STREAM of stream
//                            HEX, last_seq 0, written every 100 ms for
//                            --timeout S whether matched or not.
//   rogue-outputs --radar R              a forger of the service's outputs: a
//                            CorrectedPlot (input.radar "ROGUE") and a
//                            BiasEstimate of R (range_bias_m 12345) every
//                            100 ms for --timeout S.
//   tracker-sink [--timeout S]           a tracker: reads corrected plots and
//                            every radar's estimates for S s; prints "ready",
//                            then the counts, the rogue ones apart.
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/service.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/config.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace ssrbias;
using namespace ssrbias::dds;
using Clock = std::chrono::steady_clock;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

template <class Msg, class On>
class TakeListener final : public fdds::DataReaderListener {
 public:
  explicit TakeListener(On on) : on_(std::move(on)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) on_(sample_);
    }
  }

 private:
  On on_;
  Msg sample_;
};

template <class Msg, class On>
std::unique_ptr<fdds::DataReaderListener> Listen(On on) {
  return std::make_unique<TakeListener<Msg, On>>(std::move(on));
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

int LateBias(const io::ServiceConfig& cfg, double timeout_s) {
  const auto& radars = cfg.pipeline.network.radars;
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::optional<msg::BiasEstimate>> got(radars.size());
  std::vector<double> after_s(radars.size(), 0.0);
  std::vector<int> samples(radars.size(), 0);
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe"));
  const auto created = Clock::now();
  std::vector<fdds::DataReader*> readers;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    listeners.push_back(Listen<msg::BiasEstimate>([&, r](const msg::BiasEstimate& b) {
      std::lock_guard<std::mutex> lock(m);
      ++samples[r];
      if (got[r]) return;  // the first one must be the current estimate
      got[r] = b;
      after_s[r] = std::chrono::duration<double>(Clock::now() - created).count();
      cv.notify_all();
    }));
    readers.push_back(p.CreateOutputReader(p.Topic<msg::BiasEstimatePubSubType>(BiasTopic(cfg.dds, radars[r].id)),
                                     kBiasReaderProfile, listeners.back().get(), fdds::StatusMask::data_available()));
  }
  // Discovery time, to tell it apart from the delivery of the historical sample.
  std::vector<double> matched_s(radars.size(), -1.0);
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (WaitForWriters(readers[r], 1, std::chrono::milliseconds{static_cast<int>(timeout_s * 1000)})) {
      matched_s[r] = std::chrono::duration<double>(Clock::now() - created).count();
    }
  }
  std::unique_lock<std::mutex> lock(m);
  const bool all = cv.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    for (const auto& g : got) {
      if (!g) return false;
    }
    return true;
  });
  // Anything older would follow at once: give it the time to show up.
  lock.unlock();
  std::this_thread::sleep_for(std::chrono::milliseconds{300});
  lock.lock();
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (!got[r]) {
      std::printf("{\"radar\": \"%s\", \"received\": false}\n", radars[r].id.c_str());
      continue;
    }
    const msg::BiasEstimate& b = *got[r];
    std::printf(
        "{\"radar\": \"%s\", \"received\": true, \"samples\": %d, \"after_s\": %s, \"matched_after_s\": %s, \"block\": %lld, \"time_s\": %s, "
        "\"range_bias_m\": %s, \"range_gain\": %s, \"azimuth_bias_deg\": %s, \"valid\": %s}\n",
        b.radar().c_str(), samples[r], Num(after_s[r]).c_str(), Num(matched_s[r]).c_str(), static_cast<long long>(b.block()), Num(b.time_s()).c_str(),
        Num(b.range_bias_m()).c_str(), Num(b.range_gain()).c_str(), Num(b.azimuth_bias_deg()).c_str(),
        b.valid() ? "true" : "false");
  }
  std::fflush(stdout);
  lock.unlock();
  p.DeleteEndpoints();
  return all ? 0 : 1;
}

int BadInput(const io::ServiceConfig& cfg, double timeout_s) {
  const auto& radars = cfg.pipeline.network.radars;
  if (radars.size() < 2) {
    std::fprintf(stderr, "bad-input needs two radars\n");
    return 2;
  }
  std::mutex m;
  std::condition_variable cv;
  std::optional<msg::ServiceStatus> status;
  int good_back = 0;     // the good plot, corrected (a clock outlier: far after the replay)
  int as_measured = 0;   // the bad plots, forwarded as measured (in-line guarantee)
  constexpr double kGoodTime = 9.0e6;  // later than any replayed plot: not "time backwards"
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe"));
  listeners.push_back(Listen<msg::ServiceStatus>([&](const msg::ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(m);
    status = s;
    cv.notify_all();
  }));
  auto* status_reader = p.CreateOutputReader(p.Topic<msg::ServiceStatusPubSubType>(cfg.dds.status_topic), kStatusReaderProfile,
                                       listeners.back().get(), fdds::StatusMask::data_available());
  listeners.push_back(Listen<msg::CorrectedPlot>([&](const msg::CorrectedPlot& c) {
    std::lock_guard<std::mutex> lock(m);
    if (c.input().stream() == 0 && c.input().time_s() == kGoodTime) {
      if (IsCorrected(static_cast<PlotStatus>(c.status()))) ++good_back;
      else ++as_measured;
    }
    cv.notify_all();
  }));
  auto* corrected_reader = p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic),
                                          kCorrectedReaderProfile, listeners.back().get(),
                                          fdds::StatusMask::data_available());
  auto* w1 = p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg.dds, radars[0].id)), kInputWriterProfile);
  auto* wt = p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(cfg.dds.tracks_topic), kInputWriterProfile);
  const auto wait = std::chrono::milliseconds{static_cast<int>(timeout_s * 1000)};
  if (!WaitForReaders(w1, 1, wait) || !WaitForReaders(wt, 1, wait) || !WaitForWriters(status_reader, 1, wait) ||
      !WaitForWriters(corrected_reader, 1, wait)) {
    std::printf("{\"error\": \"daemon not matched\"}\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds{500});
  msg::ServiceStatus before;
  {
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, wait, [&] { return status.has_value(); })) {
      std::printf("{\"error\": \"no status\"}\n");
      return 1;
    }
    before = *status;
  }
  const auto at = [](const msg::ServiceStatus& s, Reject r) {
    const auto i = static_cast<std::size_t>(r);
    return i < s.rejected().size() ? s.rejected()[i] : 0;
  };

  msg::Plot plot;
  const auto good = [&] {
    plot = msg::Plot();
    plot.time_s(kGoodTime);
    plot.radar(radars[0].id);
    plot.range_m(150000.0);
    plot.azimuth_deg(45.0);
    plot.track_id("9999");
    plot.flight_level(std::numeric_limits<double>::quiet_NaN());
  };
  good();
  plot.radar(radars[1].id);  // contradicts the topic (ssr/plots/<radars[0]>)
  w1->write(&plot);
  good();
  plot.range_m(std::numeric_limits<double>::quiet_NaN());
  w1->write(&plot);
  good();
  plot.azimuth_deg(400.0);
  w1->write(&plot);
  good();
  plot.range_m(-5.0);
  w1->write(&plot);
  msg::TrackState track;
  track.time_s(kGoodTime);
  track.track_id("9999");
  track.vx_mps(std::numeric_limits<double>::quiet_NaN());
  track.vy_mps(0.0);
  track.x_m(std::numeric_limits<double>::quiet_NaN());
  track.y_m(std::numeric_limits<double>::quiet_NaN());
  wt->write(&track);
  good();
  w1->write(&plot);

  std::unique_lock<std::mutex> lock(m);
  const bool ok = cv.wait_for(lock, wait + std::chrono::seconds{static_cast<int>(cfg.logging.status_period_s) + 1}, [&] {
    const msg::ServiceStatus& s = *status;
    return good_back == 1 && as_measured == 4 && s.invalid_samples() >= before.invalid_samples() + 1 &&
           at(s, Reject::kNotFinite) >= at(before, Reject::kNotFinite) + 1 &&
           at(s, Reject::kAzimuthOutOfRange) >= at(before, Reject::kAzimuthOutOfRange) + 1 &&
           at(s, Reject::kNegativeRange) >= at(before, Reject::kNegativeRange) + 1 &&
           s.tracks_rejected() >= before.tracks_rejected() + 1;
  });
  const msg::ServiceStatus& s = *status;
  std::printf(
      "{\"ok\": %s, \"good_plot_corrected\": %d, \"bad_plots_forwarded_as_measured\": %d, \"invalid_samples\": %lld, \"not_finite\": %lld, "
      "\"azimuth_out_of_range\": %lld, \"negative_range\": %lld, \"tracks_rejected\": %lld}\n",
      ok ? "true" : "false", good_back, as_measured, static_cast<long long>(s.invalid_samples() - before.invalid_samples()),
      static_cast<long long>(at(s, Reject::kNotFinite) - at(before, Reject::kNotFinite)),
      static_cast<long long>(at(s, Reject::kAzimuthOutOfRange) - at(before, Reject::kAzimuthOutOfRange)),
      static_cast<long long>(at(s, Reject::kNegativeRange) - at(before, Reject::kNegativeRange)),
      static_cast<long long>(s.tracks_rejected() - before.tracks_rejected()));
  std::fflush(stdout);
  lock.unlock();
  p.DeleteEndpoints();
  return ok ? 0 : 1;
}

constexpr double kRogueBias = 12345.0;

// Creates an endpoint, or reports the refusal (DdsError) as JSON-able text.
template <class Make>
auto TryCreate(Make make, std::string* error) -> decltype(make()) {
  try {
    return make();
  } catch (const DdsError& e) {
    *error = e.what();
    return nullptr;
  }
}

std::string JsonText(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

int PublishPlots(const io::ServiceConfig& cfg, const std::string& radar, int count, double timeout_s) {
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe-frontend"));
  std::string error;
  auto* w = TryCreate([&] { return p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg.dds, radar)),
                                                  kInputWriterProfile); }, &error);
  if (w == nullptr) {
    std::printf("{\"created\": false, \"error\": %s}\n", JsonText(error).c_str());
    return 3;
  }
  const bool matched = WaitForReaders(w, 1, std::chrono::milliseconds{static_cast<int>(timeout_s * 1000)});
  int written = 0;
  if (matched) {
    msg::Plot plot;
    for (int i = 0; i < count; ++i) {
      plot = msg::Plot();
      plot.time_s(8.0e6 + i);
      plot.radar(radar);
      plot.range_m(150000.0);
      plot.azimuth_deg(45.0);
      plot.track_id("9001");
      plot.flight_level(std::numeric_limits<double>::quiet_NaN());
      if (WriteReliable(w, &plot, nullptr, std::chrono::seconds{5}).ok) ++written;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds{500});  // delivery before the participant goes
  }
  std::printf("{\"created\": true, \"matched\": %s, \"written\": %d}\n", matched ? "true" : "false", written);
  std::fflush(stdout);
  p.DeleteEndpoints();
  return written == count ? 0 : 1;
}

int ForgeControl(const io::ServiceConfig& cfg, std::uint32_t stream, double timeout_s) {
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe-forger"));
  std::string error;
  auto* w = TryCreate([&] { return p.CreateWriter(p.Topic<msg::StreamControlPubSubType>(cfg.dds.control_topic),
                                                  kControlWriterProfile); }, &error);
  if (w == nullptr) {
    std::printf("{\"created\": false, \"error\": %s}\n", JsonText(error).c_str());
    return 3;
  }
  int written = 0;
  fdds::PublicationMatchedStatus st;
  int matched = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  msg::StreamControl c;
  c.kind(msg::CONTROL_END_OF_STREAM);
  c.stream(stream);
  c.last_seq(0);
  while (Clock::now() < end) {
    if (w->write(&c)) ++written;
    if (w->get_publication_matched_status(st) == ReturnCode::RETCODE_OK) matched = std::max(matched, st.current_count);
    std::this_thread::sleep_for(std::chrono::milliseconds{100});
  }
  std::printf("{\"created\": true, \"matched\": %d, \"written\": %d}\n", matched, written);
  std::fflush(stdout);
  p.DeleteEndpoints();
  return 0;
}

int RogueOutputs(const io::ServiceConfig& cfg, const std::string& radar, double timeout_s) {
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe-rogue"));
  std::string corrected_error, bias_error;
  auto* wc = TryCreate([&] {
    return p.CreateWriter(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic), kCorrectedWriterProfile);
  }, &corrected_error);
  auto* wb = TryCreate([&] {
    return p.CreateWriter(p.Topic<msg::BiasEstimatePubSubType>(BiasTopic(cfg.dds, radar)), kBiasWriterProfile);
  }, &bias_error);
  int matched_c = 0, matched_b = 0, written = 0;
  msg::CorrectedPlot c;
  c.input().radar("ROGUE");
  c.input().time_s(1.0);
  c.range_corrected_m(1.0);
  msg::BiasEstimate b;
  b.radar(radar);
  b.range_bias_m(kRogueBias);
  b.valid(true);
  b.status(msg::ESTIMATE_VALID);
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  fdds::PublicationMatchedStatus st;
  while (Clock::now() < end) {
    if (wc != nullptr && wc->write(&c)) ++written;
    if (wb != nullptr && wb->write(&b)) ++written;
    if (wc != nullptr && wc->get_publication_matched_status(st) == ReturnCode::RETCODE_OK)
      matched_c = std::max(matched_c, st.current_count);
    if (wb != nullptr && wb->get_publication_matched_status(st) == ReturnCode::RETCODE_OK)
      matched_b = std::max(matched_b, st.current_count);
    std::this_thread::sleep_for(std::chrono::milliseconds{100});
  }
  std::printf("{\"corrected_created\": %s, \"bias_created\": %s, \"corrected_matched\": %d, \"bias_matched\": %d, "
              "\"written\": %d, \"corrected_error\": %s, \"bias_error\": %s}\n",
              wc ? "true" : "false", wb ? "true" : "false", matched_c, matched_b, written,
              JsonText(corrected_error).c_str(), JsonText(bias_error).c_str());
  std::fflush(stdout);
  p.DeleteEndpoints();
  return 0;
}

int TrackerSink(const io::ServiceConfig& cfg, double timeout_s) {
  std::atomic<long long> corrected{0}, rogue_corrected{0}, bias{0}, rogue_bias{0};
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe-tracker"));
  listeners.push_back(Listen<msg::CorrectedPlot>([&](const msg::CorrectedPlot& c) {
    corrected.fetch_add(1);
    if (c.input().radar() == "ROGUE") rogue_corrected.fetch_add(1);
  }));
  p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic), kCorrectedReaderProfile,
                       listeners.back().get(), fdds::StatusMask::data_available());
  for (const auto& r : cfg.pipeline.network.radars) {
    listeners.push_back(Listen<msg::BiasEstimate>([&](const msg::BiasEstimate& e) {
      bias.fetch_add(1);
      if (e.range_bias_m() == kRogueBias) rogue_bias.fetch_add(1);
    }));
    p.CreateOutputReader(p.Topic<msg::BiasEstimatePubSubType>(BiasTopic(cfg.dds, r.id)), kBiasRecorderProfile,
                         listeners.back().get(), fdds::StatusMask::data_available());
  }
  std::printf("ready\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
  p.DeleteEndpoints();
  std::printf("{\"corrected\": %lld, \"rogue_corrected\": %lld, \"bias\": %lld, \"rogue_bias\": %lld}\n",
              corrected.load(), rogue_corrected.load(), bias.load(), rogue_bias.load());
  return 0;
}

}  // namespace

int Sink(const io::ServiceConfig& cfg, double timeout_s) {
  std::atomic<long long> taken{0};
  auto listener = Listen<msg::CorrectedPlot>([&](const msg::CorrectedPlot&) { taken.fetch_add(1); });
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-dds-probe-sink"));
  auto* reader = p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic),
                                      kCorrectedReaderProfile, listener.get(), fdds::StatusMask::data_available());
  if (!WaitForWriters(reader, 1, std::chrono::seconds{15})) {
    std::fprintf(stderr, "ssrbias-dds-probe: no ssrbiasd (corrected plots unmatched)\n");
    return 1;
  }
  std::printf("matched\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
  p.DeleteEndpoints();
  std::printf("{\"taken\": %lld}\n", taken.load());
  return 0;
}

int main(int argc, char** argv) {
  std::string config_path, command, radar;
  double timeout_s = 5.0;
  int count = 20;
  std::uint32_t stream = 0xdeadbeef;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (a == "--timeout" && i + 1 < argc) {
      timeout_s = std::atof(argv[++i]);
    } else if (a == "--radar" && i + 1 < argc) {
      radar = argv[++i];
    } else if (a == "--count" && i + 1 < argc) {
      count = std::atoi(argv[++i]);
    } else if (a == "--stream" && i + 1 < argc) {
      stream = static_cast<std::uint32_t>(std::strtoul(argv[++i], nullptr, 16));
    } else if (a == "--help") {
      std::puts("usage: ssrbias-dds-probe --config C.yaml (late-bias|bad-input|sink|publish-plots|forge-control|rogue-outputs|tracker-sink) [--timeout S] [--radar R] [--count N] [--stream HEX]");
      return 0;
    } else if (command.empty() && a[0] != '-') {
      command = a;
    } else {
      std::fprintf(stderr, "ssrbias-dds-probe: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (config_path.empty() || command.empty()) {
    std::fprintf(stderr, "usage: ssrbias-dds-probe --config C.yaml (late-bias|bad-input|sink|publish-plots|forge-control|rogue-outputs|tracker-sink) [--timeout S] [--radar R] [--count N] [--stream HEX]\n");
    return 2;
  }
  try {
    const io::ServiceConfig cfg = io::LoadConfig(config_path);
    spdlog::set_default_logger(spdlog::stderr_color_mt("ssrbias-dds-probe"));  // stdout is for the JSON
  RouteFastDdsLogToSpdlog();
    if (command == "late-bias") return LateBias(cfg, timeout_s);
    if (command == "bad-input") return BadInput(cfg, timeout_s);
    if (command == "sink") return Sink(cfg, timeout_s);
    if (command == "publish-plots") return PublishPlots(cfg, radar, count, timeout_s);
    if (command == "forge-control") return ForgeControl(cfg, stream, timeout_s);
    if (command == "rogue-outputs") return RogueOutputs(cfg, radar, timeout_s);
    if (command == "tracker-sink") return TrackerSink(cfg, timeout_s);
    std::fprintf(stderr, "ssrbias-dds-probe: unknown command %s\n", command.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ssrbias-dds-probe: %s\n", e.what());
    return 2;
  }
}
