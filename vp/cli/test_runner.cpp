#include "vp/cli/test_runner.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include "core/input_error.h"
#include "core/input_file.h"
#include "core/output_file.h"
#include "vp/cli/commands.h"

namespace rvp::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

void print_error(const std::string& message) { std::fprintf(stderr, "robot-vp: error: %s\n", message.c_str()); }

// A run's output kept for the reports: its end, where the verdict and the failing expectations are.
constexpr std::size_t kKeptOutputBytes = 1024 * 1024;
// Lines of detail shown under a scenario that did not pass (the report and system-out have all).
constexpr std::size_t kShownDetails = 10;
// After a time-out's SIGTERM, how long the run has to write its interrupted report before SIGKILL.
constexpr double kTermGraceSeconds = 10;

struct Test {
    std::string file;
    std::string name;
    // Filled by the run.
    pid_t pid = -1;
    int log_fd = -1;
    Clock::time_point start;
    bool timed_out = false;
    bool killed = false;
    bool ran = false;
    double wall_s = 0;
    int exit_code = -1;  // -1: did not exit (signal, or not run)
    int signal = 0;
    std::string output;
    std::vector<std::string> failing;  // the expectations that do not hold, as the run printed them
    std::vector<std::string> errors;   // the run's error lines, and its verdict line when it did not pass

    bool passed() const { return exit_code == Pass; }
    bool failed() const { return exit_code == ExpectationFailed; }
    // What the runner's line and the reports say about a run that did not pass.
    std::string problem() const {
        if (!ran) return "not run (interrupted)";
        if (timed_out) return fmt::format("timed out after {:.1f} s wall", wall_s);
        if (signal) return fmt::format("killed by signal {} ({})", signal, strsignal(signal));
        switch (exit_code) {
        case Pass: return "";
        case ExpectationFailed: return "exit 1: an expectation failed";
        case BadInput: return "exit 2: bad input";
        case SimulationError: return "exit 3: run error";
        default: return fmt::format("exit {}", exit_code);
        }
    }
};

// Whether a file found in a folder is a scenario `run` takes; "" when it is, else why it is skipped.
// A file that cannot be read or parsed counts as a scenario: its run reports the problem.
std::string skip_reason(const std::string& file, std::string& name) {
    YAML::Node root;
    try {
        root = YAML::Load(read_input_file(file, input_limit::kText, "scenario file"));
    } catch (const InputError&) {
        return "";
    } catch (const YAML::Exception&) {
        return "";
    }
    if (!root.IsMap()) return "not a scenario (its top level is not a mapping)";
    if (const YAML::Node n = root["name"]; n && n.IsScalar()) name = n.Scalar();
    if (root["firmware"]) return "";
    if (root["world"] && !root["name"]) return "a world file";
    if (root["name"]) return "no firmware: a replay scenario (robot-vp replay runs it)";
    return "not a scenario (no name, no firmware)";
}

struct Selection {
    std::vector<Test> tests;
    std::vector<std::pair<std::string, std::string>> skipped;  // file, reason
};

// The tests the paths name, in order: files as given, each folder's scenarios sorted by path.
Selection select_tests(const std::vector<std::string>& paths) {
    Selection selection;
    std::set<fs::path> seen;
    const auto add = [&](const fs::path& file, bool named) {
        std::error_code ec;
        const fs::path key = fs::weakly_canonical(file, ec);
        if (!seen.insert(ec ? file : key).second) return;
        Test test;
        test.file = file.string();
        test.name = file.stem().string();
        const std::string reason = skip_reason(test.file, test.name);
        if (!reason.empty() && !named) {
            selection.skipped.emplace_back(test.file, reason);
            return;
        }
        selection.tests.push_back(std::move(test));
    };
    for (const std::string& path : paths) {
        std::error_code ec;
        const fs::file_status status = fs::status(path, ec);
        if (ec || !fs::exists(status))
            throw InputError(path + ": no such file or folder (test takes scenario files and folders of them)");
        if (!fs::is_directory(status)) {
            add(path, true);
            continue;
        }
        std::vector<fs::path> found;
        fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec), end;
        if (ec) throw InputError(path + ": cannot read the folder: " + ec.message());
        for (; it != end; it.increment(ec)) {
            if (ec) throw InputError(path + ": cannot read the folder: " + ec.message());
            const fs::path& p = it->path();
            const std::string ext = p.extension().string();
            if ((ext == ".yaml" || ext == ".yml") && !it->is_directory(ec)) found.push_back(p);
        }
        std::sort(found.begin(), found.end());
        for (const fs::path& p : found) add(p, false);
    }
    if (selection.tests.empty()) {
        std::string where;
        for (const auto& p : paths) where += (where.empty() ? "" : ", ") + p;
        throw InputError("no scenario in " + where + " (a scenario is a *.yaml file with a 'firmware' key)");
    }
    // Two runs of one name write one folder (out/<name>): their reports would overwrite each other.
    std::map<std::string, std::string> by_name;
    for (const Test& t : selection.tests) {
        const auto [at, fresh] = by_name.emplace(t.name, t.file);
        if (!fresh)
            throw InputError(at->second + " and " + t.file + " are both named '" + t.name +
                             "': their runs would write the same output folder; rename one or test them apart");
    }
    return selection;
}

