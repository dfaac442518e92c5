// gaitcast::client::Client over the project's DDS layer (common/dds): one participant, the
// subject-filtered events and state readers, the service_status reader and a Requester.
#include "gaitcast/client.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include <gaitcastPubSubTypes.h>

#include "runtime/clock.hpp"
#include "convert.hpp"
#include "dds/reader.hpp"
#include "dds/request_reply.hpp"
#include "dds/topic_names.hpp"

namespace gaitcast::client {

namespace {

using Requester = dds::Requester<msg::HorizonRequestPubSubType, msg::HorizonReplyPubSubType>;

std::string default_client_id() {
  static std::atomic<unsigned> next{0};
  return "client-" + std::to_string(::getpid()) + "-" + std::to_string(next++);
}

/// The freshness rule shared by events and state (docs/method.md G50): absent, none yet,
/// stale, then locked or not.
template <class T>
Result<T> judge(const std::optional<T>& latest, bool writer_matched, std::chrono::milliseconds stale_after,
                const char* what) {
  Result<T> r;
  if (!latest) {
    r.status = writer_matched ? Status::kNoEstimate : Status::kServiceAbsent;
    r.detail = std::string(writer_matched ? "no " : "no writer of ") + what + " yet";
    return r;
  }
  r.value = *latest;
  const std::int64_t age_ns = runtime::mono_ns() - latest->received_mono_ns;
  if (age_ns > static_cast<std::int64_t>(stale_after.count()) * 1'000'000) {
    r.status = writer_matched ? Status::kStale : Status::kServiceAbsent;
    r.detail = std::string(what) + " " + std::to_string(age_ns / 1'000'000) + " ms old" +
               (writer_matched ? "" : ", its writer is gone");
  } else if (latest->locked || latest->bridging_gap) {
    r.status = Status::kOk;
  } else {
    r.status = Status::kNotLocked;
    r.detail = "estimator not locked on";
  }
  return r;
}

}  // namespace

struct Client::Impl {
  struct AsyncRequest {
    std::optional<dds::SampleIdentity> ticket;
    std::chrono::steady_clock::time_point deadline;
    Result<Horizon> early;  ///< the result when nothing was sent
    HorizonCallback done;
  };

  explicit Impl(const Options& o) : options(o) {
    if (o.subject.empty()) throw ClientError("Options::subject is empty");
    if (o.domain < 0 || o.domain > 232) throw ClientError("Options::domain must be 0..232");
    if (o.request_timeout.count() < 0 || o.stale_after.count() <= 0 || o.health_stale_after.count() <= 0) {
      throw ClientError("Options: timeouts must be positive");
    }
    if (options.client_id.empty()) options.client_id = default_client_id();
    try {
      dds::check_client_id(o.subject);  // it goes into a filter expression
      dds::check_client_id(options.client_id);
      dds::ParticipantConfig pc;
      pc.domain_id = static_cast<std::uint32_t>(o.domain);
      pc.profiles_file = o.profiles_file;
      pc.profile = o.profile;
      pc.name = "gaitcast-client";
      pc.loopback_transports = o.shared_memory ? dds::LoopbackTransports::kUdpAndShm : dds::LoopbackTransports::kUdp;
      pc.ownership = o.exclusive_ownership ? dds::Ownership::kExclusive : dds::Ownership::kShared;
      participant = dds::Participant::create(pc);
      const std::vector<std::string> subject_param{"'" + o.subject + "'"};
      events_topic.emplace(participant, dds::kGaitEventsTopic);
      state_topic.emplace(participant, dds::kGaitStateTopic);
      status_topic.emplace(participant, dds::kServiceStatusTopic);
      request_topic.emplace(participant, dds::kHorizonRequestTopic);
      reply_topic.emplace(participant, dds::kHorizonReplyTopic);
      requester.emplace(*request_topic, *reply_topic, options.client_id);
      events_reader.emplace(
          events_topic->filtered(std::string(dds::kGaitEventsTopic) + "/" + o.subject, "subject_id = %0", subject_param),
          dds::StreamKind::kEstimate,
          [this](msg::GaitEvents&& e, const dds::fdds::SampleInfo&) { on_events_sample(e); });
      state_reader.emplace(
          state_topic->filtered(std::string(dds::kGaitStateTopic) + "/" + o.subject, "subject_id = %0", subject_param),
          dds::StreamKind::kEstimate, [this](msg::GaitState&& s, const dds::fdds::SampleInfo&) {
            std::lock_guard<std::mutex> lock(mutex);
            state = detail::to_state(s, runtime::mono_ns());
            ++counters.states;
          });
      status_reader.emplace(*status_topic, dds::StreamKind::kStatus,
                            [this](msg::ServiceStatus&& s, const dds::fdds::SampleInfo&) {
                              std::lock_guard<std::mutex> lock(mutex);
                              health[std::make_pair(std::string(s.service()), std::string(s.instance()))] = detail::to_health(s, runtime::mono_ns());
                              ++counters.statuses;
                            });
    } catch (const std::exception& e) {
      throw ClientError(std::string("gaitcast client: ") + e.what());
    }
    event_thread = std::thread([this] { run_event_callbacks(); });
    request_thread = std::thread([this] { run_async_requests(); });
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stopping = true;
    }
    events_cv.notify_all();
    async_cv.notify_all();
    event_thread.join();
    request_thread.join();
    // The readers (and their DDS callbacks) go before the members they write to.
    events_reader.reset();
    state_reader.reset();
    status_reader.reset();
    requester.reset();
  }

