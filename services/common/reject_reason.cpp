#include "common/reject_reason.hpp"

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
    case Reason::kCount: break;
  }
  return "unknown";
}

}  // namespace gaitcast::svc
