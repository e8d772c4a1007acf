#include "vp/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/input_file.h"
#include "vp/world/yaml_reader.h"

namespace rvp {

namespace fs = std::filesystem;
using config::Origin;

const char* op_name(Expectation::Op op) {
    switch (op) {
    case Expectation::Op::Contains: return "contains";
    case Expectation::Op::Equals: return "equals";
    case Expectation::Op::Below: return "below";
    case Expectation::Op::Above: return "above";
    case Expectation::Op::Within: return "within";
    case Expectation::Op::Trap: return "trap";
    }
    return "?";
}

const std::vector<std::string>& scenario_keys() {
    static const std::vector<std::string> keys = {"name",   "description", "seed",       "firmware", "time_limit",
                                                  "expect", "world",       "trajectory", "stereo"};
    return keys;
}

namespace {

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

Origin origin_of(const std::string& file, const YAML::Node& node) {
    const YAML::Mark m = node.Mark();
    // The document node of an empty file has no position (-1): the error is at its start.
    if (m.line < 0) return Origin{file, 1, 1};
    return Origin{file, m.line + 1, m.column + 1};
}

std::string scalar(const std::string& file, const YAML::Node& node, const std::string& what) {
    if (!node.IsScalar())
        throw InputError(origin_of(file, node), what + " must be a single value, not a " +
                                                    (node.IsMap()        ? "mapping"
                                                     : node.IsSequence() ? "list"
                                                                         : "null"));
    return node.Scalar();
}

struct Quantity {
    double value;            // in the SI base unit (s, Hz, bytes)
    Expectation::Unit unit;  // what the text was written with
};

// A number written with or without a unit, in SI base units (s, Hz, bytes).
Quantity quantity(const std::string& text) {
    using Unit = Expectation::Unit;
    std::size_t used = 0;
    double plain = 0;
    try {
        plain = std::stod(text, &used);
    } catch (const std::out_of_range&) {
        throw std::invalid_argument("'" + text + "' is beyond the range of a number");
    } catch (const std::invalid_argument&) {
        used = 0;  // not a plain number: perhaps a quantity with a unit
    }
    if (used > 0 && used == text.size()) {
        if (!std::isfinite(plain)) throw std::invalid_argument("'" + text + "' is not a finite number");
        return {plain, Unit::None};
    }
    try {
        return {static_cast<double>(config::parse_time_ps(text)) * 1e-12, Unit::Time};
    } catch (...) {}
    try {
        return {config::parse_frequency_hz(text), Unit::Frequency};
    } catch (...) {}
    try {
        return {static_cast<double>(config::parse_size_bytes(text)), Unit::Size};
    } catch (...) {}
    throw std::invalid_argument("'" + text + "' is not a number or a quantity with a unit");
}

std::int64_t parse_limit(const std::string& text, const Origin& origin) {
    std::int64_t ps = 0;
    try {
        ps = config::parse_time_ps(text);
    } catch (const std::invalid_argument& e) {
        throw InputError(origin, std::string("bad time_limit: ") + e.what());
    }
    if (ps <= 0) throw InputError(origin, "time_limit must be positive");
    return ps;
}

// A register value of a trap expectation: decimal or 0x hex, 32 bits.
std::uint32_t register_value(const std::string& file, const YAML::Node& node, const std::string& name) {
    const std::string text = scalar(file, node, "trap." + name);
    const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
    const std::string digits = hex ? text.substr(2) : text;
    const bool ok = !digits.empty() && digits.size() <= (hex ? 8u : 10u) &&
                    digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") == std::string::npos;
    const unsigned long long v = ok ? std::stoull(digits, nullptr, hex ? 16 : 10) : 0;
    if (!ok || v > 0xFFFFFFFFull)
        throw InputError(origin_of(file, node),
                         "trap." + name + " must be a 32-bit register value (decimal or 0x hex), not '" + text + "'");
    return static_cast<std::uint32_t>(v);
}

// `- trap: {mcause: N, mtval: X, pc: X}`, each register optional; `- trap:` alone is any trap.
Expectation parse_trap_expectation(const std::string& file, const YAML::Node& node, const Origin& origin) {
    Expectation e;
    e.origin = origin;
    e.op = Expectation::Op::Trap;
    e.metric = "run.trap";
    if (node.size() != 1)
        throw InputError(origin, "a trap expectation has the key 'trap' alone: - trap: {mcause: N, mtval: X, pc: X}");
    const YAML::Node trap = node["trap"];
    if (trap.IsNull()) return e;
    if (!trap.IsMap())
        throw InputError(origin_of(file, trap), "trap takes a mapping of registers: {mcause: N, mtval: X, pc: X}");
    static const std::vector<std::string> registers = {"mcause", "mtval", "pc"};
    for (const auto& kv : trap) {
        const std::string key = scalar(file, kv.first, "a key of trap");
        if (std::find(registers.begin(), registers.end(), key) == registers.end())
            throw InputError(origin_of(file, kv.first),
                             "unknown key '" + key + "' in trap; allowed: " + joined(config::nearest(key, registers)));
        const std::uint32_t v = register_value(file, kv.second, key);
        (key == "mcause" ? e.mcause : key == "mtval" ? e.mtval : e.pc) = v;
    }
    return e;
}

Expectation parse_expectation(const std::string& file, const YAML::Node& node) {
    const Origin origin = origin_of(file, node);
    if (!node.IsMap())
        throw InputError(origin,
                         "an expectation is a mapping: {metric: NAME, <op>: VALUE} with <op> one of "
                         "contains, equals, below, above, within; or {trap: {mcause: N}}");
    if (node["trap"]) return parse_trap_expectation(file, node, origin);
    Expectation e;
    e.origin = origin;
    static const std::vector<std::string> allowed = {"metric", "contains", "equals", "below",
                                                     "above",  "within",   "trap"};
    int ops = 0;
    for (const auto& kv : node) {
        const std::string key = scalar(file, kv.first, "a key of an expectation");
        const Origin at = origin_of(file, kv.first);
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
            throw InputError(
                at, "unknown key '" + key + "' in expectation; allowed: " + joined(config::nearest(key, allowed)));
        if (key == "metric") {
            e.metric = scalar(file, kv.second, "metric");
            continue;
        }
        ++ops;
        const Origin value_at = origin_of(file, kv.second);
        try {
            if (key == "within") {
                if (!kv.second.IsSequence() || kv.second.size() != 2)
                    throw InputError(value_at, "within takes a list of two bounds: [LOW, HIGH]");
                e.op = Expectation::Op::Within;
                const std::string low = scalar(file, kv.second[0], "bound");
                const std::string high = scalar(file, kv.second[1], "bound");
                e.text = "[" + low + ", " + high + "]";
                const Quantity l = quantity(low), h = quantity(high);
                if (l.unit != h.unit && l.unit != Expectation::Unit::None && h.unit != Expectation::Unit::None)
                    throw InputError(value_at, "within: LOW and HIGH are different quantities");
                e.low = l.value;
                e.high = h.value;
                e.unit = l.unit != Expectation::Unit::None ? l.unit : h.unit;
                if (e.low > e.high) throw InputError(value_at, "within: LOW is greater than HIGH");
            } else {
                const std::string text = scalar(file, kv.second, key);
                if (key == "contains") {
                    e.op = Expectation::Op::Contains;
                    e.text = text;
                } else if (key == "equals") {
                    e.op = Expectation::Op::Equals;
                    e.text = text;
                    try {
                        const Quantity q = quantity(text);
                        e.number = q.value;
                        e.unit = q.unit;
                        e.numeric = true;
                    } catch (const std::invalid_argument&) {}
                } else {
                    e.op = key == "below" ? Expectation::Op::Below : Expectation::Op::Above;
                    e.text = text;
                    const Quantity q = quantity(text);
                    e.number = q.value;
                    e.unit = q.unit;
                }
            }
        } catch (const std::invalid_argument& x) {
            throw InputError(value_at, std::string("bad value for '") + key + "': " + x.what());
        }
    }
    if (e.metric.empty()) throw InputError(origin, "expectation without 'metric: NAME'");
    if (ops != 1)
        throw InputError(origin, "an expectation needs exactly one of: contains, equals, below, above, within");
    return e;
}

// A program name (no '/', no ".elf") is looked for, in this order, as NAME.elf and build/NAME.elf
// next to the scenario (a user's own program, e.g. from robot-vp new-firmware --dir), then in
// `firmware_dir` (the build's programs). A path is relative to the scenario's folder.
std::string resolve_firmware(const std::string& value, const std::string& directory, const std::string& firmware_dir,
                             const Origin& origin) {
    const bool is_path =
        value.find('/') != std::string::npos || (value.size() > 4 && value.compare(value.size() - 4, 4, ".elf") == 0);
    std::vector<fs::path> candidates;
    if (is_path)
        candidates.push_back(fs::path(value).is_absolute() ? fs::path(value) : fs::path(directory) / value);
    else
        candidates = {fs::path(directory) / (value + ".elf"), fs::path(directory) / "build" / (value + ".elf"),
                      fs::path(firmware_dir) / (value + ".elf")};
    std::string looked;
    for (const fs::path& p : candidates) {
        std::error_code ec;  // set for names stat() refuses (too long, a symlink loop): check_input_file words them
        if (!fs::exists(p, ec) && !ec) {
            looked += (looked.empty() ? "" : ", ") + p.lexically_normal().string();
            continue;
        }
        check_input_file(p.lexically_normal().string(), input_limit::kElf, "firmware", origin);
        return p.lexically_normal().string();
    }
    throw InputError(origin, "firmware '" + value + "' not found (looked for " + looked + ")" +
                                 (is_path ? "" : "; is the firmware built?"));
}

void apply_override(Scenario& s, config::Settings& settings, const std::string& item, const std::string& firmware_dir) {
    const Origin origin{"--set " + item, 0, 0};
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(origin, "expected KEY=VALUE (e.g. cpu.quantum=2us)");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
        if (key == "seed")
            s.seed = parse_seed(value, origin);
        else if (key == "time_limit")
            s.time_limit_ps = parse_limit(value, origin);
        else if (key == "firmware") {
            s.firmware = value;
            s.firmware_path = resolve_firmware(value, s.directory, firmware_dir, origin);
        } else
            throw InputError(origin, "unknown key '" + key +
                                         "'; allowed: seed, time_limit, firmware, or "
                                         "MODEL.KEY with MODEL one of " +
                                         joined(settings.registry().model_names()));
        return;
    }
    settings.set(key.substr(0, dot), key.substr(dot + 1), value, origin);
}

}  // namespace

