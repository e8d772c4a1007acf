// RAM target: storage, latency annotation, byte enables, bounds, DMI grant.
#include <gtest/gtest.h>

#include "memory/memory.h"
#include "bus_probe.h"

using namespace rvp;

TEST(Memory, StoresAnnotatesLatencyAndRejectsOutOfRange) {
    Memory mem("mem", 0x100, sc_core::sc_time(60, sc_core::SC_NS), sc_core::sc_time(50, sc_core::SC_NS));
    test::BusProbe probe;
    probe.socket.bind(mem.socket);
    probe.write32(0xFC, 0x11223344);
    EXPECT_EQ(probe.last, tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(probe.delay, sc_core::sc_time(50, sc_core::SC_NS));
    EXPECT_EQ(probe.read32(0xFC), 0x11223344u);
    EXPECT_EQ(probe.delay, sc_core::sc_time(60, sc_core::SC_NS));
    probe.read32(0xFE);  // crosses the end
    EXPECT_EQ(probe.last, tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(mem.metrics()["reads"], 1);
}

TEST(Memory, StartsZeroedAndHonoursByteEnables) {
    Memory mem("mem", 256u << 20, sc_core::SC_ZERO_TIME, sc_core::SC_ZERO_TIME);  // a DDR2-sized one
    EXPECT_EQ(mem.data()[(256u << 20) - 1], 0);
    test::BusProbe probe;
    probe.socket.bind(mem.socket);
    std::uint32_t value = 0xAABBCCDD;
    unsigned char enables[4] = {TLM_BYTE_ENABLED, TLM_BYTE_DISABLED, TLM_BYTE_ENABLED, TLM_BYTE_DISABLED};
    tlm::tlm_generic_payload trans;
    trans.set_command(tlm::TLM_WRITE_COMMAND);
    trans.set_address(0x40);
    trans.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
    trans.set_data_length(4);
    trans.set_byte_enable_ptr(enables);
    trans.set_byte_enable_length(4);
    sc_core::sc_time delay;
    probe.socket->b_transport(trans, delay);
    EXPECT_EQ(probe.read32(0x40), 0x00BB00DDu);
}

TEST(Memory, GrantsReadWriteDmiOverItsWholeSizeWithItsLatencies) {
    Memory mem("mem", 0x1000, sc_core::sc_time(60, sc_core::SC_NS), sc_core::sc_time(40, sc_core::SC_NS));
    test::BusProbe probe;
    probe.socket.bind(mem.socket);
    tlm::tlm_generic_payload trans;
    trans.set_address(0x10);
    tlm::tlm_dmi dmi;
    ASSERT_TRUE(probe.socket->get_direct_mem_ptr(trans, dmi));
    EXPECT_TRUE(dmi.is_read_write_allowed());
    EXPECT_EQ(dmi.get_end_address(), 0xFFFu);
    EXPECT_EQ(dmi.get_read_latency(), sc_core::sc_time(60, sc_core::SC_NS));
    EXPECT_EQ(dmi.get_write_latency(), sc_core::sc_time(40, sc_core::SC_NS));
}
