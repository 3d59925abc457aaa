#include "hil/runner/progress_display.hpp"

#include <unistd.h>

#include <cstdio>

namespace hil::runner {

ProgressDisplay::ProgressDisplay(bool enabled)
    : enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0), last_print_(std::chrono::steady_clock::now()) {}

void ProgressDisplay::show(const std::string& latest) {
  const auto now = std::chrono::steady_clock::now();
  if (!enabled_ || latest.empty() || (!tty_ && now - last_print_ <= std::chrono::seconds(5))) return;
  if (tty_) std::fprintf(stderr, "\r  %-70s", latest.c_str());
  else std::fprintf(stderr, "  %s\n", latest.c_str());
  open_ = tty_;
  last_print_ = now;
}

void ProgressDisplay::finish() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

}  // namespace hil::runner
