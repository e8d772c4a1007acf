#include "core/tracer.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "core/input_error.h"
#include "core/output_file.h"

namespace rvp::trace {

const char* level_name(Level level) {
    switch (level) {
    case Level::Frame: return "frame";
    case Level::Transaction: return "transaction";
    case Level::Command: return "command";
    }
    return "?";
}

std::optional<Level> parse_level(std::string_view text) {
    for (Level l : {Level::Frame, Level::Transaction, Level::Command})
        if (text == level_name(l)) return l;
    return std::nullopt;
}

// --- Event -----------------------------------------------------------------------------------------

Event::~Event() {
    if (tracer_) tracer_->end_event(has_args_);
}

void Event::key(std::string_view key) {
    tracer_->put(has_args_ ? "," : ",\"args\":{");
    has_args_ = true;
    tracer_->put_string(key);
    tracer_->put(':');
}

Event& Event::arg(std::string_view k, std::uint64_t value) {
    key(k);
    tracer_->put_uint(value);
    return *this;
}

Event& Event::arg(std::string_view k, std::int64_t value) {
    key(k);
    tracer_->put_int(value);
    return *this;
}

Event& Event::arg(std::string_view k, double value) {
    key(k);
    if (!std::isfinite(value)) {
        tracer_->put("null");  // JSON has no NaN or infinity
        return *this;
    }
    char text[32];
    const int n = std::snprintf(text, sizeof text, "%.9g", value);
    tracer_->put(std::string_view(text, static_cast<std::size_t>(n)));
    return *this;
}

Event& Event::arg(std::string_view k, bool value) {
    key(k);
    tracer_->put(value ? "true" : "false");
    return *this;
}

Event& Event::arg(std::string_view k, std::string_view value) {
    key(k);
    tracer_->put_string(value);
    return *this;
}

Event& Event::arg_hex(std::string_view k, std::uint64_t value) {
    key(k);
    char text[24];
    const int n = std::snprintf(text, sizeof text, "\"0x%08llx\"", static_cast<unsigned long long>(value));
    tracer_->put(std::string_view(text, static_cast<std::size_t>(n)));
    return *this;
}

Event& Event::arg_us(std::string_view k, const sc_core::sc_time& duration) {
    key(k);
    tracer_->put_time(duration);
    return *this;
}

// --- Tracer ----------------------------------------------------------------------------------------

Tracer::Tracer(const std::string& path, Level level) : path_(path), level_(level) {
    try {
        file_ = std::make_unique<OutputFile>(path, "trace file (--trace)");
    } catch (const OutputError& e) {
        // Before the run: a --trace that names no writable place is a bad option.
        const std::string why = e.what();
        throw InputError(path + ": cannot create the trace file (--trace): " + why.substr(why.rfind(": ") + 2));
    }
    // The kernel's resolution is a power of ten seconds; find how many of its units make 1 us.
    const double units = 1e-6 / sc_core::sc_get_time_resolution().to_seconds();
    if (units >= 1) {
        units_per_us_ = 1;
        fraction_digits_ = 0;
        while (static_cast<double>(units_per_us_) * 10 <= units * 1.0000001) {
            units_per_us_ *= 10;
            ++fraction_digits_;
        }
    } else {
        units_per_us_ = 1;
        fraction_digits_ = 0;
        scale_up_ = static_cast<std::uint64_t>(std::llround(1.0 / units));
    }
    buffer_.reserve(kChunkBytes + 4096);
    put("{\"displayTimeUnit\":\"ns\",\"otherData\":{\"generator\":\"robot-vp\",\"level\":\"");
    put(level_name(level));
    put("\"},\n\"traceEvents\":[\n");
}

Tracer::~Tracer() {
    if (!finished_) {
        try {
            finish(sc_core::sc_time_stamp());
        } catch (const OutputError&) {
            // A destructor cannot report; finish() is called explicitly where the error matters.
        }
    }
}

void Tracer::put_string(std::string_view text) {
    put('"');
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            put('\\');
            put(c);
        } else if (u < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", u);
            put(esc);
        } else {
            put(c);
        }
    }
    put('"');
}

void Tracer::put_uint(std::uint64_t value) {
    char text[24];
    const auto r = std::to_chars(text, text + sizeof text, value);
    put(std::string_view(text, static_cast<std::size_t>(r.ptr - text)));
}

void Tracer::put_int(std::int64_t value) {
    char text[24];
    const auto r = std::to_chars(text, text + sizeof text, value);
    put(std::string_view(text, static_cast<std::size_t>(r.ptr - text)));
}

void Tracer::put_time(const sc_core::sc_time& t) {
    const std::uint64_t value = static_cast<std::uint64_t>(t.value()) * scale_up_;
    put_uint(value / units_per_us_);
    std::uint64_t fraction = value % units_per_us_;
    if (fraction == 0) return;
    // Fixed width, then the trailing zeros dropped: 1234.5 us, 0.000001 us (1 ps).
    char digits[24];
    int width = fraction_digits_;
    while (fraction % 10 == 0) {
        fraction /= 10;
        --width;
    }
    for (int i = width - 1; i >= 0; --i) {
        digits[i] = static_cast<char>('0' + fraction % 10);
        fraction /= 10;
    }
    put('.');
    put(std::string_view(digits, static_cast<std::size_t>(width)));
}

