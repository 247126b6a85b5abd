// Topic and QoS-profile names of the DDS interface (docs/design.md "DDS"). No Fast DDS
// header here: the names are plain strings.
//
// Topic names come from the config (io::DdsConfig), the two service topics
// that are not in docs/design.md's table included:
//   dds.control_topic (ssrbias/control)  StreamControl  replay -> daemon (end of a replayed stream)
//   dds.status_topic  (ssrbias/status)   ServiceStatus  daemon -> anyone (counters; end-of-stream summary)
//
// QoS lives in the XML profile file named by dds.profiles_file; each endpoint
// is created from the profile named here, so a site tunes QoS without code.
#pragma once

#include "ssrbias/io/config.hpp"

#include <string>

namespace ssrbias::dds {

// DataWriter / DataReader profile names (config/dds_profiles*.xml).
inline constexpr const char* kInputWriterProfile = "ssrbias_input_writer";      // plots, tracks
inline constexpr const char* kFrontendWriterProfile = "ssrbias_frontend_writer";  // live front-end: never blocks
inline constexpr const char* kInputReaderProfile = "ssrbias_input_reader";
// Batches: the same QoS with a short history (a sample holds up to 256 plots).
inline constexpr const char* kBatchWriterProfile = "ssrbias_batch_writer";                  // replay
inline constexpr const char* kFrontendBatchWriterProfile = "ssrbias_frontend_batch_writer"; // live front-end
inline constexpr const char* kBatchReaderProfile = "ssrbias_batch_reader";
inline constexpr const char* kCorrectedBatchWriterProfile = "ssrbias_corrected_batch_writer";
inline constexpr const char* kCorrectedBatchReplayWriterProfile = "ssrbias_corrected_batch_writer_replay";
inline constexpr const char* kCorrectedBatchReaderProfile = "ssrbias_corrected_batch_reader";
inline constexpr const char* kCorrectedWriterProfile = "ssrbias_corrected_writer";  // live: never blocks
inline constexpr const char* kCorrectedReplayWriterProfile = "ssrbias_corrected_writer_replay";  // replay: zero loss
inline constexpr const char* kCorrectedReaderProfile = "ssrbias_corrected_reader";
inline constexpr const char* kBiasWriterProfile = "ssrbias_bias_writer";
inline constexpr const char* kBiasReaderProfile = "ssrbias_bias_reader";        // a front-end: current estimate
inline constexpr const char* kBiasRecorderProfile = "ssrbias_bias_recorder";    // every block
inline constexpr const char* kControlWriterProfile = "ssrbias_control_writer";
inline constexpr const char* kControlReaderProfile = "ssrbias_control_reader";
inline constexpr const char* kStatusWriterProfile = "ssrbias_status_writer";
inline constexpr const char* kStatusReaderProfile = "ssrbias_status_reader";

inline std::string PlotsTopic(const io::DdsConfig& dds, const std::string& radar_id) {
  return dds.plots_topic_prefix + radar_id;
}
inline std::string PlotBatchesTopic(const io::DdsConfig& dds, const std::string& radar_id) {
  return dds.plot_batches_topic_prefix + radar_id;
}
inline std::string BiasTopic(const io::DdsConfig& dds, const std::string& radar_id) {
  return dds.bias_topic_prefix + radar_id;
}

}  // namespace ssrbias::dds
