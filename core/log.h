// Diagnostics to stderr, one line each, prefixed with the simulated time and the component.
// Deterministic content: only simulated time appears, never host time. A message that repeats
// (the same words, other numbers: a trap loop faulting at each fetch) is written kRepeatsShown
// times, then only counted, so a firmware bug cannot flood the terminal; errors are always written.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace rvp::log {

enum class Level { Debug, Info, Warning, Error };

constexpr std::uint64_t kRepeatsShown = 10;

void set_level(Level level);
Level level();
void write(Level level, const std::string& component, const std::string& message);

// Whether the firmware's console output (UART, simulation-control putchar) and the trap report are
// printed to the terminal; `robot-vp run --quiet` turns it off. Either way they go into the report.
void set_console(bool on);
bool console();

// The run's progress line (robot-vp run on a terminal): one line on stderr, redrawn in place.
// Console output and diagnostics erase it before they write and draw it again after, so a console
// line never runs into it. set_progress_line draws `text` now; an empty text erases it for good.
void set_progress_line(const std::string& text);
// Around every write of console output or diagnostics to the terminal (no effect without a line).
void before_terminal_output();
void after_terminal_output();

// Warnings written or counted so far, by component (for the report).
const std::map<std::string, std::uint64_t>& warning_counts();

inline void debug(const std::string& c, const std::string& m) { write(Level::Debug, c, m); }
inline void info(const std::string& c, const std::string& m) { write(Level::Info, c, m); }
inline void warning(const std::string& c, const std::string& m) { write(Level::Warning, c, m); }
inline void error(const std::string& c, const std::string& m) { write(Level::Error, c, m); }

}  // namespace rvp::log
