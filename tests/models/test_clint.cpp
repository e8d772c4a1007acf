// Machine timer: mtime from SystemC time, MTIP at the compare instant, MSIP, mtime writes.
#include <gtest/gtest.h>

#include <set>

#include "models/clint/clint.h"
#include "tests/models/bus_probe.h"
#include "tests/models/register_view.h"

using namespace rvp;
using sc_core::SC_NS;
using sc_core::sc_time;
using sc_core::SC_US;

namespace {
config::Registry registry() {
    config::Registry r;
    r.add(Clint::config_spec());
    return r;
}
}  // namespace

TEST(Clint, MtimeCountsAtTheConfiguredFrequencyAndRaisesMtipAtTheCompareInstant) {
    const config::Registry reg = registry();
    config::Settings settings(reg);  // default 10 MHz: one tick per 100 ns
    Clint clint("clint", settings.section("clint"));
    test::BusProbe probe;
    probe.socket.bind(clint.socket);
    std::vector<std::pair<sc_time, bool>> edges;
    clint.timer_irq = [&](bool level) { edges.emplace_back(sc_core::sc_time_stamp(), level); };

    EXPECT_EQ(probe.read32(Clint::MTIMECMP_LO), 0xFFFFFFFFu);  // reset: never
    sc_core::sc_start(sc_time(1, SC_US));
    EXPECT_EQ(probe.read32(Clint::MTIME_LO), 10u);
    EXPECT_EQ(probe.read32(Clint::MTIME_HI), 0u);

    probe.write32(Clint::MTIMECMP_HI, 0);
    probe.write32(Clint::MTIMECMP_LO, 25);  // tick 25 = 2.5 us
    sc_core::sc_start(sc_time(3, SC_US));
    ASSERT_EQ(edges.size(), 1u);
    EXPECT_EQ(edges[0].first, sc_time(2500, SC_NS));
    EXPECT_TRUE(edges[0].second);

    probe.write32(Clint::MTIMECMP_LO, 100);  // moving the compare ahead clears MTIP at once
    ASSERT_EQ(edges.size(), 2u);
    EXPECT_FALSE(edges[1].second);
    EXPECT_EQ(clint.metrics()["timer_interrupts"], 1);
}

TEST(Clint, MtimeWritesShiftTheCounterAndMsipDrivesTheSoftwareInterrupt) {
    const config::Registry reg = registry();
    config::Settings settings(reg);
    settings.set("clint", "frequency", "1MHz", {"test", 0, 0});
    Clint clint("clint", settings.section("clint"));
    test::BusProbe probe;
    probe.socket.bind(clint.socket);
    bool msip = false;
    clint.software_irq = [&](bool level) { msip = level; };
    sc_core::sc_start(sc_time(5, SC_US));
    probe.write32(Clint::MTIME_LO, 1000);
    sc_core::sc_start(sc_time(3, SC_US));
    EXPECT_EQ(probe.read32(Clint::MTIME_LO), 1003u);
    probe.write32(Clint::MSIP, 3);
    EXPECT_TRUE(msip);
    EXPECT_EQ(probe.read32(Clint::MSIP), 1u);  // only bit 0 exists
    probe.write32(Clint::MSIP, 0);
    EXPECT_FALSE(msip);
}

