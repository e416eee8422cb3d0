// loadersim-controller --live: the real-time loop against the plant model (software in the loop) or, through the
// same IoDriver interface, a rig; cues over UDP; a lossless log written by a non-real-time thread. docs/live.md
// describes the threads, the timing policy, the states and the exit summary.
#pragma once

#include <string>

#include "config_file.hpp"

namespace loadersim::cli {

struct LiveArgs {
  std::string listen = "127.0.0.1:5600";  // HOST:PORT of the cue socket
  std::string out;                        // the CSV log (rotated: out, out.1, out.2, …)
  std::string telemetry;                  // HOST:PORT for the JSON telemetry datagrams; empty: none
  bool engage = false;                    // engage at once (interlocks permitting), not on an ENGAGE command
  bool lockstep = false;                  // advance on the cues' timestamps instead of the wall clock
  double duration_s = 0.0;                // > 0: stop (park, flush, exit) after this much loop time
  double lockstep_idle_s = 2.0;           // lockstep: the stream has ended after this long without a datagram
  double rotate_mb = 256.0;               // the log rotates after this many MB
  bool realtime = true;                   // try SCHED_FIFO and mlockall
  double sim_estop_at_s = -1.0;           // software in the loop: the e-stop opens at this loop time (tests)
  double sim_door_open_at_s = -1.0;       // ... and the cab door opens (an interlock)
};

/// Runs the live controller until a signal, --duration or (lockstep) the end of the stream; returns the exit code
/// (0 no fault latched, 1 a fault latched or not parked at the end, 3 log loss or an I/O error).
int run_live(const LiveArgs& args, const FileConfig& cfg, const std::string& config_path);

}  // namespace loadersim::cli
