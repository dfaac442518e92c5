// libFuzzer target: DDS payloads from a hostile or foreign writer, through exactly what the
// services do with them: the generated type's deserialize() (as wrapped by dds::Topic), the
// IDL bound check of dds::Reader, then
//   kind 0: JointState -> svc::from_msg (the estimator's input conversion);
//   kind 1: GaitState -> svc::from_msg -> Predictor events -> GaitEvents, stored as the
//           prediction service does, then a HorizonRequest -> RequestHandler::answer.
//   kind 2: SensedGaitEvent -> svc::from_msg (the estimator's event conversion), then a
//           locked estimator's observe_event() (screening and gate, G8).
// Everything published (GaitEvents, HorizonReply) must be finite and within the IDL bounds.
//
// Input: byte 0 kind (mod 3); kinds 0 and 2: int64 origin_ns (LE) then the JointState /
// SensedGaitEvent payload; kind 1: u16 length (LE) of the GaitState payload, that payload,
// then the HorizonRequest payload.
// Payloads are CDR with the 4-byte encapsulation header, as on the wire (corpus/ from
// make_msg_seeds.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include <gaitcastPubSubTypes.h>

#include "svc/conversions.hpp"
#include "dds/message_bounds.hpp"
#include "dds/topic.hpp"
#include "fuzz_support.hpp"
#include "estimation/estimator.hpp"
#include "model/model_io.hpp"
#include "prediction/request_handler.hpp"
#include "prediction/subject_store.hpp"

