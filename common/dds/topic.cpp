#include "dds/topic.hpp"

#include <fastdds/dds/log/Log.hpp>

#include "dds/id_filter.hpp"
#include "dds/id_filter_factory.hpp"

namespace gaitcast::dds::detail {

fdds::Topic* create_topic(Participant& participant, fdds::TypeSupport type,
                          const std::string& topic_name) {
  std::lock_guard<std::mutex> lock(participant.entity_mutex());
  fdds::DomainParticipant& dp = participant.get();
  const std::string type_name = type.get_type_name();
  if (dp.find_type(type_name).empty()) {
    // Must be set before register_type. Cyclone DDS 0.10 rejects endpoints announcing
    // Fast DDS's TypeInformation; without it matching is by type name.
    const bool announce = participant.config().send_type_information;
    type->auto_fill_type_information(announce);
    type->auto_fill_type_object(announce);
    if (type.register_type(&dp) != ReturnCode::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
  }
  if (dp.lookup_topicdescription(topic_name) != nullptr) {
    throw DdsError("topic '" + topic_name + "' already exists on participant '" +
                   participant.config().name + "': share one Topic object instead");
  }
  fdds::Topic* topic = dp.create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic '" + topic_name + "'");
  return topic;
}

void delete_topic(Participant& participant, fdds::Topic* topic) {
  if (topic == nullptr) return;
  std::lock_guard<std::mutex> lock(participant.entity_mutex());
  if (participant.get().delete_topic(topic) != ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_topic failed (endpoints still using it?)");
  }
}

fdds::ContentFilteredTopic* create_filtered_topic(Participant& participant, fdds::Topic* topic,
                                                  const std::string& name,
                                                  const std::string& expression,
                                                  const std::vector<std::string>& parameters) {
  // The id filter (id_filter.hpp), not Fast DDS's DDSSQL one: checked here first so that a
  // refused expression gets a message rather than a null topic.
  const std::string type_name = topic->get_type_name();
  const auto field = id_field_of(type_name);
  if (!field) throw DdsError("cannot filter topic '" + topic->get_name() + "': type " + type_name + " has no id field");
  std::string error;
  const auto spec = parse_id_filter(expression, parameters, error);
  if (!spec) throw DdsError("content filter '" + name + "' (" + expression + "): " + error);
  if (spec->field != *field) {
    throw DdsError("content filter '" + name + "' (" + expression + "): " + type_name + " can be filtered on " +
                   *field + " only");
  }
  std::lock_guard<std::mutex> lock(participant.entity_mutex());
  if (!ensure_id_filter_registered(participant.get())) {
    throw DdsError("cannot register the content filter class " + std::string(kIdFilterClass));
  }
  fdds::ContentFilteredTopic* filtered =
      participant.get().create_contentfilteredtopic(name, topic, expression, parameters, kIdFilterClass);
  if (filtered == nullptr) {
    throw DdsError("cannot create content filter '" + name + "' (" + expression +
                   ") on topic '" + topic->get_name() + "'");
  }
  return filtered;
}

void delete_filtered_topic(Participant& participant, fdds::ContentFilteredTopic* topic) {
  if (topic == nullptr) return;
  std::lock_guard<std::mutex> lock(participant.entity_mutex());
  if (participant.get().delete_contentfilteredtopic(topic) != ReturnCode::RETCODE_OK) {
    EPROSIMA_LOG_ERROR(GAITCAST_DDS, "delete_contentfilteredtopic failed");
  }
}

}  // namespace gaitcast::dds::detail
