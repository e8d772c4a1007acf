// A trap while mtvec still holds its reset value: the report (stderr and trap_report()) and
// StopKind::Trap; execution stops there.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/cpu/cpu_testbench.h"

using namespace rvp;
using namespace rvp::test;
using namespace rvp::test::enc;

TEST(CpuUnhandled, IllegalInstructionProducesReportAndTrapStop) {
    Bench bench;
    Program p(0x100);
    p.li(a0, 0x12345678).li(s11, 0xCAFE0000u);
    p.li(t0, 0x40490FDBu).i(fmv_w_x(10, t0));  // fa0 = pi
    const std::uint32_t at = p.here();
    p.i(0x0000007Fu);        // opcode 0x7F (a >= 64-bit encoding): illegal
    p.i(addi(s0, zero, 1));  // must not execute
    p.exit();
    testing::internal::CaptureStderr();
    bench.run_program(p);
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_EQ(bench.run.kind(), StopKind::Trap);
    EXPECT_EQ(bench.cpu->x(s0), 0u);
    EXPECT_EQ(bench.cpu->pc(), at);
    const std::string& report = bench.cpu->trap_report();
    EXPECT_NE(report.find("illegal instruction"), std::string::npos) << report;
    EXPECT_NE(report.find("mcause 2"), std::string::npos) << report;
    char pc_text[32];
    std::snprintf(pc_text, sizeof pc_text, "pc 0x%08x", at);
    EXPECT_NE(report.find(pc_text), std::string::npos) << report;
    EXPECT_NE(report.find("instruction 0x0000007f"), std::string::npos) << report;
    EXPECT_NE(report.find("mtval 0x0000007f"), std::string::npos) << report;
    EXPECT_NE(report.find("x10 a0   0x12345678"), std::string::npos) << report;
    EXPECT_NE(report.find("x27 s11  0xcafe0000"), std::string::npos) << report;
    EXPECT_NE(report.find("f10 fa0  0x40490fdb"), std::string::npos) << report;
    EXPECT_NE(report.find("x0  zero 0x00000000"), std::string::npos) << report;
    EXPECT_NE(err.find(report), std::string::npos);
    EXPECT_NE(bench.run.message().find(std::string("unhandled trap: illegal instruction at ") + pc_text),
              std::string::npos)
        << bench.run.message();
}

TEST(CpuUnhandled, LoadFromUnmappedAddressWithoutHandler) {
    Bench bench;
    Program p;
    p.li(a0, 0x30000000).i(lw(a1, a0, 4));
    p.exit();
    testing::internal::CaptureStderr();
    bench.run_program(p);
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_EQ(bench.run.kind(), StopKind::Trap);
    EXPECT_NE(bench.cpu->trap_report().find("load access fault (mcause 5"), std::string::npos);
    EXPECT_NE(bench.cpu->trap_report().find("mtval 0x30000004"), std::string::npos);
    EXPECT_NE(err.find("load error at 0x30000004"), std::string::npos) << err;
}

TEST(CpuUnhandled, CompressedInstructionIsShownAs16Bit) {
    Bench bench;
    Program p;
    p.c(c_nop()).c(0x0000);  // the all-zero halfword
    testing::internal::CaptureStderr();
    bench.run_program(p);
    testing::internal::GetCapturedStderr();
    ASSERT_EQ(bench.run.kind(), StopKind::Trap);
    EXPECT_NE(bench.cpu->trap_report().find("instruction 0x0000 (16-bit)"), std::string::npos)
        << bench.cpu->trap_report();
    EXPECT_NE(bench.cpu->trap_report().find("pc 0x00000002"), std::string::npos);
}

TEST(CpuUnhandled, InterruptWithoutHandlerIsReportedToo) {
    Bench bench;
    bench.irq->changes = {{sc_core::sc_time(1, sc_core::SC_US), 7, true}};
    Program p;
    p.li(t0, 1u << 7).i(csrrw(zero, csrn::mie, t0)).i(csrrsi(zero, csrn::mstatus, 8));
    p.i(wfi());
    p.exit();
    testing::internal::CaptureStderr();
    bench.run_program(p);
    testing::internal::GetCapturedStderr();
    ASSERT_EQ(bench.run.kind(), StopKind::Trap);
    EXPECT_NE(bench.cpu->trap_report().find("machine timer interrupt"), std::string::npos);
}

TEST(CpuUnhandled, MetricsAreReported) {
    Bench bench;
    Program p;
    p.i(ecall());
    testing::internal::CaptureStderr();
    bench.run_program(p);
    testing::internal::GetCapturedStderr();
    const auto m = bench.cpu->metrics();
    for (const char* key : {"instructions", "cycles", "cpi", "busy_cpi", "wfi_cycles", "wfi_time_s", "traps",
                            "interrupts", "bus_transactions", "stall_cycles", "dmi_grants"}) {
        EXPECT_TRUE(m.contains(key)) << key;
    }
    EXPECT_EQ(m["instructions"], 0);  // the ecall did not retire
}
