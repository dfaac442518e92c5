#include "encoder_bridge/bridge_app.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "runtime/clock.hpp"
#include "svc/conversions.hpp"
#include "dds/topic_names.hpp"

namespace gaitcast::bridge {

BridgeApp::BridgeApp(const BridgeConfig& config, svc::ServiceContext& ctx)
    : config_(config), ctx_(ctx), pipelines_(make_pipelines(config)), ended_(pipelines_.size(), false) {
  for (const auto& p : pipelines_) {
    ctx_.log->info("subject {}: {}; velocity delay {:.1f} ms", p->info().subject_id, p->info().description,
                   p->delay_s() * 1e3);
  }
  participant_ = dds::Participant::create(svc::participant_config(config_.common, "gaitcast-encoder-bridge"));
  topic_ = std::make_unique<dds::Topic<msg::JointStatePubSubType>>(participant_, dds::kJointStateTopic);
  writer_ = std::make_unique<dds::Writer<msg::JointStatePubSubType>>(*topic_, dds::StreamKind::kSensor);
  bool any_events = false;
  for (const auto& p : pipelines_) {
    if (!p->event_source()) continue;
    any_events = true;
    ctx_.log->info("subject {}: {} (source id {})", p->info().subject_id, p->event_source()->description(),
                   p->event_source()->source_id());
  }
  if (any_events) {
    event_topic_ = std::make_unique<dds::Topic<msg::SensedGaitEventPubSubType>>(participant_, dds::kSensedEventTopic);
    event_writer_ = std::make_unique<dds::Writer<msg::SensedGaitEventPubSubType>>(*event_topic_, dds::StreamKind::kEvent);
    ctx_.log->info("publishing sensed gait events on '{}' ({})", dds::kSensedEventTopic, event_writer_->qos_source());
  }
  status_ = std::make_unique<svc::StatusPublisher>(participant_, "encoder-bridge", config_.common.instance);
  ctx_.log->info("publishing {} subject(s) at {} Hz on '{}' ({}), domain {}", pipelines_.size(), config_.rate_hz,
                 dds::kJointStateTopic, writer_->qos_source(), config_.common.domain_id);
}

void BridgeApp::publish_status(std::size_t active) {
  svc::StatusReport r;
  r.health = write_failures_ > 0 || dropped_ > 0 ? msg::HEALTH_DEGRADED : msg::HEALTH_OK;
  r.detail = std::to_string(active) + " subject(s) at " + std::to_string(static_cast<int>(config_.rate_hz)) + " Hz";
  if (dropped_ > 0) r.detail += "; " + std::to_string(dropped_) + " samples late (skipped)";
  if (event_writer_) r.detail += "; " + std::to_string(events_published_) + " sensed events";
  if (event_write_failures_ > 0) {
    r.health = msg::HEALTH_DEGRADED;
    r.detail += "; " + std::to_string(event_write_failures_) + " sensed events not written";
  }
  r.subjects = static_cast<std::uint32_t>(active);
  r.dropped = dropped_;
  r.published = published_;
  r.latency = latency_.take();
  status_->publish(r, reasons_);
}

void BridgeApp::publish_events(std::size_t i, std::uint64_t tick, std::int64_t tick_mono_ns) {
  EventSource* source = pipelines_[i]->event_source();
  if (!source) return;
  reports_.clear();
  source->poll(tick, tick_mono_ns, reports_);
  for (const EventReport& r : reports_) {
    svc::to_msg(pipelines_[i]->info().subject_id, source->source_id(), r.stamp_ns, r.leg, r.event, r.confidence,
                event_sample_);
    if (event_writer_->write(event_sample_) == dds::WriteStatus::kOk) {
      ++events_published_;
    } else {
      ++event_write_failures_;
    }
  }
}

int BridgeApp::run() {
  using namespace std::chrono;
  if (config_.wait_for_readers > 0) {
    const auto timeout = milliseconds(static_cast<std::int64_t>(config_.wait_timeout_s * 1e3));
    if (!writer_->wait_for_readers(config_.wait_for_readers, timeout)) {
      ctx_.log->warn("only {} of {} joint_state readers matched after {} s; starting anyway",
                     writer_->matched_readers(), config_.wait_for_readers, config_.wait_timeout_s);
    }
  }
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  const auto status_ns = static_cast<std::int64_t>(config_.common.status_period_s * 1e9);
  const std::int64_t mono_to_wall = runtime::wall_ns() - runtime::mono_ns();
  const std::int64_t t0 = runtime::mono_ns() + period_ns;
  const std::int64_t end = config_.duration_s > 0 ? t0 + static_cast<std::int64_t>(config_.duration_s * 1e9) : INT64_MAX;
  std::int64_t next_status = t0;
  msg::JointState sample;
  std::size_t active = pipelines_.size();
  watchdog_.start_monitor(config_.common.stall_timeout_s, "encoder-bridge");
  const auto slots = static_cast<std::size_t>(std::min<int>(config_.stagger_slots, static_cast<int>(pipelines_.size())));
  for (std::uint64_t tick = 0; !ctx_.stop.stop_requested() && active > 0; ++tick) {
    const std::int64_t tick_due = t0 + static_cast<std::int64_t>(tick) * period_ns;
    if (tick_due >= end) break;
    for (std::size_t slot = 0; slot < slots; ++slot) {
      const std::int64_t due = tick_due + static_cast<std::int64_t>(slot) * period_ns / static_cast<std::int64_t>(slots);
      runtime::sleep_until_mono_ns(due);
      // Late by more than a period: the next tick is already due, so this one is not sent.
      const bool late = runtime::mono_ns() - due > period_ns;
      watchdog_.begin(0, runtime::mono_ns());
      for (std::size_t i = slot; i < pipelines_.size(); i += slots) {
        if (ended_[i]) continue;
        const auto produced = pipelines_[i]->produce(tick, due, mono_to_wall, sample);
        if (produced == JointPipeline::Produced::kEnded) {
          ended_[i] = true;
          --active;
          ctx_.log->info("subject {}: source ended", pipelines_[i]->info().subject_id);
          continue;
        }
        if (produced == JointPipeline::Produced::kSample) {
          if (late) {
            ++dropped_;
          } else {
            sample.publish_mono_ns(runtime::mono_ns());
            if (writer_->write(sample) == dds::WriteStatus::kOk) {
              ++published_;
            } else {
              ++write_failures_;
            }
          }
        }
        // Events are sparse and reliable: sent even on a late tick, stamped when they happened.
        publish_events(i, tick, due);
      }
      const std::int64_t now = runtime::mono_ns();
      if (!late) latency_.add(now - due);
      if (now >= next_status) {
        publish_status(active);
        next_status = now + status_ns;
      }
      watchdog_.end(0);
    }
  }
  watchdog_.stop_monitor();
  publish_status(active);
  ctx_.log->info("published {} samples ({} late, {} write failures)", published_, dropped_, write_failures_);
  if (event_writer_) {
    ctx_.log->info("published {} sensed events ({} write failures)", events_published_, event_write_failures_);
  }
  return 0;
}

}  // namespace gaitcast::bridge
