// Machine timer: mtime from SystemC time, MTIP at the compare instant, MSIP, mtime writes.
#include <gtest/gtest.h>

#include "clint/clint.h"
#include "bus_probe.h"

using namespace rvp;
using sc_core::sc_time;
using sc_core::SC_NS;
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
    EXPECT_EQ(probe.access(tlm::TLM_READ_COMMAND, Clint::MTIME_LO, &byte, 1), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    probe.read32(0x100);
    EXPECT_EQ(probe.last, tlm::TLM_ADDRESS_ERROR_RESPONSE);
}
