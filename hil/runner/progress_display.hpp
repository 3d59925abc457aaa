// The controller's progress line while a run goes: rewritten in place on a
// terminal, once every 5 s otherwise (logs of sweeps, CI).
#pragma once

#include <chrono>
#include <string>

namespace hil::runner {

class ProgressDisplay {
 public:
  /// `enabled` false: shows nothing. Whether stderr is a terminal is read here.
  explicit ProgressDisplay(bool enabled);
  /// Called about every 20 ms with the latest line ("t=1.25/6.00 s
  /// phase=free f_n=0.0 N"; empty: none yet); prints it on stderr when due.
  void show(const std::string& latest);
  /// Ends the in-place line before other messages. Idempotent.
  void finish();

 private:
  bool enabled_;
  bool tty_;
  bool open_ = false;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace hil::runner
