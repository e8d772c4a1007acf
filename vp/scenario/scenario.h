// Scenario files: one YAML file says the platform settings (one mapping per model, keys as the
// models declare them), the firmware, the time limit, the seed and what must hold (`expect:`).
// Every user error is a InputError with FILE:LINE:COL and what is allowed.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/config.h"
#include "core/run_control.h"
#include "vp/world/scene.h"

namespace rvp {

struct Expectation {
    // Trap: the run ends with an unhandled firmware trap (`- trap: {mcause: 2}`), whose registers
    // match those the scenario gives; such a run ends normally (exit code 0 or 1), not as an error.
    enum class Op { Contains, Equals, Below, Above, Within, Trap };
    std::string metric;  // "<model>.<metric>" or "run.<field>", a path into report metrics ("run.trap" for Trap)
    Op op = Op::Equals;
    std::string text;          // the expected value as written (the operand of Contains / text Equals)
    double number = 0;         // Equals / Below / Above (in the metric's SI base unit)
    double low = 0, high = 0;  // Within, inclusive
    bool numeric = false;      // Equals compares numbers (else text)
    // The unit the expected value was written with (None: a plain number, taken in the metric's own
    // unit). A unit must match the metric's: names ending _s are seconds, _hz hertz, _bytes bytes.
    enum class Unit { None, Time, Frequency, Size };
    Unit unit = Unit::None;
    std::optional<std::uint32_t> mcause, mtval, pc;  // Trap: the registers that must match (none: any trap)
    config::Origin origin;
};

const char* op_name(Expectation::Op op);

struct Scenario {
    std::string file;       // as given on the command line
    std::string directory;  // the scenario file's directory (relative paths resolve from it)
    std::string name;
    std::string description;
    std::uint64_t seed = 1;
    std::string firmware;       // as written (a program name or a path)
    std::string firmware_path;  // resolved ELF path
    std::int64_t time_limit_ps = 0;
    std::vector<Expectation> expect;
    // The rendered world: world:, trajectory: and stereo: sections (absent when the file has none).
    std::shared_ptr<const world::Scene> scene;
};

// A seed as written in the scenario, --set seed= or --seed: a decimal integer of 0 .. 2^64 - 1.
// Throws InputError at `origin` otherwise (no sign, no leading zero, nothing beyond 64 bits).
std::uint64_t parse_seed(const std::string& text, const config::Origin& origin);

// Whether the scenario expects its run to end with a trap (an expectation `trap:`).
bool expects_trap(const Scenario& scenario);
// Whether the scenario expects its run to end the way `stop` says: a trap by `- trap:`, a bus error
// or the time limit by `run.stop equals bus_error` (or time_limit). A firmware exit is always a
// normal end; other errors and interruptions never are.
bool expects_end(const Scenario& scenario, StopKind stop);
// Whether an expectation names the firmware's exit code (run.exit_code); without one, a firmware
// exit other than 0 fails the run (implicit_exit_code_expectation).
bool names_exit_code(const Scenario& scenario);
// "run.exit_code equals 0", added to a run's expectations when the scenario has none on the code.
Expectation implicit_exit_code_expectation();

// Top-level keys that are not model names.
const std::vector<std::string>& scenario_keys();

// Parses the file, applies it to `settings`, then applies `overrides` ("key=value", as --set gives
// them; a key is "model.key" or one of seed, time_limit, firmware). A program name (no '/'
// and no ".elf") is found as NAME.elf, then build/NAME.elf, next to the scenario, then in
// `firmware_dir`; with an empty `firmware_dir` the firmware is not
// resolved (replay needs none). `firmware` is optional here: `run` needs it, `replay` does not.
Scenario load_scenario(const std::string& path, config::Settings& settings, const std::vector<std::string>& overrides,
                       const std::string& firmware_dir);

// The metrics a scenario's platform produces, known before it runs: the report's metrics object as
// the models give it before the simulation (its values are placeholders), and the sections whose
// names only the run decides (a firmware link's report, the warning counts), as dotted paths.
struct MetricCatalogue {
    nlohmann::ordered_json names = nlohmann::ordered_json::object();
    std::vector<std::string> open;
};

// What a metric's name says its unit is: _s seconds, _hz hertz, _bytes bytes; None for the rest
// (counts, and values in other units such as _ns or _mm, compared as plain numbers).
Expectation::Unit metric_unit(const std::string& metric);

// Every leaf of `catalogue.names` as "model.metric", in report order (lists as "model.metric.N",
// mappings whose keys only the run gives as "model.metric.*").
std::vector<std::string> metric_names(const MetricCatalogue& catalogue);

// Throws InputError at the expectation when its metric is not one the platform produces (with the
// nearest names that are), names a section rather than a value, or when its value carries a unit
// other than the metric's ("cpu.instructions above: 10ms").
void check_expectations(const std::vector<Expectation>& expect, const MetricCatalogue& catalogue);

// Evaluates one expectation on the report's metrics; `value` receives the metric's value (null if
// the metric does not exist, which fails the expectation).
bool evaluate(const Expectation& e, const nlohmann::ordered_json& metrics, nlohmann::ordered_json& value);
// "metric op value" as the scenario wrote it.
std::string describe(const Expectation& e);
// Every expectation as the report lists it (expectation, where, value, verdict); `failed` counts
// the ones that do not hold.
nlohmann::ordered_json evaluate_all(const std::vector<Expectation>& expect, const nlohmann::ordered_json& metrics,
                                    int& failed);
// The effective values of `models` (all declared models when empty), formatted with their units.
nlohmann::ordered_json settings_json(const config::Settings& settings, const std::vector<std::string>& models = {});

}  // namespace rvp