namespace {

using namespace gaitcast;
namespace rtps = eprosima::fastrtps::rtps;

// Deserializes like a dds::Reader: false for a payload Fast DDS would drop (malformed or
// beyond the IDL bounds).
template <class P, class T>
bool receive(const std::uint8_t* data, std::size_t size, T& sample) {
  gaitcast::dds::detail::CountingType<P> type(std::make_shared<std::atomic<std::uint64_t>>(0));
  if (size > type.m_typeSize) return false;  // larger than any sample of the type: never delivered
  rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  if (!type.deserialize(&payload, &sample)) return false;
  return gaitcast::dds::bounds_violation(sample) == nullptr;
}

std::string g17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The accepted state, for messages: which input made a published value non-finite.
std::string g_state;
void describe(const msg::GaitState& gs) {
  double x_max = 0.0, cov_max = 0.0;
  for (double x : gs.x_star()) x_max = std::max(x_max, std::fabs(x));
  for (double c : gs.covariance()) cov_max = std::max(cov_max, std::fabs(c));
  g_state = "GaitState v_hz " + g17(gs.v_hz()) + " s_l " + g17(gs.s_l()) + " phase_offset " + g17(gs.phase_offset()) +
            " max|x*| " + g17(x_max) + " max|cov| " + g17(cov_max);
}

void check_finite(double v, const char* what) {
  GAITCAST_FUZZ_CHECK(std::isfinite(v), std::string(what) + " = " + g17(v) + " from " + g_state);
}

std::shared_ptr<const GaitModel> model() {
  static const auto m = std::make_shared<const GaitModel>(load_model(GAITCAST_FUZZ_DATA_DIR "/model_m4.json"));
  return m;
}

void joint_state(fuzz::ByteReader& in, const std::uint8_t* rest, std::size_t rest_size) {
  std::int64_t origin = 0;
  for (int i = 0; i < 8; ++i) origin |= static_cast<std::int64_t>(static_cast<std::uint64_t>(in.u8()) << (8 * i));
  msg::JointState js;
  if (!receive<msg::JointStatePubSubType>(rest + 8, rest_size > 8 ? rest_size - 8 : 0, js)) {
    return fuzz::note("JointState not delivered (malformed or out of bounds)");
  }
  svc::JointInput out;
  if (const auto reason = svc::from_msg(js, origin, out)) {
    return fuzz::note(std::string("JointState refused: ") + svc::to_string(*reason));
  }
  fuzz::note("JointState accepted, t = " + std::to_string(out.velocity.t_s) + " s");
  check_finite(out.velocity.t_s, "JointInput time");
  for (int c = 0; c < kChannels; ++c) {
    if (out.velocity.valid & (1u << c)) check_finite(out.velocity.z(c), "valid velocity");
    if (out.angle_valid & (1u << c)) check_finite(out.angle_rad(c), "valid angle");
  }
}

void sensed_event(fuzz::ByteReader& in, const std::uint8_t* rest, std::size_t rest_size) {
  std::int64_t origin = 0;
  for (int i = 0; i < 8; ++i) origin |= static_cast<std::int64_t>(static_cast<std::uint64_t>(in.u8()) << (8 * i));
  msg::SensedGaitEvent ev;
  if (!receive<msg::SensedGaitEventPubSubType>(rest + 8, rest_size > 8 ? rest_size - 8 : 0, ev)) {
    return fuzz::note("SensedGaitEvent not delivered (malformed or out of bounds)");
  }
  EventObservation obs;
  if (const auto reason = svc::from_msg(ev, origin, obs)) {
    return fuzz::note(std::string("SensedGaitEvent refused: ") + svc::to_string(*reason));
  }
  GAITCAST_FUZZ_CHECK(obs.leg == Leg::Left || obs.leg == Leg::Right, "leg outside the enum");
  GAITCAST_FUZZ_CHECK(static_cast<int>(obs.event) >= 0 && static_cast<int>(obs.event) < kEvents, "event outside the enum");
  check_finite(obs.t_s, "event time");
  // A tracking estimator at t = 0 (start_from), as the service's would be: any verdict, no crash.
  static GaitEstimator estimator(model(), EstimatorConfig{});
  const int n = state_size(model()->modes());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  mean(kIdxV) = 0.9;
  mean(kIdxDs) = 0.5;
  estimator.start_from(0.0, mean, Eigen::MatrixXd::Identity(n, n) * 1e-4);
  const EventVerdict verdict = estimator.observe_event(obs);
  fuzz::note(std::string("SensedGaitEvent verdict ") + to_string(verdict));
  for (const auto& leg : estimator.estimate().event_phase_offset)
    for (double o : leg) check_finite(o, "event_phase_offset");
  for (int i = 0; i < n; ++i) check_finite(estimator.estimate().x(i), "state after the event");
}

void gait_state(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return;
  const std::size_t len = std::min<std::size_t>(size - 2, data[0] | (data[1] << 8));
  msg::GaitState gs;
  if (!receive<msg::GaitStatePubSubType>(data + 2, len, gs)) {
    return fuzz::note("GaitState not delivered (malformed or out of bounds)");
  }

  // PredictionApp::handle_state, without DDS and the model_id check (a foreign writer can copy
  // the id from any GaitState it sees).
  const auto m = model();
  const Predictor predictor(*m);
  prediction::StateSnapshot snap;
  if (const auto reason = svc::from_msg(gs, m->modes(), snap.est, snap.angle_rad, snap.angle_valid)) {
    return fuzz::note(std::string("GaitState refused: ") + svc::to_string(*reason));
  }
  describe(gs);
  snap.usable = svc::usable(gs);
  snap.locked = gs.locked();
  snap.bridging_gap = gs.bridging_gap();
  snap.mode = gs.mode();
  snap.state_seq = gs.seq();
  snap.stamp_ns = gs.stamp_ns();
  snap.receipt_mono_ns = 1'000'000'000;
  if (snap.usable) {
    EventPrediction events;
    predictor.predict_events(snap.est, events);
    msg::GaitEvents em;
    svc::to_msg(events, snap.est, gs.stamp_ns(), em);
    for (const auto& leg : em.legs()) {
      check_finite(leg.phase(), "GaitEvents phase");
      for (const auto& e : leg.events()) {
        check_finite(e.time_to_next_s(), "GaitEvents time_to_next_s");
        check_finite(e.time_to_next_std_s(), "GaitEvents time_to_next_std_s");
      }
    }
  }
  prediction::SubjectStore store(4);
  const std::string id = gs.subject_id().to_string();
  GAITCAST_FUZZ_CHECK(store.update(id, snap), "store full");

  msg::HorizonRequest rq;
  if (!receive<msg::HorizonRequestPubSubType>(data + 2 + len, size - 2 - len, rq)) {
    return fuzz::note(std::string("GaitState accepted (usable ") + (snap.usable ? "yes" : "no") +
                      "), HorizonRequest not delivered");
  }
  prediction::RequestHandler handler(predictor, store, 0.25, 2.0);
  msg::HorizonReply reply;
  handler.answer(rq, snap.receipt_mono_ns + 1000, reply);
  fuzz::note("reply status " + std::to_string(static_cast<int>(reply.status())) + " (" + reply.detail().to_string() +
             "), " + std::to_string(reply.predictions().size()) + " predictions");
  GAITCAST_FUZZ_CHECK(gaitcast::dds::bounds_violation(reply) == nullptr, gaitcast::dds::bounds_violation(reply));
  for (const auto& p : reply.predictions()) {
    for (int c = 0; c < kChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      for (double v : {p.angle_rad()[i], p.angle_std_rad()[i], p.velocity_rad_s()[i], p.velocity_std_rad_s()[i],
                       p.acceleration_rad_s2()[i], p.acceleration_std_rad_s2()[i], p.jerk_rad_s3()[i],
                       p.jerk_std_rad_s3()[i]}) {
        check_finite(v, "HorizonReply prediction");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  fuzz::ByteReader in(data + 1, size - 1);
  switch (data[0] % 3) {
    case 0: joint_state(in, data + 1, size - 1); break;
    case 1: gait_state(data + 1, size - 1); break;
    default: sensed_event(in, data + 1, size - 1); break;
  }
  return 0;
}