std::uint64_t parse_seed(const std::string& text, const Origin& origin) {
    // Decimal digits only: no sign, no leading zero (not octal), no more than 64 bits.
    const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    if (digits && text.size() > 1 && text[0] == '0')
        throw InputError(origin, "seed '" + text + "' has a leading zero (octal is not read); write it in decimal");
    if (digits) {
        try {
            return std::stoull(text);
        } catch (const std::out_of_range&) {
            throw InputError(origin, "seed '" + text + "' is beyond 64 bits (at most 18446744073709551615)");
        }
    }
    throw InputError(origin, "seed must be a non-negative integer, not '" + text + "'");
}

bool expects_trap(const Scenario& scenario) {
    return std::any_of(scenario.expect.begin(), scenario.expect.end(),
                       [](const Expectation& e) { return e.op == Expectation::Op::Trap; });
}

bool expects_end(const Scenario& scenario, StopKind stop) {
    switch (stop) {
    case StopKind::FirmwareExit: return true;
    case StopKind::Trap: return expects_trap(scenario);
    case StopKind::BusError:
    case StopKind::TimeLimit:
        return std::any_of(scenario.expect.begin(), scenario.expect.end(), [stop](const Expectation& e) {
            return e.metric == "run.stop" && e.op == Expectation::Op::Equals && !e.numeric &&
                   e.text == stop_kind_name(stop);
        });
    default: return false;
    }
}

