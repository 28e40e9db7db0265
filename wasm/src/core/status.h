// Status of an operation on user data: a code and a message that names the input at fault (frame, point, slider,
// zone). Programmer mistakes assert instead; nothing here throws.
#pragma once

#include <string>

namespace glissoir {

enum class StatusCode {
  kOk = 0,
  kInvalidRigSpace = 1,     // unsorted/duplicate states, rest value not a state, NaN positions, wrong sizes
  kInvalidPerformance = 2,  // empty take, wrong point count, a point missing in every frame
  kInvalidZones = 3,        // a zone with fewer than 3 points, or collinear points: its similarity is undefined
  kNotReady = 4,            // a step was called before its inputs were set (e.g. solve before the neutral)
  kInvalidArgument = 5,     // an option or index out of range
  kNumerical = 6,           // a numerical failure (non-finite value) that the input did not announce
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return Status(); }
  static Status Error(StatusCode code, std::string message) { return Status{code, std::move(message)}; }
};

}  // namespace glissoir