std::string self_executable() {
    std::vector<char> buffer(4096);
    const ssize_t n = ::readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
    if (n <= 0) throw std::runtime_error(std::string("cannot find robot-vp's own executable: ") + std::strerror(errno));
    return std::string(buffer.data(), static_cast<std::size_t>(n));
}

// An unnamed temporary file for a run's output (no pipe to drain while others run).
int temporary_log() {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/robot-vp-test-XXXXXX";
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) throw std::runtime_error("cannot make a temporary file in " + pattern + ": " + std::strerror(errno));
    ::unlink(pattern.c_str());
    return fd;
}

void start(Test& test, const std::string& self, const TestOptions& options) {
    std::vector<std::string> args = {self, "run", test.file};
    for (const std::string& set : options.sets) args.insert(args.end(), {"--set", set});
    if (options.tlm_check) args.push_back("--tlm-check");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    test.log_fd = temporary_log();
    std::fflush(stdout);
    std::fflush(stderr);
    test.start = Clock::now();
    test.pid = ::fork();
    if (test.pid < 0) throw std::runtime_error(std::string("cannot start a run: ") + std::strerror(errno));
    if (test.pid == 0) {
        const int null = ::open("/dev/null", O_RDONLY);
        if (null >= 0) ::dup2(null, STDIN_FILENO);
        ::dup2(test.log_fd, STDOUT_FILENO);
        ::dup2(test.log_fd, STDERR_FILENO);
        ::execv(self.c_str(), argv.data());
        std::fprintf(stderr, "robot-vp: error: cannot start %s: %s\n", self.c_str(), std::strerror(errno));
        ::_exit(127);
    }
    test.ran = true;
}

std::string read_log(int fd) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) return "";
    const auto size = static_cast<std::size_t>(st.st_size);
    const std::size_t from = size > kKeptOutputBytes ? size - kKeptOutputBytes : 0;
    std::string text(size - from, '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t n = ::pread(fd, text.data() + got, text.size() - got, static_cast<off_t>(from + got));
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
    }
    text.resize(got);
    if (from > 0) text = fmt::format("[... the first {} bytes of the output are left out]\n", from) + text;
    return text;
}

void finish(Test& test, int status) {
    test.wall_s = std::chrono::duration<double>(Clock::now() - test.start).count();
    if (WIFEXITED(status)) test.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) test.signal = WTERMSIG(status);
    test.output = read_log(test.log_fd);
    ::close(test.log_fd);
    test.log_fd = -1;
    std::size_t begin = 0;
    std::string verdict_line;
    while (begin < test.output.size()) {
        std::size_t end = test.output.find('\n', begin);
        if (end == std::string::npos) end = test.output.size();
        const std::string line = test.output.substr(begin, end - begin);
        begin = end + 1;
        if (line.rfind("  FAIL  ", 0) == 0) test.failing.push_back(line.substr(8));
        if (line.rfind("robot-vp: error: ", 0) == 0) test.errors.push_back(line);
        if (line.rfind("robot-vp: " + test.name + ": ", 0) == 0) verdict_line = line;
    }
    // A run error's reason (time limit, trap) is in its verdict line.
    if (!test.passed() && !test.failed() && !verdict_line.empty()) test.errors.push_back(verdict_line);
}

