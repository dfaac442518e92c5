#pragma once
/// @file topic.hpp
/// @brief Typed Topic and ContentFilteredTopic handles (shared, RAII).
///
/// A Topic<P> is created once per participant and name, and copied to every Writer/Reader that
/// uses it; the DDS topic is deleted when the last copy goes (after its writers and readers).
/// P is a fastddsgen PubSubType (e.g. gaitcast::msg::JointStatePubSubType).

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/participant.hpp"

namespace gaitcast::dds {

namespace detail {

/// Registers `type` on the participant (once per type name), honouring
/// ParticipantConfig::send_type_information, and creates the topic. Throws DdsError.
fdds::Topic* create_topic(Participant& participant, fdds::TypeSupport type,
                          const std::string& topic_name);
void delete_topic(Participant& participant, fdds::Topic* topic);
fdds::ContentFilteredTopic* create_filtered_topic(Participant& participant, fdds::Topic* topic,
                                                  const std::string& name,
                                                  const std::string& expression,
                                                  const std::vector<std::string>& parameters);
void delete_filtered_topic(Participant& participant, fdds::ContentFilteredTopic* topic);

struct TopicState {
  ParticipantPtr participant;
  fdds::Topic* topic = nullptr;
  /// Payloads of this type that could not be deserialized (see CountingType).
  std::shared_ptr<std::atomic<std::uint64_t>> deserialize_failures =
      std::make_shared<std::atomic<std::uint64_t>>(0);
  ~TopicState() { delete_topic(*participant, topic); }
};

/// The generated type plus a count of payloads it could not deserialize. Fast DDS 2.9 drops
/// such a sample inside take() (it only logs an error), so a reader never sees it: a foreign
/// writer using our type name with another layout would otherwise go unnoticed.
///
/// And getKey made thread-safe. The generated getKey serializes the key into m_keyBuffer and
/// hashes it with m_md5, both members of the one registered type object, and Fast DDS 2.9
/// calls it before taking any lock (DataWriterImpl::create_new_change_with_params). Two
/// threads writing a keyed type at once, as the estimator's workers do with GaitState, then
/// get each other's or a mixed key hash: the sample goes out under a bogus instance, and the
/// writer's keep-last history keeps every bogus instance (its key payload and up to `depth`
/// samples) until the writer is deleted (measured: docs/reliability.md, "Estimator memory").
template <class P>
class CountingType : public P {
 public:
  explicit CountingType(std::shared_ptr<std::atomic<std::uint64_t>> failures) : failures_(std::move(failures)) {}
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return P::getKey(data, handle, force_md5);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = P::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) failures_->fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

 private:
  std::shared_ptr<std::atomic<std::uint64_t>> failures_;
  std::mutex key_mutex_;
};

struct FilteredTopicState {
  std::shared_ptr<TopicState> parent;
  fdds::ContentFilteredTopic* topic = nullptr;
  ~FilteredTopicState() { delete_filtered_topic(*parent->participant, topic); }
};

}  // namespace detail

template <class P>
class FilteredTopic;

template <class P>
class Topic {
 public:
  using Sample = typename P::type;

  /// Throws DdsError (e.g. the participant already has a topic with this name).
  Topic(ParticipantPtr participant, const std::string& name)
      : state_(std::make_shared<detail::TopicState>()) {
    // Constructing a sample registers the generated TypeObjects (-typeobject), which
    // content filters look up by type name.
    [[maybe_unused]] const Sample probe;
    state_->participant = std::move(participant);
    state_->topic = detail::create_topic(
        *state_->participant, fdds::TypeSupport(new detail::CountingType<P>(state_->deserialize_failures)), name);
  }

  /// A content-filtered view for readers, e.g. filtered("gaitcast/horizon/reply/c1",
  /// "client_id = %0", {"'c1'"}) (string parameters need single quotes). The filter is the id
  /// filter (id_filter.hpp: '=' / LIKE terms on the type's id field joined by OR); anything
  /// else throws DdsError.
  FilteredTopic<P> filtered(const std::string& name, const std::string& expression,
                            const std::vector<std::string>& parameters) const {
    return FilteredTopic<P>(state_, name, expression, parameters);
  }

  fdds::Topic& get() const { return *state_->topic; }
  std::string name() const { return state_->topic->get_name(); }
  /// Received payloads of this type that did not deserialize (dropped by Fast DDS), counted
  /// when this Topic registered the type on its participant (the first Topic of the type).
  std::uint64_t deserialize_failures() const { return state_->deserialize_failures->load(); }
  const ParticipantPtr& participant() const { return state_->participant; }
  const std::shared_ptr<detail::TopicState>& state() const { return state_; }

 private:
  std::shared_ptr<detail::TopicState> state_;
};

template <class P>
class FilteredTopic {
 public:
  using Sample = typename P::type;

  fdds::ContentFilteredTopic& get() const { return *state_->topic; }
  const ParticipantPtr& participant() const { return state_->parent->participant; }
  const std::shared_ptr<detail::FilteredTopicState>& state() const { return state_; }

 private:
  friend class Topic<P>;
  FilteredTopic(std::shared_ptr<detail::TopicState> parent, const std::string& name,
                const std::string& expression, const std::vector<std::string>& parameters)
      : state_(std::make_shared<detail::FilteredTopicState>()) {
    state_->parent = std::move(parent);
    state_->topic = detail::create_filtered_topic(*state_->parent->participant,
                                                  state_->parent->topic, name, expression,
                                                  parameters);
  }

  std::shared_ptr<detail::FilteredTopicState> state_;
};

}  // namespace gaitcast::dds
