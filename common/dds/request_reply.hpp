#pragma once
/// @file request_reply.hpp
/// @brief Request/reply over two topics, correlated by related_sample_identity.
///
/// Fast DDS 2.9 has no RPC API. The client writes the request with WriteParams, which returns
/// the sample's identity (writer GUID + sequence number); the service writes the reply with
/// WriteParams::related_sample_identity set to the request's SampleInfo::sample_identity; the
/// client matches SampleInfo::related_sample_identity against its pending requests. The
/// client's reply reader is content-filtered on "client_id = '<id>'" with the id filter
/// (id_filter.hpp): every client receives every reply (writer-side filtering is off,
/// endpoint_qos.cpp) and drops the others' after reading a few bytes of each payload.
///
/// Requirements on the types: Request and Reply both have `client_id` (string) and
/// `request_id` (uint64) members; the service copies both into its reply.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "dds/reader.hpp"
#include "dds/writer.hpp"

namespace gaitcast::dds {

using SampleIdentity = eprosima::fastrtps::rtps::SampleIdentity;

/// Throws DdsError unless `client_id` is 1..32 characters of [A-Za-z0-9_.-] (it is embedded
/// in a filter expression and a topic name).
void check_client_id(const std::string& client_id);

struct RequesterCounters {
  std::uint64_t sent = 0;
  std::uint64_t send_failed = 0;  ///< out of bounds or write error
  std::uint64_t replies = 0;      ///< correlated and handed to wait()
  std::uint64_t timeouts = 0;     ///< wait() gave up
  std::uint64_t orphans = 0;      ///< replies to nothing pending (late after a timeout, restarts)
  std::uint64_t mismatched = 0;   ///< identity matched but request_id did not (must stay 0)
  std::uint64_t foreign = 0;      ///< another client's reply got through the filter (must stay 0)
};

/// Client side. send()/wait() may be used from several threads; each ticket by one waiter.
template <class ReqP, class RepP>
class Requester {
 public:
  using Request = typename ReqP::type;
  using Reply = typename RepP::type;

  Requester(const Topic<ReqP>& request_topic, const Topic<RepP>& reply_topic,
            const std::string& client_id)
      : client_id_((check_client_id(client_id), client_id)),
        state_(std::make_unique<State>(client_id)),
        writer_(request_topic, StreamKind::kRequest),
        reader_(reply_topic.filtered(reply_topic.name() + "/" + client_id, "client_id = %0",
                                     {"'" + client_id + "'"}),
                StreamKind::kReply, [s = state_.get()](Reply&& r, const fdds::SampleInfo& info) {
                  s->on_reply(std::move(r), info.related_sample_identity);
                }) {}

  /// True once a service's request reader and reply writer are both matched.
  bool wait_for_service(std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    return writer_.wait_for_readers(1, timeout) &&
           reader_.wait_for_writers(1, std::chrono::duration_cast<std::chrono::milliseconds>(
                                           deadline - std::chrono::steady_clock::now()));
  }

  /// Writes `request` after setting its client_id and a fresh request_id; returns the ticket
  /// to wait() on, or nullopt when it could not be written.
  std::optional<SampleIdentity> send(Request& request) {
    request.client_id(client_id_);
    eprosima::fastrtps::rtps::WriteParams params;
    std::uint64_t request_id = 0;
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      request_id = ++state_->next_request_id;
    }
    request.request_id(request_id);
    if (writer_.write(request, params) != WriteStatus::kOk) {
      std::lock_guard<std::mutex> lock(state_->mutex);
      ++state_->counters.send_failed;
      return std::nullopt;
    }
    state_->register_pending(params.sample_identity(), request_id);
    return params.sample_identity();
  }

  /// The reply to `ticket`, or nullopt after `timeout` (the ticket is then forgotten).
  std::optional<Reply> wait(const SampleIdentity& ticket, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(state_->mutex);
    auto it = state_->pending.find(ticket);
    if (it == state_->pending.end()) return std::nullopt;
    state_->arrived.wait_for(lock, timeout, [&] { return it->second.reply.has_value(); });
    std::optional<Reply> reply = std::move(it->second.reply);
    state_->pending.erase(it);
    if (!reply) ++state_->counters.timeouts;
    return reply;
  }