  // DDS thread: store and wake the event thread, nothing more (dds/reader.hpp).
  void on_events_sample(const msg::GaitEvents& e) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      events = detail::to_events(e, runtime::mono_ns());
      ++counters.events;
      if (events_pending && has_events_callback) ++counters.events_coalesced;
      events_pending = true;
    }
    events_cv.notify_one();
  }

  void run_event_callbacks() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      events_cv.wait(lock, [&] { return stopping || events_pending; });
      if (stopping) return;
      events_pending = false;
      const Events latest = *events;
      lock.unlock();
      {
        std::lock_guard<std::mutex> cb_lock(callback_mutex);
        if (events_callback) invoke([&] { events_callback(latest); });
      }
      lock.lock();
    }
  }

  template <class F>
  void invoke(F&& f) {
    try {
      f();
    } catch (...) {  // a user callback must not end the client's thread
      std::lock_guard<std::mutex> lock(mutex);
      ++counters.callback_errors;
    }
  }

  bool service_matched() const {
    return requester->request_writer().matched_readers() > 0 && requester->reply_reader().matched_writers() > 0;
  }

  std::chrono::milliseconds timeout_or_default(std::chrono::milliseconds t) const {
    return t.count() < 0 ? options.request_timeout : t;
  }

  /// Sends the request, or says why not (then `ticket` stays empty).
  Result<Horizon> send(const std::vector<double>& horizons_s, unsigned signals,
                       std::optional<dds::SampleIdentity>* ticket) {
    Result<Horizon> r;
    if (horizons_s.size() > 64) {
      r.status = Status::kBadRequest;
      r.detail = "more than 64 horizons";
      return r;
    }
    if (!service_matched()) {
      r.status = Status::kServiceAbsent;
      r.detail = "no prediction service discovered";
      return r;
    }
    msg::HorizonRequest rq;
    rq.subject_id(options.subject);
    rq.horizons_s(horizons_s);
    rq.signal_mask(signals);
    rq.request_mono_ns(runtime::mono_ns());
    *ticket = requester->send(rq);
    if (!*ticket) {
      r.status = Status::kError;
      r.detail = "request not written";
    }
    return r;
  }

  Result<Horizon> wait(const dds::SampleIdentity& ticket, std::chrono::milliseconds timeout) {
    Result<Horizon> r;
    auto reply = requester->wait(ticket, timeout);
    if (!reply) {
      r.status = Status::kTimedOut;
      r.detail = "no reply within " + std::to_string(timeout.count()) + " ms";
      return r;
    }
    r.status = detail::reply_status(reply->status());
    r.detail = reply->detail();
    r.value = detail::to_horizon(*reply, runtime::mono_ns());
    return r;
  }

  // Request thread: completes async requests in order, each once.
  void run_async_requests() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      async_cv.wait(lock, [&] { return stopping || !async_queue.empty(); });
      if (async_queue.empty()) return;  // stopping, nothing left
      AsyncRequest rq = std::move(async_queue.front());
      async_queue.pop_front();
      const bool closing = stopping;
      lock.unlock();
      Result<Horizon> result = std::move(rq.early);
      if (rq.ticket && closing) {
        result.status = Status::kClosed;
        result.detail = "client destroyed before the reply";
      } else if (rq.ticket) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(rq.deadline - std::chrono::steady_clock::now());
        result = wait(*rq.ticket, std::max(left, std::chrono::milliseconds(0)));
      }
      invoke([&] { rq.done(result); });
      lock.lock();
    }
  }

  Options options;
  dds::ParticipantPtr participant;
  std::optional<dds::Topic<msg::GaitEventsPubSubType>> events_topic;
  std::optional<dds::Topic<msg::GaitStatePubSubType>> state_topic;
  std::optional<dds::Topic<msg::ServiceStatusPubSubType>> status_topic;
  std::optional<dds::Topic<msg::HorizonRequestPubSubType>> request_topic;
  std::optional<dds::Topic<msg::HorizonReplyPubSubType>> reply_topic;

  mutable std::mutex mutex;  // everything below
  std::optional<Events> events;
  std::optional<GaitState> state;
  std::map<std::pair<std::string, std::string>, ServiceHealth> health;
  Counters counters;
  bool events_pending = false, has_events_callback = false, stopping = false;
  std::deque<AsyncRequest> async_queue;
  std::condition_variable events_cv, async_cv;

  std::mutex callback_mutex;  // held while events_callback runs
  EventsCallback events_callback;

  std::optional<Requester> requester;
  std::optional<dds::Reader<msg::GaitEventsPubSubType>> events_reader;
  std::optional<dds::Reader<msg::GaitStatePubSubType>> state_reader;
  std::optional<dds::Reader<msg::ServiceStatusPubSubType>> status_reader;
  std::thread event_thread, request_thread;
};

