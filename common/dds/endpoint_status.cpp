#include "dds/endpoint_status.hpp"

namespace gaitcast::dds {

void MatchTracker::update(int current_count) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ = current_count;
  }
  changed_.notify_all();
}

int MatchTracker::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

bool MatchTracker::wait_for(int n, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return count_ >= n; });
}

void WriterStatusListener::on_publication_matched(fdds::DataWriter*,
                                                  const fdds::PublicationMatchedStatus& status) {
  matches_.update(status.current_count);
}

void WriterStatusListener::on_offered_incompatible_qos(
    fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& status) {
  incompatible_qos_.store(static_cast<std::uint64_t>(status.total_count));
}

WriterCounters WriterStatusListener::counters() const {
  WriterCounters c;
  c.written = written.load();
  c.out_of_bounds = out_of_bounds.load();
  c.failed = failed.load();
  c.incompatible_qos = incompatible_qos_.load();
  c.matched_readers = matches_.count();
  return c;
}

void ReaderStatusListener::on_subscription_matched(fdds::DataReader*,
                                                   const fdds::SubscriptionMatchedStatus& status) {
  matches_.update(status.current_count);
}

void ReaderStatusListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) {
  lost_.store(static_cast<std::uint64_t>(status.total_count));
}

void ReaderStatusListener::on_sample_rejected(
    fdds::DataReader*, const eprosima::fastrtps::SampleRejectedStatus& status) {
  rejected_.store(static_cast<std::uint64_t>(status.total_count));
}

void ReaderStatusListener::on_requested_incompatible_qos(
    fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& status) {
  incompatible_qos_.store(static_cast<std::uint64_t>(status.total_count));
}

ReaderCounters ReaderStatusListener::counters() const {
  ReaderCounters c;
  c.received = received_.load();
  c.not_valid_data = not_valid_data_.load();
  c.out_of_bounds = out_of_bounds_.load();
  c.callback_errors = callback_errors_.load();
  c.lost = lost_.load();
  c.rejected = rejected_.load();
  c.incompatible_qos = incompatible_qos_.load();
  c.matched_writers = matches_.count();
  return c;
}

}  // namespace gaitcast::dds