Track Tracer::track(std::string_view process, std::string_view thread) {
    Process* p = nullptr;
    for (Process& candidate : processes_)
        if (candidate.name == process) p = &candidate;
    if (!p) {
        processes_.push_back({std::string(process), static_cast<std::uint32_t>(processes_.size() + 1), {}});
        p = &processes_.back();
        // Names and order (creation order, which is the platform's, so traces compare run to run).
        separator();
        put("{\"ph\":\"M\",\"pid\":");
        put_uint(p->pid);
        put(",\"name\":\"process_name\",\"args\":{\"name\":");
        put_string(process);
        put("}},\n{\"ph\":\"M\",\"pid\":");
        put_uint(p->pid);
        put(",\"name\":\"process_sort_index\",\"args\":{\"sort_index\":");
        put_uint(p->pid);
        put("}}");
    }
    for (const auto& [name, tid] : p->threads)
        if (name == thread) return {p->pid, tid};
    const auto tid = static_cast<std::uint32_t>(p->threads.size() + 1);
    p->threads.emplace_back(std::string(thread), tid);
    separator();
    put("{\"ph\":\"M\",\"pid\":");
    put_uint(p->pid);
    put(",\"tid\":");
    put_uint(tid);
    put(",\"name\":\"thread_name\",\"args\":{\"name\":");
    put_string(thread);
    put("}},\n{\"ph\":\"M\",\"pid\":");
    put_uint(p->pid);
    put(",\"tid\":");
    put_uint(tid);
    put(",\"name\":\"thread_sort_index\",\"args\":{\"sort_index\":");
    put_uint(tid);
    put("}}");
    return {p->pid, tid};
}

void Tracer::begin_event(const Track& track, std::string_view name, char phase, const sc_core::sc_time& at) {
    separator();
    put("{\"ph\":\"");
    put(phase);
    put("\",\"pid\":");
    put_uint(track.pid);
    put(",\"tid\":");
    put_uint(track.tid);
    put(",\"ts\":");
    put_time(at);
    put(",\"name\":");
    put_string(name);
}

Event Tracer::span(const Track& track, std::string_view name, const sc_core::sc_time& start,
                   const sc_core::sc_time& end) {
    begin_event(track, name, 'X', start);
    put(",\"dur\":");
    put_time(end > start ? end - start : sc_core::SC_ZERO_TIME);
    return Event(this);
}

Event Tracer::instant(const Track& track, std::string_view name, const sc_core::sc_time& at) {
    begin_event(track, name, 'i', at);
    put(",\"s\":\"t\"");
    return Event(this);
}

Event Tracer::counter(const Track& track, std::string_view name, const sc_core::sc_time& at) {
    begin_event(track, name, 'C', at);
    return Event(this);
}

void Tracer::end_event(bool has_args) {
    put(has_args ? "}}" : "}");
    ++events_;
    flush_if_full();
}

void Tracer::at_finish(std::function<void(const sc_core::sc_time&)> closer) { closers_.push_back(std::move(closer)); }

void Tracer::flush() {
    if (!file_ || buffer_.empty()) return;
    file_->write(buffer_);
    bytes_written_ += buffer_.size();
    buffer_.clear();
}

void Tracer::finish(const sc_core::sc_time& end) {
    if (finished_) return;
    finished_ = true;
    for (auto& closer : closers_) closer(end);
    closers_.clear();
    put("\n]}\n");
    flush();
    const std::unique_ptr<OutputFile> file = std::move(file_);
    file->commit();
}

// --- Lanes -----------------------------------------------------------------------------------------

Track Lanes::lane_for(const sc_core::sc_time& start, const sc_core::sc_time& end) {
    for (auto& [track, busy_until] : lanes_) {
        if (start >= busy_until) {
            busy_until = end;
            return track;
        }
    }
    if (lanes_.size() >= kMaxLanes) {
        auto& last = lanes_.back();
        if (end > last.second) last.second = end;
        return last.first;
    }
    const std::string name = lanes_.empty() ? thread_ : thread_ + " " + std::to_string(lanes_.size() + 1);
    lanes_.emplace_back(tracer_->track(process_, name), end);
    return lanes_.back().first;
}

void LevelCounter::sample(const sc_core::sc_time& at, std::uint64_t level) {
    if (!tracer_ || last_ == level) return;
    last_ = level;
    tracer_->counter(track_, name_, at).arg(arg_, level);
}

void WindowShare::add(const sc_core::sc_time& start, const sc_core::sc_time& end, bool in_state) {
    if (!tracer_ || window_ == sc_core::SC_ZERO_TIME) return;
    sc_core::sc_time t = start;
    while (t < end) {
        const sc_core::sc_time window_end = window_start_ + window_;
        const sc_core::sc_time part_end = std::min(end, window_end);
        if (in_state) in_state_ += part_end - t;
        t = part_end;
        if (t == window_end) {
            emit(in_state_ / window_);
            window_start_ = window_end;
            in_state_ = sc_core::SC_ZERO_TIME;
        }
    }
}

void WindowShare::finish(const sc_core::sc_time& end) {
    if (!tracer_ || end <= window_start_) return;
    emit(in_state_ / (end - window_start_));
}

void WindowShare::emit(double share) {
    if (last_ == share) return;
    last_ = share;
    tracer_->counter(track_, name_, window_start_).arg(arg_, share);
}

}  // namespace rvp::trace
