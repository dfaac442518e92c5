#pragma once
/// @file endpoint_status.hpp
/// @brief Listener halves shared by every Writer<T>/Reader<T>: matching and error counters.
///
/// Fast DDS calls these from its own threads (discovery, transport receive). They only update
/// atomics and wake waiters; they never throw.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

namespace gaitcast::dds {

namespace fdds = eprosima::fastdds::dds;

/// Counts matched peers and lets a thread wait for a number of them.
class MatchTracker {
 public:
  void update(int current_count);
  int count() const;
  /// True once at least `n` peers are matched; false on timeout.
  bool wait_for(int n, std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

struct WriterCounters {
  std::uint64_t written = 0;           ///< samples accepted by DataWriter::write
  std::uint64_t out_of_bounds = 0;     ///< refused before writing: an IDL bound is exceeded
  std::uint64_t failed = 0;            ///< DataWriter::write returned an error or threw
  std::uint64_t incompatible_qos = 0;  ///< readers seen whose QoS cannot match ours
  int matched_readers = 0;
};

class WriterStatusListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter* writer,
                              const fdds::PublicationMatchedStatus& status) override;
  void on_offered_incompatible_qos(fdds::DataWriter* writer,
                                   const fdds::OfferedIncompatibleQosStatus& status) override;

  WriterCounters counters() const;
  const MatchTracker& matches() const { return matches_; }

  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> out_of_bounds{0};
  std::atomic<std::uint64_t> failed{0};

 private:
  MatchTracker matches_;
  std::atomic<std::uint64_t> incompatible_qos_{0};
};

struct ReaderCounters {
  std::uint64_t received = 0;          ///< valid samples handed to the callback
  std::uint64_t not_valid_data = 0;    ///< infos without data (instance disposed/unregistered)
  std::uint64_t out_of_bounds = 0;     ///< dropped: breaks an IDL bound (foreign writer)
  std::uint64_t callback_errors = 0;   ///< the callback threw; the sample was dropped
  std::uint64_t lost = 0;              ///< on_sample_lost total (best effort gaps, overruns)
  std::uint64_t rejected = 0;          ///< on_sample_rejected total (resource limits)
  std::uint64_t incompatible_qos = 0;  ///< writers seen whose QoS cannot match ours
  int matched_writers = 0;
};

class ReaderStatusListener : public fdds::DataReaderListener {
 public:
  void on_subscription_matched(fdds::DataReader* reader,
                               const fdds::SubscriptionMatchedStatus& status) override;
  void on_sample_lost(fdds::DataReader* reader, const fdds::SampleLostStatus& status) override;
  void on_sample_rejected(fdds::DataReader* reader,
                          const eprosima::fastrtps::SampleRejectedStatus& status) override;
  void on_requested_incompatible_qos(fdds::DataReader* reader,
                                     const fdds::RequestedIncompatibleQosStatus& status) override;

  ReaderCounters counters() const;
  const MatchTracker& matches() const { return matches_; }

 protected:
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> not_valid_data_{0};
  std::atomic<std::uint64_t> out_of_bounds_{0};
  std::atomic<std::uint64_t> callback_errors_{0};

 private:
  MatchTracker matches_;
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> incompatible_qos_{0};
};

}  // namespace gaitcast::dds
