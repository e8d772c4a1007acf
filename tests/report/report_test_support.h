// Helpers for the report.html tests: reading pages, cutting out one chart, and loading a page in a
// headless Chromium.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rvp::report_test {

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline nlohmann::ordered_json read_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::ordered_json::parse(in);
}

inline std::size_t count(const std::string& haystack, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = haystack.find(needle); at != std::string::npos;
         at = haystack.find(needle, at + needle.size()))
        ++n;
    return n;
}

// The <figure id="ID"> ... </figure> element of a page, or "" if it is not there.
inline std::string figure(const std::string& page, const std::string& id) {
    const std::size_t start = page.find("<figure class=\"chart\" id=\"" + id + "\">");
    if (start == std::string::npos) return "";
    const std::size_t end = page.find("</figure>", start);
    return page.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

// The widths of the segments of one stage in a chart, in row order.
inline std::vector<double> segment_widths(const std::string& chart, const std::string& stage) {
    std::vector<double> widths;
    const std::regex rect("data-stage=\"" + stage + "\" x=\"[0-9.]+\" y=\"[0-9]+\" width=\"([0-9.]+)\"");
    for (std::sregex_iterator it(chart.begin(), chart.end(), rect), end; it != end; ++it)
        widths.push_back(std::stod((*it)[1].str()));
    return widths;
}

// The text of every <text class="CLASS"> of a chart, in order.
inline std::vector<std::string> texts(const std::string& chart, const std::string& css_class) {
    std::vector<std::string> out;
    const std::regex element("<text class=\"" + css_class + "\"[^>]*>([^<]*)</text>");
    for (std::sregex_iterator it(chart.begin(), chart.end(), element), end; it != end; ++it)
        out.push_back((*it)[1].str());
    return out;
}

// What a page shows as text: the markup without tags, style sheets and scripts (attributes such as
// data: URIs are not text a reader sees). A scan, not a regex: the pages hold megabytes in one tag.
inline std::string rendered_text(const std::string& page) {
    std::string out;
    std::size_t at = 0;
    while (at < page.size()) {
        const std::size_t open = page.find('<', at);
        out.append(page, at, (open == std::string::npos ? page.size() : open) - at);
        if (open == std::string::npos) break;
        for (const char* hidden : {"style", "script"})
            if (page.compare(open + 1, std::strlen(hidden), hidden) == 0) {
                const std::size_t close = page.find(std::string("</") + hidden, open);
                at = close == std::string::npos ? page.size() : close;
            }
        const std::size_t close = page.find('>', std::max(at, open));
        at = close == std::string::npos ? page.size() : close + 1;
        out += ' ';
    }
    return out;
}

// Numbers in exponent notation (9.92299e+06, 5.12986e-09, 1e-3) among the words of `text`: the
// reports show none. Hexadecimal words (0x8054e000) and names are not numbers.
inline std::vector<std::string> exponent_numbers(const std::string& text) {
    static const std::regex exponent("[-+]?([0-9]+\\.?[0-9]*|\\.[0-9]+)[eE][-+]?[0-9]+");
    std::vector<std::string> out;
    std::string word;
    for (std::size_t i = 0; i <= text.size(); ++i) {
        const char c = i < text.size() ? text[i] : ' ';
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-') {
            word += c;
            continue;
        }
        while (!word.empty() && word.back() == '.') word.pop_back();  // a sentence's full stop
        if (!word.empty() && word.size() < 40 && std::regex_match(word, exponent)) out.push_back(word);
        word.clear();
    }
    return out;
}

// A headless Chromium found on PATH (or RVP_CHROMIUM), for the browser checks.
inline std::optional<std::string> chromium() {
    if (const char* given = std::getenv("RVP_CHROMIUM")) return std::string(given);
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
        const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
        if (std::system(probe.c_str()) == 0) return std::string(name);
    }
    return std::nullopt;
}

struct BrowserLoad {
    int exit_status = -1;
    std::string dom;                   // the DOM after loading (--dump-dom)
    std::vector<std::string> console;  // every console message: the pages have no scripts, so each is an error
};

// Loads `page` in a headless Chromium with a private profile under `work_dir` and collects what the
// page logged to its console (script errors, blocked loads, content-security-policy violations).
inline BrowserLoad load_in_browser(const std::string& browser, const std::filesystem::path& page,
                                   const std::filesystem::path& work_dir) {
    namespace fs = std::filesystem;
    fs::create_directories(work_dir);
    const fs::path dom_file = work_dir / "dom.html", log_file = work_dir / "browser.log";
    const std::string command =
        "timeout 180 " + browser + " --headless --disable-gpu --no-sandbox --no-first-run --user-data-dir='" +
        (work_dir / "profile").string() + "' --enable-logging=stderr --v=0 --dump-dom 'file://" +
        fs::absolute(page).string() + "' >'" + dom_file.string() + "' 2>'" + log_file.string() + "'";
    BrowserLoad load;
    load.exit_status = std::system(command.c_str());
    load.dom = read_text(dom_file);
    std::ifstream log(log_file);
    for (std::string line; std::getline(log, line);)
        if (line.find(":CONSOLE") != std::string::npos) load.console.push_back(line);
    return load;
}

}  // namespace rvp::report_test
