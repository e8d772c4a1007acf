// Timeline traces in the Chrome / Perfetto trace-event JSON format (ui.perfetto.dev, chrome://tracing).
//
// A model holds a `trace::Tracer*` that is null when tracing is off, so "off" costs one branch per
// hook. Events are formatted straight into a buffer that is written to the file in large chunks as
// the run goes (nothing is kept per event, no SystemC objects are made). Timestamps are the SystemC
// times of the events, written in microseconds as exact decimals (1 ps = 0.000001). The format and
// every track and event name are documented in core/trace.md.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <systemc>

#include "core/output_file.h"

namespace rvp::trace {

// How much is traced; each level includes the ones before it.
enum class Level : int {
    Frame = 0,        // frames, captures, Harris runs and stages, EKF operations, CPU busy/WFI, phases
    Transaction = 1,  // + DDR2 transactions with their latency reason, Harris DDR2 stalls
    Command = 2,      // + DDR2 commands and transaction details, capture bursts, camera lines
};
const char* level_name(Level level);
// "frame" | "transaction" | "command"; nothing for anything else.
std::optional<Level> parse_level(std::string_view text);
inline constexpr const char* kLevelChoices = "frame, transaction, command";

// One timeline row: a Perfetto process (a device or initiator) and thread (one of its rows).
struct Track {
    std::uint32_t pid = 0, tid = 0;
};

class Tracer;

// The event being written: add arguments, then let it go out of scope (which closes it).
class Event {
public:
    Event(const Event&) = delete;
    Event& operator=(const Event&) = delete;
    Event(Event&& other) noexcept : tracer_(other.tracer_), has_args_(other.has_args_) { other.tracer_ = nullptr; }
    ~Event();

    Event& arg(std::string_view key, std::uint64_t value);
    Event& arg(std::string_view key, std::int64_t value);
    Event& arg(std::string_view key, unsigned value) { return arg(key, std::uint64_t{value}); }
    Event& arg(std::string_view key, int value) { return arg(key, std::int64_t{value}); }
    Event& arg(std::string_view key, double value);
    Event& arg(std::string_view key, bool value);
    Event& arg(std::string_view key, std::string_view value);
    Event& arg(std::string_view key, const char* value) { return arg(key, std::string_view(value)); }
    Event& arg_hex(std::string_view key, std::uint64_t value);
    // A duration in microseconds, exact (as timestamps are written).
    Event& arg_us(std::string_view key, const sc_core::sc_time& duration);

private:
    friend class Tracer;
    explicit Event(Tracer* tracer) : tracer_(tracer) {}
    void key(std::string_view key);
    Tracer* tracer_;
    bool has_args_ = false;
};

class Tracer {
public:
    // Starts `path` (written in place by finish()) with the header; throws InputError when it
    // cannot be created.
    Tracer(const std::string& path, Level level);
    ~Tracer();  // finishes at the current SystemC time if finish() was not called
    Tracer(const Tracer&) = delete;
    Tracer& operator=(const Tracer&) = delete;

    Level level() const { return level_; }
    bool at(Level level) const { return level <= level_; }
    const std::string& path() const { return path_; }

    // The track `thread` of `process`, made (with its name metadata) on first use.
    Track track(std::string_view process, std::string_view thread);

    // A span [start, end) ("ph":"X"); end before start is written as zero length.
    Event span(const Track& track, std::string_view name, const sc_core::sc_time& start, const sc_core::sc_time& end);
    // A point in time on a track ("ph":"i", thread scope).
    Event instant(const Track& track, std::string_view name, const sc_core::sc_time& at);
    // A counter sample ("ph":"C"): Perfetto draws one counter track per argument, named
    // "<name> <argument>" in the process of `track`; each value holds from `at` to the next sample
    // of the same name. Give the arguments as numbers (bandwidth, fill level, ratio).
    Event counter(const Track& track, std::string_view name, const sc_core::sc_time& at);

    // Called by finish(), in registration order, before the file is closed: a model ends the span
    // it still has open (the CPU's busy or WFI span, the firmware's phase).
    void at_finish(std::function<void(const sc_core::sc_time& end)> closer);
    // Ends the trace at `end` (the run's end time): closers, the JSON's end, the file.
    // Throws OutputError when the file could not be written completely.
    void finish(const sc_core::sc_time& end);

