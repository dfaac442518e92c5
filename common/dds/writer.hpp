#pragma once
/// @file writer.hpp
/// @brief Writer<P>: owns one DataWriter on a Topic<P>, checks IDL bounds, counts outcomes.
///
///   auto participant = dds::Participant::create({.domain_id = 7});
///   dds::Topic<msg::JointStatePubSubType> topic(participant, dds::kJointStateTopic);
///   dds::Writer<msg::JointStatePubSubType> writer(topic, dds::StreamKind::kSensor);
///   writer.write(sample);
///
/// write() may be called from several threads at once (the estimator's workers share one
/// GaitState writer): Fast DDS serialises the history under the writer's lock, and the key
/// hash, which Fast DDS computes before taking it, is serialised by the registered type
/// (detail::CountingType::getKey, topic.hpp). The counters are then only approximately ordered.
/// With synchronous publishing and readers in the same process, readers' callbacks may run
/// inside write().

#include <chrono>
#include <memory>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastrtps/rtps/common/WriteParams.h>

#include "dds/endpoint_qos.hpp"
#include "dds/endpoint_status.hpp"
#include "dds/message_bounds.hpp"
#include "dds/topic.hpp"

namespace gaitcast::dds {

enum class WriteStatus {
  kOk,
  kOutOfBounds,  ///< a string/sequence exceeds its IDL bound; nothing was sent
  kFailed,       ///< DataWriter::write failed (e.g. reliable history full past max_blocking_time)
};
const char* to_string(WriteStatus status);

namespace detail {
fdds::DataWriter* create_writer(Participant& participant, fdds::Topic& topic, StreamKind kind,
                                const std::string& profile, fdds::DataWriterListener* listener,
                                QosSource* source);
void delete_writer(Participant& participant, fdds::DataWriter* writer);
/// Calls DataWriter::write, turning exceptions (thrown e.g. by generated getKey) into false.
bool write_sample(fdds::DataWriter& writer, void* data, eprosima::fastrtps::rtps::WriteParams* params);
}  // namespace detail

template <class P>
class Writer {
 public:
  using Sample = typename P::type;

  /// `profile`: an XML data_writer profile to use instead of the kind's default. Throws DdsError.
  Writer(Topic<P> topic, StreamKind kind, const std::string& profile = {})
      : state_(std::make_unique<State>(std::move(topic))) {
    state_->writer = detail::create_writer(*state_->topic.participant(), state_->topic.get(),
                                           kind, profile, &state_->listener, &state_->qos_source);
  }

  WriteStatus write(const Sample& sample) { return write_impl(sample, nullptr); }
  /// Also returns the written sample's identity in params.sample_identity() (request/reply).
  WriteStatus write(const Sample& sample, eprosima::fastrtps::rtps::WriteParams& params) {
    return write_impl(sample, &params);
  }

  int matched_readers() const { return state_->listener.matches().count(); }
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    return state_->listener.matches().wait_for(count, timeout);
  }
  WriterCounters counters() const { return state_->listener.counters(); }
  /// "XML profile <name>" or "built-in <kind>", for the start-up log.
  const std::string& qos_source() const { return state_->qos_source.description; }
  fdds::DataWriter& get() const { return *state_->writer; }
  const Topic<P>& topic() const { return state_->topic; }

 private:
  struct State {
    explicit State(Topic<P> t) : topic(std::move(t)) {}
    // Deleting the DataWriter first guarantees no listener call is in flight afterwards.
    ~State() { detail::delete_writer(*topic.participant(), writer); }
    Topic<P> topic;
    WriterStatusListener listener;
    QosSource qos_source;
    fdds::DataWriter* writer = nullptr;
  };

  WriteStatus write_impl(const Sample& sample, eprosima::fastrtps::rtps::WriteParams* params) {
    if (bounds_violation(sample) != nullptr) {
      ++state_->listener.out_of_bounds;
      return WriteStatus::kOutOfBounds;
    }
    // Fast DDS takes void* but only reads the sample.
    if (!detail::write_sample(*state_->writer, const_cast<Sample*>(&sample), params)) {
      ++state_->listener.failed;
      return WriteStatus::kFailed;
    }
    ++state_->listener.written;
    return WriteStatus::kOk;
  }

  std::unique_ptr<State> state_;  // behind a pointer: Fast DDS keeps the listener's address
};

}  // namespace gaitcast::dds