// SIGINT/SIGTERM to the runner: its runs are stopped (each writes its interrupted report) and no
// more start.
volatile std::sig_atomic_t stop_requested = 0;
void request_stop(int) { stop_requested = 1; }

class StopOnSignals {
public:
    StopOnSignals() {
        struct sigaction action {};
        action.sa_handler = request_stop;
        sigemptyset(&action.sa_mask);
        action.sa_flags = 0;  // no SA_RESTART: the wait for a run returns to look at the flag
        ::sigaction(SIGINT, &action, &old_int_);
        ::sigaction(SIGTERM, &action, &old_term_);
    }
    ~StopOnSignals() {
        ::sigaction(SIGINT, &old_int_, nullptr);
        ::sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopOnSignals(const StopOnSignals&) = delete;
    StopOnSignals& operator=(const StopOnSignals&) = delete;

private:
    struct sigaction old_int_ {
    }, old_term_{};
};

std::string verdict_word(const Test& t) { return t.passed() ? "PASS" : t.failed() ? "FAIL" : "ERROR"; }

void print_line(std::FILE* out, const Test& t, std::size_t done, std::size_t total) {
    const int width = static_cast<int>(std::to_string(total).size());
    std::fprintf(out, "[%*zu/%zu] %-5s  %-24s %8.2f s  %s%s\n", width, done, total, verdict_word(t).c_str(),
                 t.name.c_str(), t.wall_s, t.file.c_str(), t.passed() ? "" : ("  (" + t.problem() + ")").c_str());
    std::vector<std::string> details = t.failing;
    details.insert(details.end(), t.errors.begin(), t.errors.end());
    for (std::size_t i = 0; i < details.size() && i < kShownDetails; ++i)
        std::fprintf(out, "        %s\n", details[i].c_str());
    if (details.size() > kShownDetails)
        std::fprintf(out, "        ... and %zu more (the run's report.json)\n", details.size() - kShownDetails);
    std::fflush(out);
}

// XML 1.0 character data: valid UTF-8 of allowed characters, escaped. A firmware console may hold
// any bytes; what XML cannot carry becomes U+FFFD.
std::string xml_escape(const std::string& in) {
    std::string out;
    out.reserve(in.size());
    const auto* s = reinterpret_cast<const unsigned char*>(in.data());
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = s[i];
        if (c < 0x80) {
            if (c == '&')
                out += "&amp;";
            else if (c == '<')
                out += "&lt;";
            else if (c == '>')
                out += "&gt;";
            else if (c == '"')
                out += "&quot;";
            else if (c >= 0x20 || c == '\t' || c == '\n' || c == '\r')
                out += static_cast<char>(c);
            else
                out += "\xEF\xBF\xBD";
            ++i;
            continue;
        }
        const std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;  // 0x80-0xC1: never a lead
        bool valid = len > 0 && c < 0xF5 && i + len <= n;
        std::uint32_t code = len == 4 ? c & 0x07u : len == 3 ? c & 0x0Fu : c & 0x1Fu;
        for (std::size_t k = 1; valid && k < len; ++k) {
            valid = (s[i + k] & 0xC0) == 0x80;
            code = (code << 6) | (s[i + k] & 0x3Fu);
        }
        const std::uint32_t smallest = len == 4 ? 0x10000 : len == 3 ? 0x800 : 0x80;
        valid = valid && code >= smallest && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF) &&
                code != 0xFFFE && code != 0xFFFF;
        if (valid) {
            out.append(in, i, len);
            i += len;
        } else {
            out += "\xEF\xBF\xBD";
            ++i;
        }
    }
    return out;
}

std::string iso_time_now() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

