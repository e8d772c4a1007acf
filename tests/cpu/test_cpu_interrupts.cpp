// Interrupts: WFI lets SystemC time run until an enabled interrupt is pending, direct and vectored
// mtvec, the MEI > MSI > MTI priority, global enable, and a line raised from inside a store.
#include <gtest/gtest.h>

#include "tests/cpu/cpu_testbench.h"

using namespace rvp;
using namespace rvp::test;
using namespace rvp::test::enc;
using sc_core::sc_time;
using sc_core::SC_US;

namespace {
// Handler that records mcause and the time-ordered count, then exits with code 0x55.
Program recording_handler(std::uint32_t base) {
    Program h(base);
    h.li(t6, kTrapRecord);
    h.i(csrrs(t5, csrn::mcause, zero)).i(sw(t5, t6, 0));
    h.i(csrrs(t5, csrn::mepc, zero)).i(sw(t5, t6, 4));
    h.li(t5, 0x55);
    h.exit(t5);
    return h;
}
}  // namespace

TEST(CpuInterrupts, WfiWaitsForTheTimerInterrupt) {
    Bench bench(std::map<std::string, std::string>{{"clock", "100MHz"}});
    bench.load(recording_handler(0x4000));
    bench.irq->changes = {{sc_time(50, SC_US), 7, true}};
    Program p;
    set_mtvec(p, 0x4000);
    p.li(t0, 1u << 7).i(csrrw(zero, csrn::mie, t0));  // MTIE
    p.i(csrrsi(zero, csrn::mstatus, 8));              // MIE
    const std::uint32_t wfi_pc = p.here();
    p.i(wfi());
    p.i(addi(s0, zero, 1));  // not reached before the interrupt
    p.exit();
    bench.run_program(p);
    ASSERT_EQ(bench.run.exit_code(), 0x55);
    EXPECT_EQ(bench.memory->word(kTrapRecord), 0x80000007u);
    EXPECT_EQ(bench.memory->word(kTrapRecord + 4), wfi_pc + 4);  // mepc: the instruction after wfi
    EXPECT_EQ(bench.cpu->x(s0), 0u);
    const double wfi_s = bench.cpu->metrics()["wfi_time_s"].get<double>();
    EXPECT_GT(wfi_s, 45e-6);
    EXPECT_LT(wfi_s, 50e-6);
    // Busy CPI counts the cycles outside WFI only: the WFI cycles are the WFI time in clock periods
    // (whole periods, so within one), and busy plus WFI cycles are all cycles.
    const auto m = bench.cpu->metrics();
    const double hz = 100e6;  // the bench's cpu.clock
    EXPECT_NEAR(static_cast<double>(m["wfi_cycles"].get<std::uint64_t>()), wfi_s * hz, 1.0);
    const double instructions = m["instructions"].get<double>();
    EXPECT_NEAR(m["busy_cpi"].get<double>() * instructions + m["wfi_cycles"].get<double>(), m["cycles"].get<double>(),
                1e-6);
    EXPECT_LT(m["busy_cpi"].get<double>(), m["cpi"].get<double>());
    EXPECT_GE(sc_core::sc_time_stamp(), sc_time(50, SC_US));
    EXPECT_EQ(bench.cpu->metrics()["interrupts"], 1);
}

TEST(CpuInterrupts, VectoredModeJumpsToBasePlusFourTimesCause) {
    Bench bench;
    // Vector table at 0x4000: entry 7 (timer) at 0x401C jumps to the recorder; others loop forever.
    Program table(0x4000);
    for (int i = 0; i < 16; ++i) table.i(i == 7 ? jal(zero, 0x100 - 4 * i) : jal(zero, 0));
    bench.load(table);
    bench.load(recording_handler(0x4100));
    bench.irq->changes = {{sc_time(5, SC_US), 7, true}};
    Program p;
    p.li(t0, 0x4001).i(csrrw(zero, csrn::mtvec, t0));  // mode 1 = vectored
    p.li(t0, 1u << 7).i(csrrw(zero, csrn::mie, t0));
    p.i(csrrsi(zero, csrn::mstatus, 8));
    p.i(wfi());
    p.exit();
    bench.run_program(p);
    ASSERT_EQ(bench.run.exit_code(), 0x55);
    EXPECT_EQ(bench.memory->word(kTrapRecord), 0x80000007u);
}

