#include "record_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gaitcast::record {

namespace {

bool usable(const JointSample& s) {
  for (int c = 0; c < kChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!s.angle_valid[i] || !std::isfinite(s.angle_rad[i])) return false;
  }
  return true;
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

void validate(const RecordSettings& s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("record: " + what); };
  if (s.file_subject.empty() || s.file_subject.size() > 32 ||
      s.file_subject.find_first_of("_/\\ ") != std::string::npos) {
    bad("file subject '" + s.file_subject +
        "' must be 1-32 characters without '_', '/', '\\' or spaces (the trial format takes "
        "the subject from the file name up to the first '_')");
  }
  if (s.session.empty() || s.session.find_first_of("_/\\ ") != std::string::npos) {
    bad("session name '" + s.session + "' must be non-empty without '_', '/', '\\' or spaces");
  }
  if (!(s.rate_hz == 0.0 || (s.rate_hz >= 10.0 && s.rate_hz <= 10000.0))) {
    bad("rate " + std::to_string(s.rate_hz) + " Hz: 0 (from the stamps) or 10..10000");
  }
  if (!(s.max_gap_s > 0.0 && s.max_gap_s <= 1.0)) bad("max gap must be in (0, 1] s");
  if (!(s.min_trial_s >= 0.5 && s.min_trial_s <= s.max_trial_s)) {
    bad("min trial length must be >= 0.5 s (what training accepts) and <= max trial length");
  }
  if (!(s.max_trial_s <= 36000.0)) bad("max trial length must be <= 36000 s");
}

RecordSession::RecordSession(RecordSettings settings, TrialSink sink)
    : settings_(std::move(settings)), sink_(std::move(sink)) {
  validate(settings_);
}

void RecordSession::add(const JointSample& sample) {
  ++counters_.received;
  if (have_last_ && sample.stamp_ns <= last_stamp_ns_) {
    ++counters_.not_increasing;
    return;
  }
  if (have_last_ && sample.seq > last_seq_ + 1) counters_.seq_missing += sample.seq - last_seq_ - 1;
  if (!have_last_ || sample.seq > last_seq_) last_seq_ = sample.seq;
  if (!usable(sample)) {
    ++counters_.invalid;
    // Its stamp still counts as "seen": a later duplicate of it is not accepted either.
    last_stamp_ns_ = sample.stamp_ns;
    have_last_ = true;
    return;
  }
  if (!segment_.empty()) {
    const double gap = seconds(sample.stamp_ns - segment_.back().stamp_ns);
    const double length = seconds(sample.stamp_ns - segment_.front().stamp_ns);
    if (gap > settings_.max_gap_s) {
      ++counters_.splits;
      close_segment();
    } else if (length > settings_.max_trial_s) {
      close_segment();
    }
  }
  if (t0_ns_ < 0) t0_ns_ = sample.stamp_ns;
  segment_.push_back(sample);
  ++counters_.accepted;
  last_stamp_ns_ = sample.stamp_ns;
  have_last_ = true;
}

void RecordSession::finish() { close_segment(); }

void RecordSession::close_segment() {
  if (segment_.empty()) return;
  const double length = seconds(segment_.back().stamp_ns - segment_.front().stamp_ns);
  if (segment_.size() < 3 || length < settings_.min_trial_s) {
    counters_.short_discarded += segment_.size();
    segment_.clear();
    return;
  }
  Trial trial = resample();
  const std::int64_t first = segment_.front().stamp_ns;
  segment_.clear();
  ++counters_.trials;
  counters_.rows += static_cast<std::uint64_t>(trial.samples());
  sink_(std::move(trial), first, t0_ns_);
}

Trial RecordSession::resample() {
  const std::size_t n = segment_.size();
  double dt = 0.0;
  if (settings_.rate_hz > 0.0) {
    dt = 1.0 / settings_.rate_hz;
  } else {
    // The median interval ignores the gaps (lost samples) that a mean would include.
    std::vector<double> intervals(n - 1);
    for (std::size_t i = 1; i < n; ++i) {
      intervals[i - 1] = seconds(segment_[i].stamp_ns - segment_[i - 1].stamp_ns);
    }
    std::nth_element(intervals.begin(), intervals.begin() + static_cast<long>(intervals.size() / 2),
                     intervals.end());
    dt = intervals[intervals.size() / 2];
  }
  const double t_first = seconds(segment_.front().stamp_ns - t0_ns_);
  const double t_last = seconds(segment_.back().stamp_ns - t0_ns_);
  // Rows on t_first + k dt up to t_last; the small epsilon keeps t_last when it is on the grid.
  const auto rows = static_cast<Eigen::Index>(std::floor((t_last - t_first) / dt + 1e-6)) + 1;

  char name[96];
  std::snprintf(name, sizeof name, "%s_%s-%02d", settings_.file_subject.c_str(),
                settings_.session.c_str(), next_index_);
  Trial trial;
  trial.subject_id = settings_.file_subject;
  trial.trial_name = name;
  trial.rate_hz = 1.0 / dt;
  trial.time_s.resize(rows);
  trial.angles_rad.resize(rows, kChannels);
  std::size_t j = 0;  // segment_[j] <= t < segment_[j + 1]
  std::uint64_t interpolated = 0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double t = t_first + static_cast<double>(r) * dt;
    while (j + 2 < n && seconds(segment_[j + 1].stamp_ns - t0_ns_) <= t) ++j;
    const JointSample& a = segment_[j];
    const JointSample& b = segment_[std::min(j + 1, n - 1)];
    const double ta = seconds(a.stamp_ns - t0_ns_);
    const double tb = seconds(b.stamp_ns - t0_ns_);
    const double w = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 0.0;
    // Bracketing samples further apart than 1.5 grid steps: something in between was lost.
    if (tb - ta > 1.5 * dt && w > 0.0 && w < 1.0) ++interpolated;
    trial.time_s(r) = t;
    for (int c = 0; c < kChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      trial.angles_rad(r, c) = (1.0 - w) * a.angle_rad[i] + w * b.angle_rad[i];
    }
  }
  counters_.interpolated += interpolated;
  ++next_index_;
  return trial;
}

}  // namespace gaitcast::record
