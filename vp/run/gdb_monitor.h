// The platform's `monitor` commands for gdb (qRcmd), in the spirit of Renode's monitor: what the
// board's debugger cannot show but the VP knows. All read the models without side effects.
//   monitor time           simulated time (the CPU's and SystemC's), cycles, instructions
//   monitor regs DEVICE    a register device's registers by name, with their values now
//   monitor stats          the CPU's and the DDR2 controller's statistics so far
//   monitor mark TEXT      a marker instant in the --trace timeline at the CPU's time
#pragma once

#include "core/tracer.h"
#include "models/gdb/gdb_server.h"
#include "vp/platform/soc.h"

namespace rvp::run {

// `tracer` may be null (no --trace): `mark` then says so. `soc` and `tracer` must outlive `gdb`.
void add_monitor_commands(GdbServer& gdb, Soc& soc, trace::Tracer* tracer);

}  // namespace rvp::run