bool names_exit_code(const Scenario& scenario) {
    return std::any_of(scenario.expect.begin(), scenario.expect.end(),
                       [](const Expectation& e) { return e.metric == "run.exit_code"; });
}

Expectation implicit_exit_code_expectation() {
    Expectation e;
    e.metric = "run.exit_code";
    e.op = Expectation::Op::Equals;
    e.text = "0";
    e.numeric = true;
    e.number = 0;
    e.origin = Origin{"implicit: a firmware exit other than 0 fails unless an expectation names run.exit_code", 0, 0};
    return e;
}

Scenario load_scenario(const std::string& path, config::Settings& settings, const std::vector<std::string>& overrides,
                       const std::string& firmware_dir) {
    Scenario s;
    YAML::Node root;
    s.file = path;
    s.directory = fs::path(path).parent_path().string();
    if (s.directory.empty()) s.directory = ".";
    const std::string text = read_input_file(path, input_limit::kText, "scenario file");
    try {
        root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        throw InputError(Origin{path, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg);
    } catch (const YAML::Exception& e) {
        throw InputError(Origin{path, 0, 0}, std::string("cannot read YAML: ") + e.what());
    }
    if (root.IsNull())
        throw InputError(Origin{path, 1, 1},
                         "the scenario file holds no keys (it is empty, or only blanks and comments); a scenario "
                         "needs at least name: and firmware:");
    if (!root.IsMap()) throw InputError(origin_of(path, root), "a scenario is a mapping of keys (name, firmware, ...)");
    world::require_unique_keys(root, path);

    std::vector<std::string> allowed = scenario_keys();
    for (const auto& m : settings.registry().model_names()) allowed.push_back(m);

    bool has_name = false, has_scene = false;
    s.time_limit_ps = 1000000000000LL;  // 1 s of simulated time unless the scenario says otherwise
    for (const auto& kv : root) {
        const std::string key = scalar(path, kv.first, "a key");
        const Origin at = origin_of(path, kv.first);
        const YAML::Node& v = kv.second;
        if (key == "name") {
            s.name = scalar(path, v, "name");
            // The name is the default output folder out/<name>: it must not lead anywhere else.
            const bool plain =
                !s.name.empty() && s.name.find("..") == std::string::npos && s.name[0] != '.' &&
                s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                    std::string::npos;
            if (!plain)
                throw InputError(origin_of(path, v),
                                 "name '" + s.name +
                                     "' is not a plain name (it names the output folder out/<name>); "
                                     "allowed: letters, digits, '_', '-' and '.', not starting with "
                                     "'.', no '..'");
            has_name = true;
        } else if (key == "description") {
            s.description = scalar(path, v, "description");
        } else if (key == "seed") {
            s.seed = parse_seed(scalar(path, v, "seed"), origin_of(path, v));
        } else if (key == "time_limit") {
            s.time_limit_ps = parse_limit(scalar(path, v, "time_limit"), origin_of(path, v));
        } else if (key == "firmware") {
            s.firmware = scalar(path, v, "firmware");
            if (!firmware_dir.empty())
                s.firmware_path = resolve_firmware(s.firmware, s.directory, firmware_dir, origin_of(path, v));
        } else if (key == "world" || key == "trajectory" || key == "stereo") {
            has_scene = true;
        } else if (key == "expect") {
            if (!v.IsSequence()) throw InputError(origin_of(path, v), "expect is a list of expectations");
            for (const auto& item : v) s.expect.push_back(parse_expectation(path, item));
        } else if (settings.registry().model(key)) {
            if (v.IsNull()) continue;
            if (!v.IsMap())
                throw InputError(origin_of(path, v),
                                 "'" + key + "' takes a mapping of its keys (see robot-vp list " + key + ")");
            for (const auto& entry : v) {
                const std::string name = scalar(path, entry.first, "a key of '" + key + "'");
                // An unknown key is reported where the key is, a bad value where the value is.
                const bool known = settings.registry().key(key, name) != nullptr;
                settings.set(key, name, scalar(path, entry.second, key + "." + name),
                             origin_of(path, known && !entry.second.IsNull() ? entry.second : entry.first));
            }
        } else {
            throw InputError(at, "unknown key '" + key + "'; allowed: " + joined(config::nearest(key, allowed)));
        }
    }
    if (!has_name) throw InputError(Origin{path, 1, 1}, "missing required key 'name'");
    if (has_scene) s.scene = std::make_shared<const world::Scene>(world::load_scene(root, path));
    for (const auto& item : overrides) apply_override(s, settings, item, firmware_dir);
    return s;
}

namespace {

const char* unit_name(Expectation::Unit unit) {
    switch (unit) {
    case Expectation::Unit::None: return "no unit";
    case Expectation::Unit::Time: return "a time";
    case Expectation::Unit::Frequency: return "a frequency";
    case Expectation::Unit::Size: return "a size";
    }
    return "?";
}

bool ends_with(const std::string& text, const std::string& end) {
    return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

std::vector<std::string> split_path(const std::string& metric) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t dot = metric.find('.', start);
        parts.push_back(metric.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) return parts;
        start = dot + 1;
    }
}

void leaves(const nlohmann::ordered_json& node, const std::string& path, std::vector<std::string>& out) {
    if (node.is_object() && !node.empty()) {
        for (const auto& item : node.items())
            leaves(item.value(), path.empty() ? item.key() : path + "." + item.key(), out);
    } else {
        out.push_back(node.is_array() ? path + ".N" : node.is_object() ? path + ".*" : path);
    }
}

}  // namespace

