#pragma once
/// @file reader.hpp
/// @brief Reader<P>: owns one DataReader; each valid sample goes to a callback, counted.
///
///   dds::Reader<msg::JointStatePubSubType> reader(topic, dds::StreamKind::kSensor,
///       [&](msg::JointState&& s, const fdds::SampleInfo&) { queue.push(std::move(s)); });
///
/// The callback runs on a Fast DDS thread (a transport receive thread, or the writer's own
/// thread for a writer in the same process), one call at a time per reader. It must only hand the sample off (queue, latest-value slot) and return: no
/// computation, no blocking, and no DDS calls on this reader. Exceptions it throws are caught
/// and counted, never propagated into Fast DDS.

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/endpoint_qos.hpp"
#include "dds/endpoint_status.hpp"
#include "dds/message_bounds.hpp"
#include "dds/topic.hpp"

namespace gaitcast::dds {

namespace detail {
fdds::DataReader* create_reader(Participant& participant, fdds::TopicDescription& topic,
                                StreamKind kind, const std::string& profile,
                                fdds::DataReaderListener* listener, QosSource* source);
void delete_reader(Participant& participant, fdds::DataReader* reader);
}  // namespace detail

template <class P>
class Reader {
 public:
  using Sample = typename P::type;
  using Callback = std::function<void(Sample&& sample, const fdds::SampleInfo& info)>;

  /// Throws DdsError. `profile`: an XML data_reader profile instead of the kind's default.
  Reader(const Topic<P>& topic, StreamKind kind, Callback on_sample,
         const std::string& profile = {})
      : Reader(topic.participant(), topic.state(), topic.get(), kind, std::move(on_sample),
               profile) {}
  /// Reads through a content filter (e.g. only this client's replies, or one shard's subjects).
  Reader(const FilteredTopic<P>& topic, StreamKind kind, Callback on_sample,
         const std::string& profile = {})
      : Reader(topic.participant(), topic.state(), topic.get(), kind, std::move(on_sample),
               profile) {}

  ReaderCounters counters() const { return state_->listener.counters(); }
  int matched_writers() const { return state_->listener.matches().count(); }
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const {
    return state_->listener.matches().wait_for(count, timeout);
  }
  const std::string& qos_source() const { return state_->qos_source.description; }
  fdds::DataReader& get() const { return *state_->reader; }

 private:
  class Listener : public ReaderStatusListener {
   public:
    explicit Listener(Callback cb) : callback_(std::move(cb)) {}

    void on_data_available(fdds::DataReader* reader) override {
      std::lock_guard<std::mutex> lock(take_mutex_);
      fdds::SampleInfo info;
      for (;;) {
        try {
          if (reader->take_next_sample(&sample_, &info) != ReturnCode::RETCODE_OK) break;
        } catch (...) {  // a malformed payload; nothing to hand over
          ++callback_errors_;
          continue;
        }
        if (!info.valid_data) {
          ++not_valid_data_;
          continue;
        }
        if (bounds_violation(sample_) != nullptr) {
          ++out_of_bounds_;
          continue;
        }
        ++received_;
        try {
          callback_(std::move(sample_), info);
        } catch (...) {
          ++callback_errors_;
        }
      }
    }

   private:
    Callback callback_;
    std::mutex take_mutex_;
    Sample sample_;  // reused: take deserializes every member into it
  };

  struct State {
    State(ParticipantPtr p, std::shared_ptr<void> keep, Callback cb)
        : participant(std::move(p)), description(std::move(keep)), listener(std::move(cb)) {}
    // Deleting the DataReader first guarantees no listener call is in flight afterwards.
    ~State() { detail::delete_reader(*participant, reader); }
    ParticipantPtr participant;
    std::shared_ptr<void> description;  // keeps the (filtered) topic alive
    Listener listener;
    QosSource qos_source;
    fdds::DataReader* reader = nullptr;
  };

  Reader(const ParticipantPtr& participant, std::shared_ptr<void> keep,
         fdds::TopicDescription& description, StreamKind kind, Callback on_sample,
         const std::string& profile)
      : state_(std::make_unique<State>(participant, std::move(keep), std::move(on_sample))) {
    state_->reader = detail::create_reader(*participant, description, kind, profile,
                                           &state_->listener, &state_->qos_source);
  }

  std::unique_ptr<State> state_;  // behind a pointer: Fast DDS keeps the listener's address
};

}  // namespace gaitcast::dds
