#include "prediction/subject_store.hpp"

#include <utility>

namespace gaitcast::prediction {


bool SubjectStore::update(std::string_view id, StateSnapshot& latest) {
  {
    // The store's lock is held across the swap, so expire() cannot free the entry meanwhile.
    std::shared_lock<std::shared_mutex> lock(mutex_);
    auto it = entries_.find(id);
    if (it != entries_.end()) {
      std::lock_guard<std::mutex> entry_lock(it->second->mutex);
      std::swap(it->second->state, latest);
      return true;
    }
  }
  std::unique_lock<std::shared_mutex> lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) {
    if (entries_.size() >= max_subjects_) return false;
    it = entries_.emplace(std::string(id), std::make_unique<Entry>()).first;
  }
  std::swap(it->second->state, latest);
  return true;
}

bool SubjectStore::snapshot(std::string_view id, StateSnapshot& out) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return false;
  std::lock_guard<std::mutex> entry_lock(it->second->mutex);
  // Copy-assignment is member-wise: Eigen reuses out's storage when the sizes match, so a
  // snapshot allocates nothing once `out` has been sized (and no estimate field is forgotten).
  out = it->second->state;
  return true;
}

std::vector<std::string> SubjectStore::expire(std::int64_t cutoff_mono_ns) {
  std::vector<std::string> removed;
  std::unique_lock<std::shared_mutex> lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end();) {
    bool old = false;
    {
      std::lock_guard<std::mutex> entry_lock(it->second->mutex);
      old = it->second->state.receipt_mono_ns < cutoff_mono_ns;
    }
    if (old) {
      removed.push_back(it->first);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
  return removed;
}

SubjectStore::Counts SubjectStore::counts(std::int64_t now, std::int64_t max_age_ns) const {
  Counts c;
  std::shared_lock<std::shared_mutex> lock(mutex_);
  for (const auto& [id, entry] : entries_) {
    std::lock_guard<std::mutex> entry_lock(entry->mutex);
    ++c.subjects;
    if (now - entry->state.receipt_mono_ns > max_age_ns) {
      ++c.stale;
    } else if (entry->state.usable) {
      ++c.usable;
    }
  }
  return c;
}

}  // namespace gaitcast::prediction
