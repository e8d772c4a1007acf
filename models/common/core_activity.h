// Where a hardware core's time went over a run: busy (working), stalled (waiting, by reason) and
// idle (no job: before, between and after its runs, and a finished run waiting for the firmware).
// The report's "activity" object of a core's metrics; the parts tile the run.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <systemc>

namespace rvp {

struct CoreActivity {
    sc_core::sc_time busy;
    std::vector<std::pair<std::string, sc_core::sc_time>> stalls;  // reason, time (reasons in report order)

    // {"run_s", "busy_s", "stalled_s", "idle_s", "busy_share", "stalled_share", "idle_share",
    //  "stalled": {"<reason>_s": ...}}; shares of `run` (0 when the run has no length).
    nlohmann::ordered_json to_json(const sc_core::sc_time& run) const {
        sc_core::sc_time stalled;
        nlohmann::ordered_json by_reason = nlohmann::ordered_json::object();
        for (const auto& [reason, time] : stalls) {
            stalled += time;
            by_reason[reason + "_s"] = time.to_seconds();
        }
        const sc_core::sc_time idle = run > busy + stalled ? run - busy - stalled : sc_core::SC_ZERO_TIME;
        const double length = run.to_seconds();
        const auto share = [length](const sc_core::sc_time& t) { return length > 0 ? t.to_seconds() / length : 0.0; };
        return {{"run_s", length},
                {"busy_s", busy.to_seconds()},
                {"stalled_s", stalled.to_seconds()},
                {"idle_s", idle.to_seconds()},
                {"busy_share", share(busy)},
                {"stalled_share", share(stalled)},
                {"idle_share", share(idle)},
                {"stalled", by_reason}};
    }
};

}  // namespace rvp