// JUnit XML as GitLab, Jenkins and GitHub's test-report actions read it: one testsuite, a testcase
// per scenario (classname: the scenario's folder), <failure> for an expectation that fails, <error>
// for a run that could not be judged (bad input, run error, crash, time-out), the run's output in
// <system-out>.
std::string junit_xml(const std::vector<Test>& tests, double wall_s, const std::string& timestamp) {
    std::size_t failures = 0, errors = 0;
    for (const Test& t : tests) {
        if (t.failed())
            ++failures;
        else if (!t.passed())
            ++errors;
    }
    std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    xml += fmt::format("<testsuites name=\"robot-vp\" tests=\"{}\" failures=\"{}\" errors=\"{}\" time=\"{:.3f}\">\n",
                       tests.size(), failures, errors, wall_s);
    xml += fmt::format(
        "  <testsuite name=\"robot-vp test\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"0\" "
        "time=\"{:.3f}\" timestamp=\"{}\">\n",
        tests.size(), failures, errors, wall_s, timestamp);
    for (const Test& t : tests) {
        const fs::path folder = fs::path(t.file).parent_path().filename();
        const std::string classname = folder.empty() ? "scenarios" : folder.string();
        xml += fmt::format("    <testcase name=\"{}\" classname=\"{}\" file=\"{}\" time=\"{:.3f}\">\n",
                           xml_escape(t.name), xml_escape(classname), xml_escape(t.file), t.wall_s);
        if (!t.passed()) {
            std::string body;
            for (const std::string& f : t.failing) body += "FAIL  " + f + "\n";
            for (const std::string& e : t.errors) body += e + "\n";
            const char* element = t.failed() ? "failure" : "error";
            const std::string message =
                t.failed() ? fmt::format("{} expectation(s) failed", t.failing.size()) : t.problem();
            xml += fmt::format("      <{} message=\"{}\" type=\"{}\">{}</{}>\n", element, xml_escape(message),
                               t.failed() ? "expectation" : "run", xml_escape(body), element);
        }
        xml += "      <system-out>" + xml_escape(t.output) + "</system-out>\n";
        xml += "    </testcase>\n";
    }
    xml += "  </testsuite>\n</testsuites>\n";
    return xml;
}

// A YAML single-quoted scalar on one line (TAP 13's diagnostic block is YAML).
std::string yaml_quote(const std::string& text) {
    std::string out = "'";
    for (char c : text) {
        if (c == '\'')
            out += "''";
        else if (static_cast<unsigned char>(c) < 0x20)
            out += ' ';
        else
            out += c;
    }
    return out + "'";
}

std::string tap(const std::vector<Test>& tests) {
    std::string out = fmt::format("TAP version 13\n1..{}\n", tests.size());
    for (std::size_t i = 0; i < tests.size(); ++i) {
        const Test& t = tests[i];
        out += fmt::format("{} {} - {}\n", t.passed() ? "ok" : "not ok", i + 1, t.name);
        out += "  ---\n";
        out += "  file: " + yaml_quote(t.file) + "\n";
        out += fmt::format("  wall_time_s: {:.3f}\n", t.wall_s);
        if (!t.passed()) {
            out += "  problem: " + yaml_quote(t.problem()) + "\n";
            if (!t.failing.empty()) {
                out += "  failing:\n";
                for (const std::string& f : t.failing) out += "    - " + yaml_quote(f) + "\n";
            }
            if (!t.errors.empty()) {
                out += "  errors:\n";
                for (const std::string& e : t.errors) out += "    - " + yaml_quote(e) + "\n";
            }
        }
        out += "  ...\n";
    }
    return out;
}

// The JUnit file's folder can take it, and the name is not a folder: checked before any run.
void check_junit_target(const std::string& file) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) throw InputError("--junit " + file + ": it is a folder, not a file");
    const fs::path parent = fs::path(file).parent_path();
    if (const std::string problem = output_directory_problem(parent.empty() ? "." : parent.string()); !problem.empty())
        throw InputError("--junit " + file + ": cannot write there: " + problem);
}

}  // namespace

CLI::App* add_test_command(CLI::App& app, TestOptions& options) {
    auto* cmd =
        app.add_subcommand("test",
                           "Run scenarios as tests (files, or every scenario in folders), in parallel: a line each, a "
                           "summary, JUnit XML or TAP");
    cmd->add_option("paths", options.paths,
                    "Scenario files, and folders searched recursively for *.yaml/*.yml files with a 'firmware' key "
                    "(world files and replay scenarios are skipped)")
        ->required();
    cmd->add_option("-j,--jobs", options.jobs, "Runs at once, each a robot-vp run process of its own")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--set", options.sets, "Override a key in every run: MODEL.KEY=VALUE (as robot-vp run --set)")
        ->expected(1)
        ->take_all();
    cmd->add_flag("--tlm-check", options.tlm_check, "Run every scenario with the TLM-2.0 protocol checkers");
    cmd->add_option("--timeout", options.timeout_s,
                    "Wall seconds a run may take; then it is stopped (SIGTERM: it writes an interrupted report) "
                    "and counts as an error (default 0: no limit)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--junit", options.junit, "Write a JUnit XML report to FILE (GitLab, Jenkins, GitHub)");
    cmd->add_flag("--tap", options.tap, "Write TAP 13 to stdout; the per-scenario lines go to stderr");
    return cmd;
}

