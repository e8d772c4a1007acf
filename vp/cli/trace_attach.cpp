#include "vp/cli/trace_attach.h"

namespace rvp::cli {

void attach_tracer(Soc& soc, trace::Tracer& tracer) {
    // Track order in the viewer follows this order: the CPU and the firmware first, then the data
    // path from the cameras to the cores, then the memory they share.
    soc.cpu.set_tracer(&tracer);
    soc.simctl.set_tracer(&tracer);
    soc.cam_left.set_tracer(&tracer);
    soc.cam_right.set_tracer(&tracer);
    soc.cam_rx_left.set_tracer(&tracer);
    soc.cam_rx_right.set_tracer(&tracer);
    soc.harris.set_tracer(&tracer);
    soc.ekf.set_tracer(&tracer);
    soc.dvi_out.set_tracer(&tracer);
    soc.ddr2.set_tracer(&tracer, soc.ddr2_initiators());
}

}  // namespace rvp::cli
