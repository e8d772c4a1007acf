#include "rtl/ekf/rtl_model/ekf_assoc_rtl.h"

#include <stdexcept>

#include "Vekf_assoc.h"

namespace rvp::ekf {

struct EkfAssocRtl::Model {
    VerilatedContext context;
    Vekf_assoc unit{&context, "ekf_assoc"};
    std::uint64_t reads_outstanding = 0;

    void clock() {
        unit.clk = 0;
        unit.eval();
        unit.clk = 1;
        unit.eval();
    }
    void idle_inputs() {
        unit.rd_ready = 0;
        unit.resp_valid = 0;
        unit.tbl_we = 0;
    }
};

EkfAssocRtl::EkfAssocRtl() : model_(std::make_unique<Model>()) { reset(); }

EkfAssocRtl::~EkfAssocRtl() { model_->unit.final(); }

void EkfAssocRtl::reset() {
    Model& m = *model_;
    m.idle_inputs();
    m.unit.start = 0;
    m.unit.rst = 1;
    for (int i = 0; i < 2; ++i) m.clock();
    m.unit.rst = 0;
    m.reads_outstanding = 0;
}

void EkfAssocRtl::start(const AssocCommand& cmd) {
    Model& m = *model_;
    Vekf_assoc& u = m.unit;
    if (u.busy) throw std::logic_error("ekf assoc rtl: start() while busy");
    m.idle_inputs();
    const std::size_t rows = cmd.size >= 3 ? std::min<std::size_t>(cmd.rows.size(), (cmd.size - 3) / 3) : 0;
    for (std::size_t r = 0; r < std::min<std::size_t>(rows, kAssocMaxLandmarks); ++r) {
        const AssocRow& row = cmd.rows[r];
        for (std::uint32_t w = 0; w < kAssocRowWords; ++w) {
            u.tbl_we = 1;
            u.tbl_addr = static_cast<std::uint32_t>(r) * kAssocRowStride + w;
            u.tbl_data = w < 18 ? row.h[w / 6][w % 6] : w < 21 ? row.nu[w - 18] : (row.skip ? 1u : 0u);
            m.clock();
        }
    }
    u.tbl_we = 0;
    u.cmd_capacity = cmd.capacity;
    u.cmd_size = cmd.size;
    for (int k = 0; k < 3; ++k) u.cmd_q[k] = cmd.q[k];
    u.start = 1;
    m.clock();
    u.start = 0;
    m.reads_outstanding = 0;
}

EkfRtlBatch EkfAssocRtl::run(std::uint64_t max_cycles, EkfRtlMemory& memory) {
    Model& m = *model_;
    Vekf_assoc& u = m.unit;
    EkfRtlBatch batch;
    while (u.busy && batch.cycles < max_cycles) {
        std::uint32_t bits = 0;
        u.resp_valid = 0;
        if (memory.read_response(bits) && m.reads_outstanding > 0) {
            u.resp_valid = 1;
            u.resp_data = bits;
            --m.reads_outstanding;
        }
        u.rd_ready = 0;
        if (u.rd_valid && memory.read_request(u.rd_addr)) {
            u.rd_ready = 1;
            ++m.reads_outstanding;
        }
        u.clk = 0;
        u.eval();
        if (u.stall) ++batch.stall_cycles;
        u.clk = 1;
        u.eval();
        ++batch.cycles;
    }
    m.idle_inputs();
    batch.done = !u.busy;
    return batch;
}

bool EkfAssocRtl::busy() const { return model_->unit.busy; }
bool EkfAssocRtl::error() const { return model_->unit.error; }

AssocResult EkfAssocRtl::result() const {
    const Vekf_assoc& u = model_->unit;
    AssocResult r;
    r.best_slot = u.best_slot;
    r.best_pi = u.best_pi;
    r.second_slot = u.second_slot;
    r.second_pi = u.second_pi;
    for (int k = 0; k < 3; ++k)
        for (int b = 0; b < 3; ++b) r.best_psi_inv[k][b] = u.best_psi_inv[3 * k + b];
    return r;
}

}  // namespace rvp::ekf