TEST(Clint, RejectsNarrowAndUnmappedAccesses) {
    const config::Registry reg = registry();
    config::Settings settings(reg);
    Clint clint("clint", settings.section("clint"));
    test::BusProbe probe;
    probe.socket.bind(clint.socket);
    std::uint8_t byte = 0;
    EXPECT_EQ(probe.access(tlm::TLM_READ_COMMAND, Clint::MTIME_LO, &byte, 1), tlm::TLM_BURST_ERROR_RESPONSE);
    probe.read32(0x100);
    EXPECT_EQ(probe.last, tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

TEST(Clint, ResetWithTheTimerArmedAndFiredLeavesItAsAfterPowerUp) {
    const config::Registry reg = registry();
    config::Settings settings(reg);
    Clint clint("clint_reset", settings.section("clint"));
    test::BusProbe probe("probe_reset");
    probe.socket.bind(clint.socket);
    bool mtip = false, msip = false;
    int rises = 0;
    clint.timer_irq = [&](bool level) {
        rises += level && !mtip;
        mtip = level;
    };
    clint.software_irq = [&](bool level) { msip = level; };
    const std::set<std::string> clock = {"MTIME_LO", "MTIME_HI"};
    const test::RegisterView power_up = test::register_view(clint, clock);

    probe.write32(Clint::MSIP, 1);
    const std::uint32_t now = probe.read32(Clint::MTIME_LO);
    probe.write32(Clint::MTIMECMP_HI, 0);
    probe.write32(Clint::MTIMECMP_LO, now + 5);
    sc_core::sc_start(sc_time(1, SC_US));  // fired
    ASSERT_TRUE(mtip);
    probe.write32(Clint::MTIMECMP_LO, probe.read32(Clint::MTIME_LO) + 20);  // armed for 2 us from now
    ASSERT_FALSE(mtip);
    ASSERT_TRUE(msip);

    clint.reset();
    EXPECT_EQ(test::register_view(clint, clock), power_up);
    EXPECT_EQ(clint.peek_register(Clint::MTIME_LO), 0u);  // mtime counts from 0 again
    EXPECT_EQ(clint.peek_register(Clint::MTIME_HI), 0u);
    EXPECT_FALSE(msip);
    sc_core::sc_start(sc_time(5, SC_US));  // the armed compare is gone
    EXPECT_FALSE(mtip);
    EXPECT_EQ(rises, 1);

    // Works as after power-up: mtime counts from the reset, a new compare fires on time.
    EXPECT_EQ(probe.read32(Clint::MTIME_LO), 50u);
    probe.write32(Clint::MTIMECMP_HI, 0);
    probe.write32(Clint::MTIMECMP_LO, 60);
    sc_core::sc_start(sc_time(899, SC_NS));  // ticks are on the 100 ns grid of SystemC time
    EXPECT_FALSE(mtip);
    sc_core::sc_start(sc_time(102, SC_NS));
    EXPECT_TRUE(mtip);
}

TEST(Clint, DebugReadsOfMtimeGiveTheRealValue) {
    const config::Registry reg = registry();
    config::Settings settings(reg);
    Clint clint("clint_debug", settings.section("clint"));
    test::BusProbe probe("probe_debug");
    probe.socket.bind(clint.socket);
    probe.write32(Clint::MTIME_HI, 0);
    probe.write32(Clint::MTIME_LO, 1000);
    sc_core::sc_start(sc_time(1, SC_US));
    std::uint32_t words[2] = {};
    tlm::tlm_generic_payload t;
    t.set_command(tlm::TLM_READ_COMMAND);
    t.set_address(Clint::MTIME_LO);
    t.set_data_ptr(reinterpret_cast<unsigned char*>(words));
    t.set_data_length(8);
    EXPECT_EQ(probe.socket->transport_dbg(t), 8u);  // mtime as one 64-bit read, as gdb does it
    EXPECT_EQ(words[0], 1010u);
    EXPECT_EQ(words[1], 0u);
}

// A debugger's read of mtime happens at the initiator's local time when the payload says so
// (models/common/debug_access_time.h): a CPU 1.5 us ahead of the kernel sees the count a bus read
// 1.5 us later gives. Without the extension: the kernel's time.
TEST(Clint, DebugReadsOfMtimeHappenAtTheInitiatorsLocalTime) {
    const config::Registry reg = registry();
    config::Settings settings(reg);  // 10 MHz
    Clint clint("clint", settings.section("clint"));
    test::BusProbe probe;
    probe.socket.bind(clint.socket);
    sc_core::sc_start(sc_time(2, SC_US));
    auto debug_read = [&](DebugAccessTime* at) {
        std::uint32_t value = 0;
        tlm::tlm_generic_payload t;
        t.set_command(tlm::TLM_READ_COMMAND);
        t.set_address(Clint::MTIME_LO);
        t.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
        t.set_data_length(4);
        t.set_streaming_width(4);
        if (at) t.set_extension(at);
        EXPECT_EQ(probe.socket->transport_dbg(t), 4u);
        if (at) t.clear_extension(at);
        return value;
    };
    EXPECT_EQ(debug_read(nullptr), 20u);
    DebugAccessTime ahead(sc_time(1500, SC_NS));
    EXPECT_EQ(debug_read(&ahead), 35u);
    EXPECT_EQ(debug_read(nullptr), 20u);  // the offset applied to that access only
    sc_core::sc_start(sc_time(1500, SC_NS));
    EXPECT_EQ(probe.read32(Clint::MTIME_LO), 35u);
}
