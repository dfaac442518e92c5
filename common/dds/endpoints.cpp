// Non-template parts of Writer<P> and Reader<P>: entity creation, deletion, writing.
#include <fastdds/dds/log/Log.hpp>

#include "dds/reader.hpp"
#include "dds/writer.hpp"

namespace gaitcast::dds {

const char* to_string(WriteStatus status) {
  switch (status) {
    case WriteStatus::kOk: return "ok";
    case WriteStatus::kOutOfBounds: return "out_of_bounds";
    case WriteStatus::kFailed: return "failed";
  }
  return "?";
}

namespace detail {

fdds::DataWriter* create_writer(Participant& participant, fdds::Topic& topic, StreamKind kind,
                                const std::string& profile, fdds::DataWriterListener* listener,
                                QosSource* source) {
  fdds::DataWriterQos qos = resolve_writer_qos(participant, kind, profile, source);
  apply_ownership(participant.config().ownership, participant.config().ownership_strength, kind, qos);
  fdds::DataWriter* writer =
      participant.publisher().create_datawriter(&topic, qos, listener, fdds::StatusMask::all());
  if (writer == nullptr) {
    throw DdsError("cannot create writer on '" + topic.get_name() + "' (" +
                   (source ? source->description : std::string(to_string(kind))) + ")");
  }
  return writer;
}

void delete_writer(Participant& participant, fdds::DataWriter* writer) {
  if (writer == nullptr) return;
  if (participant.publisher().delete_datawriter(writer) != ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_datawriter failed");
  }
}

bool write_sample(fdds::DataWriter& writer, void* data,
                  eprosima::fastrtps::rtps::WriteParams* params) {
  try {
    return params != nullptr ? writer.write(data, *params) : writer.write(data);
  } catch (...) {
    // Generated getKey() throws when a key exceeds its bound; bounds_violation() should have
    // caught that, but an exception must never escape into the caller's control loop.
    return false;
  }
}

fdds::DataReader* create_reader(Participant& participant, fdds::TopicDescription& topic,
                                StreamKind kind, const std::string& profile,
                                fdds::DataReaderListener* listener, QosSource* source) {
  fdds::DataReaderQos qos = resolve_reader_qos(participant, kind, profile, source);
  apply_ownership(participant.config().ownership, kind, qos);
  fdds::DataReader* reader =
      participant.subscriber().create_datareader(&topic, qos, listener, fdds::StatusMask::all());
  if (reader == nullptr) {
    throw DdsError("cannot create reader on '" + topic.get_name() + "' (" +
                   (source ? source->description : std::string(to_string(kind))) + ")");
  }
  return reader;
}

void delete_reader(Participant& participant, fdds::DataReader* reader) {
  if (reader == nullptr) return;
  // delete_datareader removes the RTPS reader under its lock, so no callback is running on
  // return; the listener may be destroyed right after.
  if (participant.subscriber().delete_datareader(reader) != ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_datareader failed");
  }
}

}  // namespace detail
}  // namespace gaitcast::dds