int run_tests(const TestOptions& options) {
    Selection selection;
    try {
        selection = select_tests(options.paths);
        if (!options.junit.empty()) check_junit_target(options.junit);
    } catch (const InputError& e) {
        print_error(e.what());
        return BadInput;
    }
    std::vector<Test>& tests = selection.tests;
    std::FILE* lines = options.tap ? stderr : stdout;
    for (const auto& [file, reason] : selection.skipped)
        std::fprintf(lines, "skip   %s: %s\n", file.c_str(), reason.c_str());

    const std::string self = self_executable();
    const std::string timestamp = iso_time_now();
    const auto started = Clock::now();
    const StopOnSignals stop_on_signals;
    stop_requested = 0;
    std::size_t next = 0, done = 0, running = 0;
    while ((next < tests.size() && !stop_requested) || running > 0) {
        while (running < static_cast<std::size_t>(options.jobs) && next < tests.size() && !stop_requested) {
            start(tests[next++], self, options);
            ++running;
        }
        if (stop_requested)
            for (Test& t : tests)
                if (t.pid > 0 && !t.killed) {
                    ::kill(t.pid, SIGTERM);
                    t.killed = true;
                }
        int status = 0;
        const bool polling = options.timeout_s > 0;
        const pid_t pid = ::waitpid(-1, &status, polling ? WNOHANG : 0);
        if (pid > 0) {
            for (Test& t : tests)
                if (t.pid == pid) {
                    t.pid = -1;
                    finish(t, status);
                    --running;
                    print_line(lines, t, ++done, tests.size());
                }
            continue;
        }
        if (pid < 0 && errno != EINTR) {
            print_error(std::string("waiting for the runs: ") + std::strerror(errno));
            return SimulationError;
        }
        if (polling) {
            for (Test& t : tests) {
                if (t.pid <= 0) continue;
                const double age = std::chrono::duration<double>(Clock::now() - t.start).count();
                if (!t.timed_out && age > options.timeout_s) {
                    ::kill(t.pid, SIGTERM);
                    t.timed_out = true;
                } else if (t.timed_out && age > options.timeout_s + kTermGraceSeconds) {
                    ::kill(t.pid, SIGKILL);
                }
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();

    std::size_t passed = 0, failed = 0, errors = 0;
    std::string failed_names, error_names;
    for (const Test& t : tests) {
        if (t.passed())
            ++passed;
        else if (t.failed())
            ++failed, failed_names += (failed_names.empty() ? "" : ", ") + t.name;
        else
            ++errors, error_names += (error_names.empty() ? "" : ", ") + t.name;
    }
    int code = passed == tests.size() ? Pass : ExpectationFailed;
    if (!options.junit.empty()) {
        try {
            write_output_file(options.junit, junit_xml(tests, wall_s, timestamp), "JUnit report");
        } catch (const OutputError& e) {
            print_error(e.what());
            code = SimulationError;
        }
    }
    if (options.tap) std::fputs(tap(tests).c_str(), stdout);
    std::fprintf(lines, "robot-vp test: %zu scenarios in %.1f s with -j %d: %zu passed", tests.size(), wall_s,
                 options.jobs, passed);
    if (failed) std::fprintf(lines, ", %zu failed (%s)", failed, failed_names.c_str());
    if (errors) std::fprintf(lines, ", %zu error%s (%s)", errors, errors == 1 ? "" : "s", error_names.c_str());
    if (!selection.skipped.empty())
        std::fprintf(lines, "; %zu file%s skipped", selection.skipped.size(), selection.skipped.size() == 1 ? "" : "s");
    if (!options.junit.empty() && code != SimulationError) std::fprintf(lines, "; JUnit %s", options.junit.c_str());
    std::fprintf(lines, "\ntest: %zu passed, %zu failed\n", passed, failed + errors);
    std::fflush(stdout);
    return code;
}

}  // namespace rvp::cli