    std::uint64_t events() const { return events_; }
    std::uint64_t bytes() const { return bytes_written_ + buffer_.size(); }

private:
    friend class Event;
    void begin_event(const Track& track, std::string_view name, char phase, const sc_core::sc_time& at);
    void end_event(bool has_args);
    void put(std::string_view text) { buffer_.append(text.data(), text.size()); }
    void put(char c) { buffer_.push_back(c); }
    // Records are separated by ",\n" (one per line, no comma after the last).
    void separator() {
        if (records_++) put(",\n");
    }
    void put_string(std::string_view text);  // a JSON string, quoted and escaped
    void put_uint(std::uint64_t value);
    void put_int(std::int64_t value);
    void put_time(const sc_core::sc_time& t);  // microseconds, exact
    void flush();
    void flush_if_full() {
        if (buffer_.size() >= kChunkBytes) flush();
    }

    static constexpr std::size_t kChunkBytes = 1u << 20;

    std::string path_;
    Level level_;
    std::unique_ptr<OutputFile> file_;
    bool finished_ = false;
    std::string buffer_;
    std::uint64_t events_ = 0, records_ = 0, bytes_written_ = 0;
    // sc_time values per microsecond as a power of ten: fraction digits (value = units of resolution).
    int fraction_digits_ = 6;
    std::uint64_t units_per_us_ = 1000000;
    std::uint64_t scale_up_ = 1;  // a resolution coarser than 1 us: multiply instead
    struct Process {
        std::string name;
        std::uint32_t pid;
        std::vector<std::pair<std::string, std::uint32_t>> threads;
    };
    std::vector<Process> processes_;
    std::vector<std::function<void(const sc_core::sc_time&)>> closers_;
};

// Spans of one kind that may overlap in time (DDR2 transactions of one initiator): each goes on the
// first of the rows "<thread>", "<thread> 2", ... whose spans all ended by its start, so no row holds
// overlapping spans (Perfetto needs spans on one thread to nest).
class Lanes {
public:
    Lanes() = default;
    Lanes(Tracer& tracer, std::string process, std::string thread)
        : tracer_(&tracer), process_(std::move(process)), thread_(std::move(thread)) {}
    Track lane_for(const sc_core::sc_time& start, const sc_core::sc_time& end);

private:
    static constexpr std::size_t kMaxLanes = 32;  // beyond: the last row (overlaps then render stacked)
    Tracer* tracer_ = nullptr;
    std::string process_, thread_;
    std::vector<std::pair<Track, sc_core::sc_time>> lanes_;  // row, end of its last span
};

// A fill level (bytes in a FIFO, requests in a queue) as a counter track "<name> <arg>" in the
// process of `track`: a sample is written only when the level changes, so a steady level costs nothing.
class LevelCounter {
public:
    LevelCounter() = default;
    LevelCounter(Tracer& tracer, const Track& track, std::string name, std::string arg)
        : tracer_(&tracer), track_(track), name_(std::move(name)), arg_(std::move(arg)) {}
    explicit operator bool() const { return tracer_ != nullptr; }
    void sample(const sc_core::sc_time& at, std::uint64_t level);

private:
    Tracer* tracer_ = nullptr;
    Track track_;
    std::string name_, arg_;
    std::optional<std::uint64_t> last_;
};

// The share of each fixed window that something spent in a state (the CPU busy rather than in WFI),
// as a counter track "<name> <arg>" (0 .. 1): fed with consecutive intervals from time 0 on, it
// writes one sample at the start of each window whose share differs from the window before, and
// the last, partial window at finish().
class WindowShare {
public:
    WindowShare() = default;
    WindowShare(Tracer& tracer, const Track& track, std::string name, std::string arg, const sc_core::sc_time& window)
        : tracer_(&tracer), track_(track), name_(std::move(name)), arg_(std::move(arg)), window_(window) {}
    // [start, end) follows the interval before; `in_state`: the whole interval counts.
    void add(const sc_core::sc_time& start, const sc_core::sc_time& end, bool in_state);
    void finish(const sc_core::sc_time& end);

private:
    void emit(double share);
    Tracer* tracer_ = nullptr;
    Track track_;
    std::string name_, arg_;
    sc_core::sc_time window_, window_start_, in_state_;
    std::optional<double> last_;
};

}  // namespace rvp::trace