Client::Client(const Options& options) : impl_(std::make_unique<Impl>(options)) {}
Client::~Client() = default;

bool Client::wait_for_service(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  };
  return impl_->requester->wait_for_service(timeout) && impl_->events_reader->wait_for_writers(1, left());
}

Result<Events> Client::latest_events() const {
  const bool matched = impl_->events_reader->matched_writers() > 0;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return judge(impl_->events, matched, impl_->options.stale_after, "gait events");
}

void Client::on_events(EventsCallback callback) {
  std::lock_guard<std::mutex> cb_lock(impl_->callback_mutex);
  impl_->events_callback = std::move(callback);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->has_events_callback = static_cast<bool>(impl_->events_callback);
}

Result<GaitState> Client::gait_state() const {
  const bool matched = impl_->state_reader->matched_writers() > 0;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return judge(impl_->state, matched, impl_->options.stale_after, "gait state");
}

Result<Horizon> Client::horizon(const std::vector<double>& horizons_s, unsigned signals,
                                std::chrono::milliseconds timeout) {
  std::optional<dds::SampleIdentity> ticket;
  Result<Horizon> r = impl_->send(horizons_s, signals, &ticket);
  if (!ticket) return r;
  return impl_->wait(*ticket, impl_->timeout_or_default(timeout));
}

void Client::horizon_async(const std::vector<double>& horizons_s, HorizonCallback done, unsigned signals,
                           std::chrono::milliseconds timeout) {
  if (!done) throw ClientError("horizon_async needs a callback");
  Impl::AsyncRequest rq;
  rq.deadline = std::chrono::steady_clock::now() + impl_->timeout_or_default(timeout);
  rq.early = impl_->send(horizons_s, signals, &rq.ticket);
  rq.done = std::move(done);
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->async_queue.push_back(std::move(rq));
  }
  impl_->async_cv.notify_one();
}

Result<ServiceHealth> Client::service_health(const std::string& service, const std::string& instance) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Result<ServiceHealth> r;
  auto it = impl_->health.find(std::make_pair(service, instance));
  if (it == impl_->health.end()) {
    r.status = Status::kServiceAbsent;
    r.detail = "no status from " + service + "/" + instance + " yet";
    return r;
  }
  r.value = it->second;
  const std::int64_t age_ns = runtime::mono_ns() - it->second.received_mono_ns;
  r.status = age_ns > static_cast<std::int64_t>(impl_->options.health_stale_after.count()) * 1'000'000 ? Status::kStale
                                                                                                       : Status::kOk;
  if (r.status == Status::kStale) r.detail = "last status " + std::to_string(age_ns / 1'000'000) + " ms ago";
  return r;
}

std::vector<ServiceHealth> Client::services() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<ServiceHealth> out;
  for (const auto& [key, h] : impl_->health) out.push_back(h);
  return out;
}

const std::string& Client::subject() const { return impl_->options.subject; }
const std::string& Client::client_id() const { return impl_->options.client_id; }

Counters Client::counters() const {
  const dds::RequesterCounters rc = impl_->requester->counters();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Counters c = impl_->counters;
  c.requests = rc.sent;
  c.replies = rc.replies;
  c.timeouts = rc.timeouts;
  c.orphan_replies = rc.orphans;
  c.send_failed = rc.send_failed;
  return c;
}

}  // namespace gaitcast::client