Expectation::Unit metric_unit(const std::string& metric) {
    const std::string last = split_path(metric).back();
    if (ends_with(last, "_s")) return Expectation::Unit::Time;
    if (ends_with(last, "_hz")) return Expectation::Unit::Frequency;
    if (ends_with(last, "_bytes") || last == "bytes") return Expectation::Unit::Size;
    return Expectation::Unit::None;
}

std::vector<std::string> metric_names(const MetricCatalogue& catalogue) {
    std::vector<std::string> out;
    leaves(catalogue.names, "", out);
    return out;
}

void check_expectations(const std::vector<Expectation>& expect, const MetricCatalogue& catalogue) {
    for (const Expectation& e : expect) {
        if (e.op == Expectation::Op::Trap) continue;  // run.trap, whatever the trap
        const bool open = std::any_of(catalogue.open.begin(), catalogue.open.end(), [&e](const std::string& section) {
            return e.metric == section || e.metric.rfind(section + ".", 0) == 0;
        });
        const std::vector<std::string> parts = split_path(e.metric);
        const nlohmann::ordered_json* node = &catalogue.names;
        std::string walked;
        for (std::size_t i = 0; i < parts.size() && !open; ++i) {
            // A list's items, and the keys of a mapping empty before the run (requests by source
            // number), come with the run.
            if (node->is_array() || (node->is_object() && node->empty())) break;
            if (!node->is_object() || !node->contains(parts[i])) {
                std::vector<std::string> names;
                if (node->is_object())
                    for (const auto& item : node->items())
                        names.push_back(walked.empty() ? item.key() : walked + "." + item.key());
                std::vector<std::string> nearest = config::nearest(e.metric, names);
                if (nearest.size() > 5) nearest.resize(5);
                throw InputError(e.origin, "metric '" + e.metric + "' is not one this platform produces" +
                                               (node->is_object() ? "; nearest: " + joined(nearest)
                                                                  : " ('" + walked + "' is a value, not a section)") +
                                               " (robot-vp list --metrics)");
            }
            node = &(*node)[parts[i]];
            walked += (walked.empty() ? "" : ".") + parts[i];
        }
        if (!open && node->is_object() && !node->empty()) {
            std::vector<std::string> inside = metric_names({*node, {}});
            if (inside.size() > 8) inside.resize(8);
            for (std::string& name : inside) name = e.metric + "." + name;
            throw InputError(e.origin, "metric '" + e.metric +
                                           "' is a section, not a value; its metrics include: " + joined(inside));
        }
        const Expectation::Unit unit = metric_unit(e.metric);
        if (e.unit != Expectation::Unit::None && e.unit != unit)
            throw InputError(e.origin,
                             "'" + describe(e) + "': the value is " + unit_name(e.unit) + " but " + e.metric +
                                 (unit == Expectation::Unit::None ? " has no unit of those (write a plain number)"
                                                                  : " is " + std::string(unit_name(unit))));
    }
}

