#include "svc/reject_reason.hpp"

namespace gaitcast::svc {

const char* to_string(Reason reason) {
  switch (reason) {
    case Reason::kNonFinite: return "non_finite";
    case Reason::kNoValidChannel: return "no_valid_channel";
    case Reason::kTimeBackwards: return "time_backwards";
    case Reason::kDuplicate: return "duplicate";
    case Reason::kOutOfOrder: return "out_of_order";
    case Reason::kBadId: return "bad_id";
    case Reason::kWrongSize: return "wrong_size";
    case Reason::kModelMismatch: return "model_mismatch";
    case Reason::kOutOfBounds: return "out_of_bounds";
    case Reason::kMalformed: return "malformed";
    case Reason::kSubjectLimit: return "subject_limit";
    case Reason::kBadRequest: return "bad_request";
    case Reason::kResourceLimit: return "resource_limit";
    case Reason::kImplausible: return "implausible";
    case Reason::kFrozenChannel: return "frozen_channel";
    case Reason::kEventMalformed: return "event_malformed";
    case Reason::kEventUnknownSubject: return "event_unknown_subject";
    case Reason::kEventClockMismatch: return "event_clock_mismatch";
    case Reason::kEventNotTracking: return "event_not_tracking";
    case Reason::kEventUnsupported: return "event_unsupported";
    case Reason::kEventNonFinite: return "event_non_finite";
    case Reason::kEventLate: return "event_late";
    case Reason::kEventDuplicate: return "event_duplicate";
    case Reason::kEventOutOfOrder: return "event_out_of_order";
    case Reason::kEventImplausible: return "event_implausible";
    case Reason::kEventInconsistent: return "event_inconsistent";
    case Reason::kCount: break;
  }
  return "unknown";
}

std::optional<Reason> event_reason(EventVerdict v) {
  switch (v) {
    case EventVerdict::Accepted: return std::nullopt;
    case EventVerdict::NotTracking: return Reason::kEventNotTracking;
    case EventVerdict::Unsupported: return Reason::kEventUnsupported;
    case EventVerdict::NonFinite: return Reason::kEventNonFinite;
    case EventVerdict::Late: return Reason::kEventLate;
    case EventVerdict::Duplicate: return Reason::kEventDuplicate;
    case EventVerdict::OutOfOrder: return Reason::kEventOutOfOrder;
    case EventVerdict::Implausible: return Reason::kEventImplausible;
    case EventVerdict::Inconsistent: return Reason::kEventInconsistent;
  }
  return Reason::kEventMalformed;
}

}  // namespace gaitcast::svc
