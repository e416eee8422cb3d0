// Status codes of the real-time calls, and the error of the non-real-time configure().
#pragma once

#include <cstdint>
#include <string>

namespace loadersim {

/// Result of every real-time call. kOk is 0; everything else says which condition stopped the call.
enum class Status : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,            // an input was NaN or Inf
  kActuator4NotAssemblable,   // triangle A2-A4-C4 does not close for this s4 (or s4 <= 0)
  kFourBarNotAssemblable,     // four-bar A2-B2-B3-A3 does not close for this rocker angle
  kActuator1NotAssemblable,   // no pitch about B2B3 gives |A1B1| = s1 (or s1 <= 0)
  kPoseNotReachable,          // inverse problem: the four-bar cannot take this roll
  kPoseBeyondActuator4DeadPoint,  // inverse problem: the pose needs C4 across the line A2A4 (other branch)
  kPoseBeyondActuator1DeadPoint,  // inverse problem: the pose needs actuator 1 past its dead point
  kSingular,                  // a Jacobian or the mass matrix cannot be inverted here
  kNonFiniteResult,           // finite inputs so large that a result overflowed (e.g. |ṡ| ~ 1e160)
  kLast = kNonFiniteResult,   // (for iteration in tests)
};

/// Short, stable, human-readable text for a Status (static storage; real-time safe).
const char* to_string(Status status) noexcept;

/// Error of a non-real-time configure(): the field it concerns, in TOML dotted form, and why.
/// An empty field means success.
struct ConfigError {
  std::string field;    // e.g. "mechanism.platform.inertia_kgm2"
  std::string message;  // e.g. "not positive definite (eigenvalues 45, 40, -1)"

  bool ok() const noexcept { return field.empty(); }
  explicit operator bool() const noexcept { return !ok(); }  // true when there IS an error
  std::string what() const { return field + ": " + message; }
};

}  // namespace loadersim
