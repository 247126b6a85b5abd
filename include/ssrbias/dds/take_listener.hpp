// A DataReaderListener that takes every valid sample and hands it to a
// callable (Fast DDS examples: the listener only hands over; never write
// from inside it). Shared by the replay's recorder and the ASTERIX bridge.
#pragma once

#include "ssrbias/dds/entities.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <memory>
#include <utility>

namespace ssrbias::dds {

template <class Msg, class On>
class TakeListener final : public fdds::DataReaderListener {
 public:
  explicit TakeListener(On on) : on_(std::move(on)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_(sample_);
    }
  }

 private:
  On on_;
  Msg sample_;
};

template <class Msg, class On>
std::unique_ptr<fdds::DataReaderListener> MakeListener(On on) {
  return std::make_unique<TakeListener<Msg, On>>(std::move(on));
}

}  // namespace ssrbias::dds