TEST(CpuInterrupts, VectoredModeSendsExceptionsToTheBase) {
    Bench bench;
    Program table(0x4000);
    table.i(jal(zero, 0x100));  // entry 0: exceptions
    bench.load(table);
    bench.load(recording_handler(0x4100));
    Program p;
    p.li(t0, 0x4001).i(csrrw(zero, csrn::mtvec, t0));
    p.i(ecall());
    p.exit();
    bench.run_program(p);
    ASSERT_EQ(bench.run.exit_code(), 0x55);
    EXPECT_EQ(bench.memory->word(kTrapRecord), 11u);
}

TEST(CpuInterrupts, ExternalBeatsSoftwareBeatsTimer) {
    Bench bench;
    // The handler appends mcause to a list and clears the line it served through the control
    // register (bit number in the low byte, level in bit 8), then returns; after three it exits.
    bench.memory->on_control = [&](std::uint32_t v) { bench.cpu->set_irq(v & 0xFF, (v >> 8) & 1); };
    Program h(0x4000);
    h.li(t6, kTrapRecord);
    h.i(lw(t5, t6, 64));  // count
    h.i(slli(t4, t5, 2)).i(add(t4, t4, t6));
    h.i(csrrs(t3, csrn::mcause, zero)).i(sw(t3, t4, 0));
    h.i(addi(t5, t5, 1)).i(sw(t5, t6, 64));
    h.i(andi(t3, t3, 0xFF));  // interrupt number = mip bit; level 0 clears it
    h.li(t4, kControlAddress).i(sw(t3, t4, 0));
    h.i(addi(t4, zero, 3));
    h.i(bne(t5, t4, 24));  // skips li (8 bytes) and exit (12 bytes)
    h.li(t5, 0x55);
    h.exit(t5);
    h.i(mret());
    bench.load(h);
    bench.irq->changes = {{sc_time(3, SC_US), 7, true}, {sc_time(3, SC_US), 3, true}, {sc_time(3, SC_US), 11, true}};
    Program p;
    set_mtvec(p, 0x4000);
    p.li(t0, 0x888).i(csrrw(zero, csrn::mie, t0));
    p.i(wfi());                           // MIE = 0: wakes up without taking the interrupt
    p.i(csrrsi(zero, csrn::mstatus, 8));  // now all three are taken, highest priority first
    p.i(jal(zero, 0));
    bench.run_program(p, sc_time(1, sc_core::SC_MS));
    ASSERT_EQ(bench.run.exit_code(), 0x55);
    EXPECT_EQ(bench.memory->word(kTrapRecord + 0), 0x8000000Bu);
    EXPECT_EQ(bench.memory->word(kTrapRecord + 4), 0x80000003u);
    EXPECT_EQ(bench.memory->word(kTrapRecord + 8), 0x80000007u);
}

TEST(CpuInterrupts, WfiWithInterruptsGloballyDisabledResumesWithoutTrap) {
    Bench bench;
    bench.load(recording_handler(0x4000));
    bench.irq->changes = {{sc_time(20, SC_US), 11, true}};
    Program p;
    set_mtvec(p, 0x4000);
    p.li(t0, 1u << 11).i(csrrw(zero, csrn::mie, t0));  // MEIE, but mstatus.MIE stays 0
    p.i(wfi());
    p.i(csrrs(s0, csrn::mip, zero));
    p.exit();
    bench.run_program(p);
    ASSERT_EQ(bench.run.kind(), StopKind::FirmwareExit);
    EXPECT_EQ(bench.run.exit_code(), 0);
    EXPECT_EQ(bench.cpu->x(s0), 1u << 11);
    EXPECT_GE(sc_core::sc_time_stamp(), sc_time(20, SC_US));
}

TEST(CpuInterrupts, LineRaisedByAStoreIsTakenAfterThatStore) {
    Bench bench;
    bench.load(recording_handler(0x4000));
    bench.memory->on_control = [&](std::uint32_t v) { bench.cpu->set_irq(v & 0xFF, (v >> 8) & 1); };
    Program p;
    set_mtvec(p, 0x4000);
    p.li(t0, 1u << 3).i(csrrw(zero, csrn::mie, t0));
    p.i(csrrsi(zero, csrn::mstatus, 8));
    p.li(t1, kControlAddress).li(t2, 0x103);  // raise MSIP
    const std::uint32_t store_pc = p.here();
    p.i(sw(t2, t1, 0));
    p.i(addi(s0, zero, 1));  // must not run: the interrupt comes first
    p.exit();
    bench.run_program(p);
    ASSERT_EQ(bench.run.exit_code(), 0x55);
    EXPECT_EQ(bench.memory->word(kTrapRecord), 0x80000003u);
    EXPECT_EQ(bench.memory->word(kTrapRecord + 4), store_pc + 4);
    EXPECT_EQ(bench.cpu->x(s0), 0u);
}