  std::optional<Reply> call(Request request, std::chrono::milliseconds timeout) {
    const auto ticket = send(request);
    if (!ticket) return std::nullopt;
    return wait(*ticket, timeout);
  }

  RequesterCounters counters() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->counters;
  }
  const std::string& client_id() const { return client_id_; }
  const Writer<ReqP>& request_writer() const { return writer_; }
  const Reader<RepP>& reply_reader() const { return reader_; }

 private:
  struct Pending {
    std::uint64_t request_id = 0;
    std::optional<Reply> reply;
  };

  struct State {
    explicit State(std::string id) : client_id(std::move(id)) {}

    void register_pending(const SampleIdentity& ticket, std::uint64_t request_id) {
      std::lock_guard<std::mutex> lock(mutex);
      ++counters.sent;
      Pending& p = pending[ticket];
      p.request_id = request_id;
      // The reply can beat send()'s bookkeeping (same-process or shared-memory service).
      auto early_it = early.find(ticket);
      if (early_it != early.end()) {
        accept(p, std::move(early_it->second));
        early.erase(early_it);
      }
    }

    // Reply reader thread.
    void on_reply(Reply&& reply, const SampleIdentity& related) {
      std::lock_guard<std::mutex> lock(mutex);
      if (reply.client_id() != client_id) {
        ++counters.foreign;
        return;
      }
      auto it = pending.find(related);
      if (it != pending.end()) {
        accept(it->second, std::move(reply));
        arrived.notify_all();
        return;
      }
      early.emplace(related, std::move(reply));
      early_order.push_back(related);
      while (early_order.size() > kMaxEarly) {  // never claimed: late or from a past life
        if (early.erase(early_order.front()) > 0) ++counters.orphans;
        early_order.pop_front();
      }
    }

    void accept(Pending& p, Reply&& reply) {
      if (reply.request_id() != p.request_id) {
        ++counters.mismatched;
        return;
      }
      ++counters.replies;
      p.reply = std::move(reply);
    }

    static constexpr std::size_t kMaxEarly = 64;
    const std::string client_id;
    mutable std::mutex mutex;
    std::condition_variable arrived;
    std::uint64_t next_request_id = 0;
    std::map<SampleIdentity, Pending> pending;
    std::map<SampleIdentity, Reply> early;
    std::deque<SampleIdentity> early_order;
    RequesterCounters counters;
  };

  std::string client_id_;
  std::unique_ptr<State> state_;  // declared before reader_: outlives its callbacks
  Writer<ReqP> writer_;
  Reader<RepP> reader_;
};

/// Service side. `on_request` runs on the request reader's DDS thread: it should queue the
/// request for the service's own thread, which later calls reply() with the identity.
template <class ReqP, class RepP>
class Replier {
 public:
  using Request = typename ReqP::type;
  using Reply = typename RepP::type;
  struct Incoming {
    Request request;
    SampleIdentity identity;  ///< pass to reply()
  };
  using Handler = std::function<void(Incoming&& incoming)>;

  Replier(const Topic<ReqP>& request_topic, const Topic<RepP>& reply_topic, Handler on_request)
      : writer_(reply_topic, StreamKind::kReply),
        reader_(request_topic, StreamKind::kRequest,
                [handler = std::move(on_request)](Request&& r, const fdds::SampleInfo& info) {
                  handler(Incoming{std::move(r), info.sample_identity});
                }) {}

  /// Sends `reply` correlated with the request whose identity is `request_identity`.
  /// The caller fills reply.client_id and reply.request_id from the request.
  WriteStatus reply(const Reply& reply, const SampleIdentity& request_identity) {
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity(request_identity);
    return writer_.write(reply, params);
  }

  const Writer<RepP>& reply_writer() const { return writer_; }
  const Reader<ReqP>& request_reader() const { return reader_; }

 private:
  Writer<RepP> writer_;  // before reader_: a request callback may lead to reply() at once
  Reader<ReqP> reader_;
};

}  // namespace gaitcast::dds