bool evaluate(const Expectation& e, const nlohmann::ordered_json& metrics, nlohmann::ordered_json& value) {
    // Walk "a.b.c" through nested objects; a number indexes a list ("harris.run_records.0.cycles").
    const nlohmann::ordered_json* node = &metrics;
    std::size_t start = 0;
    while (node && start <= e.metric.size()) {
        const std::size_t dot = e.metric.find('.', start);
        const std::string part = e.metric.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (node->is_array() && !part.empty() && part.size() < 10 &&
            part.find_first_not_of("0123456789") == std::string::npos) {
            const std::size_t index = std::stoul(part);
            node = index < node->size() ? &(*node)[index] : nullptr;
        } else if (node->is_object() && node->contains(part)) {
            node = &(*node)[part];
        } else {
            node = nullptr;
        }
        if (!node) break;
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    if (!node) {
        value = nullptr;
        return false;
    }
    value = *node;
    using Op = Expectation::Op;
    if (e.op == Op::Trap) {
        const auto matches = [&node](const char* field, const std::optional<std::uint32_t>& want) {
            return !want || (node->contains(field) && (*node)[field].is_number_unsigned() &&
                             (*node)[field].get<std::uint32_t>() == *want);
        };
        return node->is_object() && matches("mcause", e.mcause) && matches("mtval", e.mtval) && matches("pc", e.pc);
    }
    if (e.op == Op::Contains) {
        // A list (the report's warnings, say) contains the text when one of its strings does.
        auto holds = [&e](const nlohmann::ordered_json& v) {
            return v.is_string() && v.get<std::string>().find(e.text) != std::string::npos;
        };
        if (node->is_array()) return std::any_of(node->begin(), node->end(), holds);
        return holds(*node);
    }
    if (e.op == Op::Equals && !(e.numeric && node->is_number())) {
        if (node->is_string()) return node->get<std::string>() == e.text;
        if (node->is_boolean()) return (node->get<bool>() ? "true" : "false") == e.text;
        return false;
    }
    if (!node->is_number()) return false;
    const double x = node->get<double>();
    switch (e.op) {
    case Op::Equals: return x == e.number;
    case Op::Below: return x < e.number;
    case Op::Above: return x > e.number;
    case Op::Within: return x >= e.low && x <= e.high;
    default: return false;
    }
}

std::string describe(const Expectation& e) {
    if (e.op == Expectation::Op::Trap) {
        std::string text = "trap";
        char hex[16];
        if (e.mcause) text += " mcause " + std::to_string(*e.mcause);
        if (e.mtval) std::snprintf(hex, sizeof hex, "0x%08x", *e.mtval), text += std::string(" mtval ") + hex;
        if (e.pc) std::snprintf(hex, sizeof hex, "0x%08x", *e.pc), text += std::string(" pc ") + hex;
        return text;
    }
    const bool quoted = e.op == Expectation::Op::Contains || (e.op == Expectation::Op::Equals && !e.numeric);
    return e.metric + " " + op_name(e.op) + " " + (quoted ? "\"" + e.text + "\"" : e.text);
}

nlohmann::ordered_json evaluate_all(const std::vector<Expectation>& expect, const nlohmann::ordered_json& metrics,
                                    int& failed) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    failed = 0;
    for (const Expectation& e : expect) {
        nlohmann::ordered_json value;
        const bool pass = evaluate(e, metrics, value);
        failed += pass ? 0 : 1;
        out.push_back({{"expectation", describe(e)},
                       {"where", e.origin.where()},
                       {"value", value},
                       {"verdict", pass ? "pass" : "fail"}});
    }
    return out;
}

nlohmann::ordered_json settings_json(const config::Settings& settings, const std::vector<std::string>& models) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& model : settings.registry().models()) {
        if (!models.empty() && std::find(models.begin(), models.end(), model.name) == models.end()) continue;
        nlohmann::ordered_json keys = nlohmann::ordered_json::object();
        for (const auto& key : model.keys)
            keys[key.name] = config::format_value(key, settings.at(model.name, key.name).value);
        out[model.name] = keys;
    }
    return out;
}

}  // namespace rvp
