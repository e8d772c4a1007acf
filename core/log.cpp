#include "core/log.h"

#include <cctype>
#include <cstdio>

#include <systemc>

namespace rvp::log {

namespace {
Level current = Level::Info;
bool console_on = true;
std::map<std::string, std::uint64_t> shown_by_kind;  // component + message shape -> times written
std::map<std::string, std::uint64_t> warnings_by_component;
std::string progress_text;  // empty: no progress line
bool progress_drawn = false;

void erase_progress() {
    if (!progress_drawn) return;
    std::fprintf(stderr, "\r\033[K");  // carriage return, erase to the end of the line
    std::fflush(stderr);
    progress_drawn = false;
}
void draw_progress() {
    if (progress_text.empty()) return;
    std::fprintf(stderr, "\r\033[K%s", progress_text.c_str());
    std::fflush(stderr);
    progress_drawn = true;
}

const char* tag(Level level) {
    switch (level) {
    case Level::Debug: return "debug";
    case Level::Info: return "info";
    case Level::Warning: return "warning";
    case Level::Error: return "error";
    }
    return "";
}

// The message with every number (decimal or hex) as '#': "fetch error at 0x30000000 (pc 0x30000000)"
// and the same at another address are one kind of message.
std::string shape(const std::string& component, const std::string& message) {
    std::string out = component + ": ";
    for (std::size_t i = 0; i < message.size();) {
        if (std::isdigit(static_cast<unsigned char>(message[i]))) {
            while (i < message.size() && (std::isxdigit(static_cast<unsigned char>(message[i])) || message[i] == 'x'))
                ++i;
            out += '#';
        } else {
            out += message[i++];
        }
    }
    return out;
}
}  // namespace

void set_level(Level level) { current = level; }
void set_console(bool on) { console_on = on; }
bool console() { return console_on; }
Level level() { return current; }

void set_progress_line(const std::string& text) {
    progress_text = text;
    if (text.empty())
        erase_progress();
    else
        draw_progress();
}
void before_terminal_output() {
    std::fflush(stderr);
    erase_progress();
}
void after_terminal_output() { draw_progress(); }

void write(Level level, const std::string& component, const std::string& message) {
    if (level == Level::Warning) ++warnings_by_component[component];
    if (level < current) return;
    const std::string now = sc_core::sc_time_stamp().to_string();
    if (level != Level::Error) {
        const std::uint64_t n = ++shown_by_kind[shape(component, message)];
        if (n > kRepeatsShown) return;
        if (n == kRepeatsShown) {
            before_terminal_output();
            std::fprintf(stderr, "[%s] %s: %s: %s (shown %llu times; more like it are counted, not shown)\n",
                         now.c_str(), component.c_str(), tag(level), message.c_str(),
                         static_cast<unsigned long long>(kRepeatsShown));
            after_terminal_output();
            return;
        }
    }
    before_terminal_output();
    std::fprintf(stderr, "[%s] %s: %s: %s\n", now.c_str(), component.c_str(), tag(level), message.c_str());
    after_terminal_output();
}

const std::map<std::string, std::uint64_t>& warning_counts() { return warnings_by_component; }

}  // namespace rvp::log
