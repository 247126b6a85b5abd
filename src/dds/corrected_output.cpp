// The service's outputs on DDS (corrected_output.hpp).
#include "ssrbias/dds/corrected_output.hpp"

#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/topics.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <spdlog/spdlog.h>

namespace ssrbias::dds {

void OutputListener::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  readers_.store(s.current_count, std::memory_order_relaxed);
  spdlog::debug("{}: {} reader(s) matched", topic_, s.current_count);
}

bool CheckedWriter::Write(fdds::DataWriter* writer, void* sample, const char* what) {
  const WriteResult w = WriteReliable(writer, sample, stopping_, std::chrono::seconds{10});
  const auto now = LogRateLimiter::Clock::now();
  if (w.retries > 0) {
    retries_.fetch_add(w.retries, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (limiter_->Allow("write", "readers behind", now, &suppressed)) {
      spdlog::warn("{}: readers behind, write retried {} time(s) ({} similar suppressed)", what, w.retries,
                   suppressed);
    }
  }
  if (!w.ok) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (!stopping_->load() && limiter_->Allow("write", "write refused", now, &suppressed)) {
      spdlog::error("{}: write() refused for 10 s (a reader is stuck): sample dropped ({} similar suppressed)", what,
                    suppressed);
    }
    return false;
  }
  return true;
}

CorrectedOutput::CorrectedOutput(const io::ServiceConfig& cfg, CheckedWriter* writer)
    : cfg_(cfg),
      writer_(writer),
      single_listener_(cfg.dds.corrected_topic),
      batch_listener_(cfg.dds.corrected_batches_topic) {
  pending_.plots().reserve(kBatchPlots);
}

void CorrectedOutput::Open(Participant& p) {
  // Live, a consumer that stops must not block the writer (KEEP_LAST);
  // a replay's recorder must get everything (KEEP_ALL back-pressure).
  const bool replay = cfg_.dds.mode == io::DaemonMode::kReplay;
  const fdds::StatusMask mask = fdds::StatusMask::publication_matched();
  single_ = p.CreateOutputWriter(p.Topic<msg::CorrectedPlotPubSubType>(cfg_.dds.corrected_topic),
                                 replay ? kCorrectedReplayWriterProfile : kCorrectedWriterProfile, &single_listener_,
                                 mask);
  batch_ = p.CreateOutputWriter(p.Topic<msg::CorrectedPlotBatchPubSubType>(cfg_.dds.corrected_batches_topic),
                                replay ? kCorrectedBatchReplayWriterProfile : kCorrectedBatchWriterProfile,
                                &batch_listener_, mask);
}

bool CorrectedOutput::Forward(const CorrectedPlot& corrected, const msg::Plot& input, RadarIndex radar) {
  ToMsg(corrected, input, &sample_);
  if (!sample_.input().radar().size() && radar >= 0) {
    sample_.input().radar(cfg_.pipeline.network.radars[static_cast<std::size_t>(radar)].id);
  }
  const bool to_batch = batch_listener_.readers() > 0;
  const bool to_single = single_listener_.readers() > 0 || !to_batch;
  bool out = false;
  if (to_single && writer_->Write(single_, &sample_, "tracker/corrected_plots")) out = true;
  if (to_batch) {
    pending_.plots().push_back(sample_);
    if (!to_single) out = true;  // counted when the batch is written
    if (pending_.plots().size() >= kBatchPlots) Flush();
  }
  return out;
}

void CorrectedOutput::Flush() {
  if (pending_.plots().empty()) return;
  if (writer_->Write(batch_, &pending_, "tracker/corrected_plot_batches")) {
    batches_out_.fetch_add(1, std::memory_order_relaxed);
  }
  pending_.plots().clear();
}

}  // namespace ssrbias::dds
