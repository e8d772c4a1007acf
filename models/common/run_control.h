// How a run ends. Every model that can end the simulation (firmware exit, an unhandled trap, a fatal
// bus error of a DMA initiator, the time limit) reports through this one object, so the CLI can map
// the outcome to an exit code and the report can say why the run stopped.
#pragma once

#include <cstdint>
#include <string>

namespace rvp {

enum class StopKind {
    Running,       // not stopped yet
    FirmwareExit,  // firmware wrote an exit code to the simulation-control device
    Trap,          // a trap the firmware does not handle
    BusError,      // a fatal bus error (an initiator that cannot take a fault)
    TimeLimit,     // the scenario's simulated time limit passed
    Error,         // any other simulation error
};

const char* stop_kind_name(StopKind kind);

class RunControl {
public:
    // Records the outcome (only the first stop counts) and stops the SystemC kernel.
    void firmware_exit(std::int32_t code);
    void fail(StopKind kind, const std::string& message);

    StopKind kind() const { return kind_; }
    bool stopped() const { return kind_ != StopKind::Running; }
    std::int32_t exit_code() const { return exit_code_; }  // firmware's code (FirmwareExit)
    const std::string& message() const { return message_; }

private:
    void stop();
    StopKind kind_ = StopKind::Running;
    std::int32_t exit_code_ = 0;
    std::string message_;
};

}  // namespace rvp
