// The controller: exact latencies derived by hand from the datasheet values, and a command-legality
// checker run over seeded random traffic for every address mapping and both page policies.
//
// Default timing in clocks at tCK = 3.75 ns (docs/datasheets.md 2): tRCD = tRP = 4, tRAS = 12, tRC = 16,
// tWR = 4, tWTR = 2, tRTP = 2, tRRD = 3, tFAW = 14, tCCD = 2, tRFC = 28, tREFI = 2080, CL = 4, AL = 0,
// so RL = 4, WL = 3; BL = 8 -> 4 clocks of data, 64 bytes per burst. Mapping row|bank|column: bank
// 1 starts at 0x2000, row 1 of bank 0 at 0x8000.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <random>

#include <sys/resource.h>

#include "core/input_error.h"
#include "models/ddr2/ddr2_controller.h"
#include "tests/ddr2/ddr2_command_checker.h"
#include "tests/ddr2/ddr2_test_config.h"

using namespace rvp;
using namespace rvp::ddr2;

namespace {

constexpr std::uint64_t kBank1 = 0x2000, kRow1 = 0x8000;

void expect_parts_sum(const AccessResult& r) {
    EXPECT_EQ(r.front_end_cycles + r.queue_cycles + r.refresh_cycles + r.bank_cycles + r.transfer_cycles, r.latency());
}

std::vector<Command> of_kind(const std::vector<Command>& log, CommandKind kind) {
    std::vector<Command> out;
    for (const Command& c : log)
        if (c.kind == kind) out.push_back(c);
    return out;
}

}  // namespace

TEST(Ddr2Controller, IsolatedReadOnPrechargedBank) {
    // ACT at 100, RD at 100 + tRCD = 104, data 104 + RL = 108 .. 108 + BL/2 = 112: 4 + 4 + 4 = 12.
    Controller c(test::controller_config());
    std::vector<Command> log;
    c.set_command_log(&log);
    const AccessResult r = c.access(100, 0, false, 64);
    EXPECT_EQ(r.completion, 112);
    EXPECT_EQ(r.latency(), 12);
    EXPECT_EQ(r.outcome, RowOutcome::Miss);
    EXPECT_EQ(r.bank_cycles, 4);      // tRCD
    EXPECT_EQ(r.transfer_cycles, 8);  // RL + BL/2
    expect_parts_sum(r);
    ASSERT_EQ(log.size(), 2u);
    EXPECT_EQ(log[0].kind, CommandKind::ACT);
    EXPECT_EQ(log[0].cycle, 100);
    EXPECT_EQ(log[1].kind, CommandKind::RD);
    EXPECT_EQ(log[1].cycle, 104);
}

TEST(Ddr2Controller, FrontEndLatencyComesBeforeTheFirstCommand) {
    // front_end_latency 2: the read arriving at 100 reaches the command logic at 102: ACT 102, RD 106,
    // done 114: latency 14 = front end 2 + tRCD 4 (bank) + RL + BL/2 8 (transfer). A refresh is not
    // behind the front end: due 2080, it issues then even for an access arriving at 2079 (ready 2081).
    Controller c(test::controller_config({{"front_end_latency", "2"}}));
    std::vector<Command> log;
    c.set_command_log(&log);
    const AccessResult r = c.access(100, 0, false, 64);
    EXPECT_EQ(r.first_command, 102);
    EXPECT_EQ(r.latency(), 14);
    EXPECT_EQ(r.front_end_cycles, 2);
    EXPECT_EQ(r.bank_cycles, 4);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
    // Row 0 open: PREA 2080, REF 2084, ACT 2112, RD 2116, done 2124: 45 clocks = front end 2 +
    // refresh 35 (from ready 2081 to the ACT at 2112: 31, the re-ACT's tRCD: 4) + transfer 8.
    const AccessResult after = c.access(2079, 64, false, 64);
    EXPECT_EQ(of_kind(log, CommandKind::PREA).at(0).cycle, 2080);
    EXPECT_EQ(after.latency(), 45);
    EXPECT_EQ(after.front_end_cycles, 2);
    EXPECT_EQ(after.refresh_cycles, 35);
    expect_parts_sum(after);
}

TEST(Ddr2Controller, IsolatedWriteUsesWriteLatency) {
    // ACT 100, WR 104, data from 104 + WL = 107 for BL/2: done at 111 -> tRCD + WL + BL/2 = 4 + 3 + 4 = 11.
    Controller c(test::controller_config());
    const AccessResult r = c.access(100, 0, true, 64);
    EXPECT_EQ(r.latency(), 11);
    EXPECT_EQ(r.bank_cycles, 4);
    EXPECT_EQ(r.transfer_cycles, 7);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, RowHitIsCasLatencyPlusBurst) {
    // Row 0 of bank 0 is open after the first read; the second read: RD at 200, done 200 + RL + BL/2 = 208.
    Controller c(test::controller_config());
    c.access(100, 0, false, 64);
    const AccessResult r = c.access(200, 64, false, 64);
    EXPECT_EQ(r.outcome, RowOutcome::Hit);
    EXPECT_EQ(r.latency(), 8);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, RowMissInAnotherBankIsActPlusRead) {
    // Bank 1 is precharged while bank 0 holds row 0: ACT 200, RD 204, done 212 (tRCD + RL + BL/2 = 12).
    Controller c(test::controller_config());
    c.access(100, 0, false, 64);
    const AccessResult r = c.access(200, kBank1, false, 64);
    EXPECT_EQ(r.outcome, RowOutcome::Miss);
    EXPECT_EQ(r.latency(), 12);
    EXPECT_EQ(r.bank_cycles, 4);
}

TEST(Ddr2Controller, RowConflictAddsPrechargeAndActivate) {
    // Bank 0 has row 0 open (ACT 100, so tRAS ends at 112 and the read's PRE limit at
    // 104 + AL + BL/2 - 2 + max(tRTP, 2) = 108; both long past at 200). Row 1: PRE 200, ACT 200 + tRP
    // = 204, RD 204 + tRCD = 208, done 208 + RL + BL/2 = 216: tRP + tRCD + RL + BL/2 = 4 + 4 + 4 + 4 = 16.
    Controller c(test::controller_config());
    std::vector<Command> log;
    c.set_command_log(&log);
    c.access(100, 0, false, 64);
    const AccessResult r = c.access(200, kRow1, false, 64);
    EXPECT_EQ(r.outcome, RowOutcome::Conflict);
    EXPECT_EQ(r.latency(), 16);
    EXPECT_EQ(r.bank_cycles, 8);  // tRP + tRCD
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
    const auto pre = of_kind(log, CommandKind::PRE), act = of_kind(log, CommandKind::ACT);
    ASSERT_EQ(pre.size(), 1u);
    EXPECT_EQ(pre[0].cycle, 200);
    EXPECT_EQ(act.back().cycle, 204);
}

TEST(Ddr2Controller, RowConflictRightAfterActivateWaitsForRas) {
    // Row 0 opened at 100; a conflict arriving at 101 cannot precharge before ACT + tRAS = 112;
    // ACT 112 + tRP = 116 (= 100 + tRC too), RD 120, done 128: latency 27, all of it bank but RL + BL/2.
    Controller c(test::controller_config());
    c.access(100, 0, false, 64);
    const AccessResult r = c.access(101, kRow1, false, 64);
    EXPECT_EQ(r.completion, 128);
    EXPECT_EQ(r.latency(), 27);
    EXPECT_EQ(r.bank_cycles, 19);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, TwoBanksOverlapThroughRrd) {
    // Both arrive at 100. Bank 0: ACT 100, RD 104, data 108..112. Bank 1: ACT 100 + tRRD = 103,
    // tRCD allows RD at 107 but the data bus is busy until 112, so RD at 112 - RL = 108, data 112..116.
    // Done at 116: 16 cycles for both instead of 12 + 12 one after the other.
    Controller c(test::controller_config());
    std::vector<Command> log;
    c.set_command_log(&log);
    const AccessResult a = c.access(100, 0, false, 64);
    const AccessResult b = c.access(100, kBank1, false, 64);
    EXPECT_EQ(a.completion, 112);
    EXPECT_EQ(b.completion, 116);
    const auto act = of_kind(log, CommandKind::ACT), rd = of_kind(log, CommandKind::RD);
    ASSERT_EQ(act.size(), 2u);
    EXPECT_EQ(act[1].cycle, 103);
    EXPECT_EQ(rd[1].cycle, 108);
    EXPECT_EQ(b.queue_cycles, 8);  // the data bus held by the first read
    expect_parts_sum(b);
}

TEST(Ddr2Controller, ReadAfterWriteWaitsForWtr) {
    // Write: ACT 100, WR 104, data 107..111. A read of the same row arriving at 105: the internal READ
    // may start tWTR after the write data, 111 + 2 = 113 (AL = 0); data 117..121. Latency 16.
    Controller c(test::controller_config());
    c.access(100, 0, true, 64);
    const AccessResult r = c.access(105, 64, false, 64);
    EXPECT_EQ(r.outcome, RowOutcome::Hit);
    EXPECT_EQ(r.completion, 121);
    EXPECT_EQ(r.queue_cycles, 8);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, WriteAfterReadLeavesOneIdleDataClock) {
    // Read: ACT 100, RD 104, data 108..112. Write arriving at 105: WR >= RD + BL/2 + 2 = 110, data
    // 110 + WL = 113 .. 117 (one idle clock after the read's data). Done 117.
    Controller c(test::controller_config());
    c.access(100, 0, false, 64);
    const AccessResult w = c.access(105, 64, true, 64);
    EXPECT_EQ(w.completion, 117);
    expect_parts_sum(w);
}

TEST(Ddr2Controller, RequestDuringRefreshWaitsForRfc) {
    // Refresh 1 is due at tREFI = 2080 with all banks precharged: REF at 2080, busy until 2080 + tRFC =
    // 2108. A read arriving at 2090: ACT 2108, RD 2112, done 2120. Latency 30 = 18 (refresh) + 4 (tRCD)
    // + 8 (RL + BL/2).
    Controller c(test::controller_config());
    std::vector<Command> log;
    c.set_command_log(&log);
    const AccessResult r = c.access(2090, 0, false, 64);
    EXPECT_EQ(r.completion, 2120);
    EXPECT_EQ(r.refresh_cycles, 18);
    EXPECT_EQ(r.bank_cycles, 4);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
    const auto ref = of_kind(log, CommandKind::REF);
    ASSERT_EQ(ref.size(), 1u);
    EXPECT_EQ(ref[0].cycle, 2080);
    EXPECT_TRUE(of_kind(log, CommandKind::PREA).empty());  // nothing was open
}

TEST(Ddr2Controller, RefreshClosesOpenRowsFirst) {
    // Row 0 open (ACT 100). Refresh due 2080: PREA 2080, REF 2080 + tRP = 2084, busy until 2112.
    // The read of row 0 arriving at 2085 is no longer a hit: ACT 2112, RD 2116, done 2124 (latency 39).
    Controller c(test::controller_config());
    std::vector<Command> log;
    c.set_command_log(&log);
    c.access(100, 0, false, 64);
    const AccessResult r = c.access(2085, 64, false, 64);
    EXPECT_EQ(of_kind(log, CommandKind::PREA).at(0).cycle, 2080);
    EXPECT_EQ(of_kind(log, CommandKind::REF).at(0).cycle, 2084);
    EXPECT_EQ(r.outcome, RowOutcome::Miss);
    EXPECT_EQ(r.latency(), 39);
    // Without the refresh it would have been a hit (8 clocks): REF to ACT from the arrival,
    // 2112 - 2085 = 27, and the re-ACT of the row the refresh closed, tRCD = 4, are refresh.
    EXPECT_EQ(r.refresh_cycles, 31);
    EXPECT_EQ(r.bank_cycles, 0);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, RefreshDuringALongReadChargesOnlyWhatItAdds) {
    // 64 KiB = 1024 bursts from 0 (row|bank|column: 8 rows of 8 KiB over banks 0..3, row 0 then
    // row 1) arriving at 2000. Without refresh: ACT 2000, RD 2004 + 4k, the next banks' ACTs and the
    // conflict PREs issue while data flows, so the data bus never pauses: tRCD + 1024 x BL/2 + RL =
    // 4 + 4096 + 4 = 4104. Refreshes due at 2080 and 4160 fall inside; each one: PREA at the last
    // RD + 4 (read to precharge, where the next RD would have gone anyway: transfer), REF tRP = 4
    // later, ACT of the same row tRFC = 28 after that, RD tRCD = 4 later: 4 + 28 + 4 = 36 more than
    // a row hit. Latency 4104 + 2 x 36 = 4176 = refresh 72 + bank 4 (the first ACT) + transfer 4100.
    Controller c(test::controller_config());
    const AccessResult r = c.access(2000, 0, false, 64 * 1024);
    EXPECT_EQ(r.latency(), 4176);
    EXPECT_EQ(r.refresh_cycles, 72);
    EXPECT_EQ(r.bank_cycles, 4);
    EXPECT_EQ(r.transfer_cycles, 4100);
    EXPECT_EQ(r.queue_cycles, 0);
    expect_parts_sum(r);
    // The refresh part is what the refreshes cost: the same read with no refresh due in it.
    Controller no_refresh(test::controller_config({{"tREFI", "70us"}}));
    EXPECT_EQ(no_refresh.access(2000, 0, false, 64 * 1024).latency(), r.latency() - r.refresh_cycles);
    EXPECT_EQ(c.stats().refreshes, 2u);
}

namespace {
// A read at 0 opens row 0 of bank 0; the next read of that row arrives 5 clocks after refresh K is
// due. Refresh 1 closes the row (PREA 2080, REF 2084), refreshes 2 .. K are REFs at their due cycle
// K x 2080, so the read's ACT waits for the last one's tRFC: ACT K x 2080 + 28, RD + 4, done + 8:
// latency 35 = refresh 23 (to the end of tRFC) + 4 (re-ACT of the row refresh 1 closed) + transfer 8.
AccessResult read_after_idle_gap(Controller& c, std::int64_t refreshes) {
    c.access(0, 0, false, 64);
    return c.access(refreshes * 2080 + 5, 64, false, 64);
}
}  // namespace

TEST(Ddr2Controller, LongIdleGapIsJumpedOver) {
    Controller small(test::controller_config());
    std::vector<Command> log;
    small.set_command_log(&log);
    const AccessResult near = read_after_idle_gap(small, 10);
    EXPECT_EQ(near.latency(), 35);
    EXPECT_EQ(near.refresh_cycles, 27);
    EXPECT_EQ(near.transfer_cycles, 8);
    expect_parts_sum(near);
    EXPECT_EQ(small.stats().refreshes, 10u);
    // The log keeps every REF, each at its due cycle.
    const auto ref = of_kind(log, CommandKind::REF);
    ASSERT_EQ(ref.size(), 10u);
    EXPECT_EQ(ref[0].cycle, 2084);
    for (std::size_t k = 1; k < ref.size(); ++k) EXPECT_EQ(ref[k].cycle, static_cast<std::int64_t>(k + 1) * 2080);

    // 10^11 clocks (about 6 minutes at 3.75 ns): 48,076,923 refreshes one by one took ~15 s.
    const std::int64_t many = 48'076'923;
    Controller big(test::controller_config());
    const auto start = std::chrono::steady_clock::now();
    const AccessResult far = read_after_idle_gap(big, many);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(wall, 1.0);
    EXPECT_EQ(far.completion - far.arrival, near.completion - near.arrival);
    EXPECT_EQ(far.refresh_cycles, near.refresh_cycles);
    EXPECT_EQ(far.bank_cycles, near.bank_cycles);
    EXPECT_EQ(far.transfer_cycles, near.transfer_cycles);
    EXPECT_EQ(far.outcome, near.outcome);
    EXPECT_EQ(big.stats().refreshes, static_cast<std::uint64_t>(many));
    EXPECT_EQ(big.next_refresh_due(), (many + 1) * 2080);
    // refresh_until over a gap too, and traffic after it is still legal.
    big.refresh_until(big.next_refresh_due() + 1000 * 2080);
    EXPECT_EQ(big.stats().refreshes, static_cast<std::uint64_t>(many + 1001));
}

TEST(Ddr2Controller, ClosedPageTurnsHitsAndConflictsIntoMisses) {
    // Closed page: after the first read, PRE at max(RD + 4, ACT + tRAS) = 112. The next read of the same
    // row (at 200) is a miss: 12 cycles instead of the open-page hit's 8; a read of another row of
    // the bank is a miss too: 12 instead of the open-page conflict's 16.
    Controller open(test::controller_config());
    Controller closed(test::controller_config({{"page_policy", "closed"}}));
    std::vector<Command> log;
    closed.set_command_log(&log);
    open.access(100, 0, false, 64);
    closed.access(100, 0, false, 64);
    EXPECT_EQ(of_kind(log, CommandKind::PRE).at(0).cycle, 112);
    EXPECT_EQ(open.access(200, 64, false, 64).latency(), 8);
    EXPECT_EQ(closed.access(200, 64, false, 64).latency(), 12);
    EXPECT_EQ(open.access(300, kRow1, false, 64).latency(), 16);
    EXPECT_EQ(closed.access(300, kRow1, false, 64).latency(), 12);
}

TEST(Ddr2Controller, LongAccessStreamsBurstsBackToBack) {
    // 256 bytes = 4 bursts in one row: ACT 100, RD 104, 108, 112, 116 (every BL/2 = 4 >= tCCD), done
    // 116 + 8 = 124: tRCD + RL + 4 x BL/2 = 24.
    Controller c(test::controller_config());
    const AccessResult r = c.access(100, 0, false, 256);
    EXPECT_EQ(r.bursts, 4u);
    EXPECT_EQ(r.latency(), 24);
    EXPECT_EQ(r.transfer_cycles, 20);
    expect_parts_sum(r);
}

TEST(Ddr2Controller, AddressMappingsPlaceBlocksInTheDocumentedBanks) {
    EXPECT_EQ(decode(0x2000, AddressMapping::RowBankColumn).bank, 1);
    EXPECT_EQ(decode(0x8000, AddressMapping::RowBankColumn).row, 1);
    EXPECT_EQ(decode(0x1FF8, AddressMapping::RowBankColumn).column, 1023);
    EXPECT_EQ(decode(64u << 20, AddressMapping::BankRowColumn).bank, 1);
    EXPECT_EQ(decode(0x2000, AddressMapping::BankRowColumn).row, 1);
    EXPECT_EQ(decode(64, AddressMapping::RowColumnBank).bank, 1);
    EXPECT_EQ(decode(256, AddressMapping::RowColumnBank).bank, 0);
    EXPECT_EQ(decode(256, AddressMapping::RowColumnBank).column, 8);
    EXPECT_EQ(decode(0x8000, AddressMapping::RowColumnBank).row, 1);
}

TEST(Ddr2Controller, AddressFieldsFollowTheGeometry) {
    // 8 banks x 16384 rows x 2048 columns: row|bank|column = row[30:17] bank[16:14] column[13:3].
    const Geometry g{8, 16384, 2048};
    EXPECT_EQ(g.capacity(), std::uint64_t{2} << 30);
    EXPECT_EQ(decode(0x2000 * 2, AddressMapping::RowBankColumn, g).bank, 1);
    EXPECT_EQ(decode(0x3FF8, AddressMapping::RowBankColumn, g).column, 2047);
    EXPECT_EQ(decode(7u << 14, AddressMapping::RowBankColumn, g).bank, 7);
    EXPECT_EQ(decode(std::uint64_t{1} << 17, AddressMapping::RowBankColumn, g).row, 1);
    EXPECT_EQ(decode(std::uint64_t{16383} << 17, AddressMapping::RowBankColumn, g).row, 16383);
    // bank|row|column: bank in bits 30:28.
    EXPECT_EQ(decode(std::uint64_t{5} << 28, AddressMapping::BankRowColumn, g).bank, 5);
    EXPECT_EQ(decode(std::uint64_t{1} << 14, AddressMapping::BankRowColumn, g).row, 1);
    // row|column|bank: 64-byte blocks over 8 banks (bits 8:6), then column[10:3] in bits 16:9.
    EXPECT_EQ(decode(7 * 64, AddressMapping::RowColumnBank, g).bank, 7);
    EXPECT_EQ(decode(8 * 64, AddressMapping::RowColumnBank, g).bank, 0);
    EXPECT_EQ(decode(8 * 64, AddressMapping::RowColumnBank, g).column, 8);
    EXPECT_EQ(decode(std::uint64_t{1} << 17, AddressMapping::RowColumnBank, g).row, 1);
}

TEST(Ddr2Controller, FawBindsOnlyOnEightBankParts) {
    // tFAW 80 ns = 22 clocks, longer than tRC = 16. Reads to banks 0..3 at 0: ACTs 0, 3, 6, 9.
    // Their RDs go at 4, 8, 12, 16 (data bus). 4 banks: a fifth ACT reopens bank 0 (row 1): PRE at
    // max(ACT + tRAS, RD + 4) = 12, taken by bank 2's RD, so 13; ACT 13 + tRP = 17, not 22: tFAW does
    // not apply (JESD79-2 specifies it for 8-bank devices).
    // 8 banks: the fifth ACT, to bank 4, would go at 12 (tRRD) but waits for 0 + tFAW = 22.
    Controller four(test::controller_config({{"tFAW", "80ns"}}));
    Controller eight(test::controller_config({{"tFAW", "80ns"}, {"banks", "8"}}));
    std::vector<Command> log4, log8;
    four.set_command_log(&log4);
    eight.set_command_log(&log8);
    for (std::uint64_t b = 0; b < 4; ++b) {
        four.access(0, b * kBank1, false, 64);
        eight.access(0, b * kBank1, false, 64);
    }
    four.access(0, kRow1, false, 64);
    eight.access(0, 4 * kBank1, false, 64);
    EXPECT_EQ(of_kind(log4, CommandKind::ACT).at(4).cycle, 17);
    EXPECT_EQ(of_kind(log8, CommandKind::ACT).at(4).cycle, 22);
}

TEST(Ddr2Controller, OpenBankLimitPrechargesTheLeastRecentlyUsedBank) {
    // open_banks = 2. Bank 0 at 100 (ACT 100), bank 1 at 200 (ACT 200), bank 0 again at 300 (hit,
    // so bank 1 is now the least recently used). Bank 2 at 400: PRE bank 1 at 400, ACT bank 2 one
    // clock later (the PRE goes first), RD 405, done 413: latency 13 = bank 1 + tRCD 4, transfer 8.
    Controller c(test::controller_config({{"open_banks", "2"}}));
    std::vector<Command> log;
    c.set_command_log(&log);
    c.access(100, 0, false, 64);
    c.access(200, kBank1, false, 64);
    EXPECT_EQ(c.access(300, 64, false, 64).outcome, RowOutcome::Hit);
    const AccessResult r = c.access(400, 2 * kBank1, false, 64);
    EXPECT_EQ(r.latency(), 13);
    EXPECT_EQ(r.bank_cycles, 5);
    EXPECT_EQ(r.transfer_cycles, 8);
    expect_parts_sum(r);
    const auto pre = of_kind(log, CommandKind::PRE);
    ASSERT_EQ(pre.size(), 1u);
    EXPECT_EQ(pre[0].bank, 1);
    EXPECT_EQ(pre[0].cycle, 400);
    // Bank 0 stayed open: a hit.
    EXPECT_EQ(c.access(500, 128, false, 64).outcome, RowOutcome::Hit);
    // All banks (the default) keep bank 1 open.
    Controller all(test::controller_config());
    all.access(100, 0, false, 64);
    all.access(200, kBank1, false, 64);
    all.access(400, 2 * kBank1, false, 64);
    EXPECT_EQ(all.access(500, kBank1 + 64, false, 64).outcome, RowOutcome::Hit);
}

TEST(Ddr2Controller, OpenBanksAboveBanksNamesBothKeys) {
    try {
        test::controller_config({{"open_banks", "5"}});
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("ddr2.open_banks = 5 (from --set ddr2.open_banks=5)"), std::string::npos) << m;
        EXPECT_NE(m.find("ddr2.banks = 4 (from default)"), std::string::npos) << m;
    }
    EXPECT_NO_THROW(test::controller_config({{"open_banks", "5"}, {"banks", "8"}}));
}

TEST(Ddr2Controller, RejectsEmptyAndOutOfRangeAccesses) {
    Controller c(test::controller_config());
    EXPECT_THROW(c.access(0, 0, false, 0), std::invalid_argument);
    EXPECT_THROW(c.access(0, Geometry{}.capacity() - 4, false, 8), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Command legality: an independent replay of the command log against every constraint row.

namespace {

struct TrafficResult {
    std::vector<Command> log;
    std::int64_t end = 0;
    std::uint64_t accesses = 0;
};

// Seeded mix: sequential streams and random addresses, reads and writes of 1 byte to 1 KiB, arrivals
// in back-to-back bursts (backlog) and idle gaps (refresh while idle).
TrafficResult random_traffic(Controller& c, std::uint64_t seed, int count) {
    std::mt19937_64 rng(seed);
    TrafficResult out;
    c.set_command_log(&out.log);
    std::int64_t cycle = 0;
    std::uint64_t stream = 0;
    const std::uint64_t sizes[] = {1, 4, 8, 32, 64, 100, 128, 256, 1024};
    for (int i = 0; i < count; ++i) {
        const unsigned gap_kind = rng() % 10;
        cycle += gap_kind < 6   ? static_cast<std::int64_t>(rng() % 4)
                 : gap_kind < 9 ? static_cast<std::int64_t>(4 + rng() % 40)
                                : static_cast<std::int64_t>(100 + rng() % 3000);
        const std::uint64_t size = sizes[rng() % 9];
        const std::uint64_t capacity = c.geometry().capacity();
        std::uint64_t address = rng() % 2 ? stream : (rng() % capacity) & ~std::uint64_t{7};
        if (address + size > capacity) address = 0;
        stream = address + size;
        const bool write = rng() % 2;
        const AccessResult r = c.access(cycle, address, write, size);
        EXPECT_EQ(r.front_end_cycles + r.queue_cycles + r.refresh_cycles + r.bank_cycles + r.transfer_cycles,
                  r.latency());
        EXPECT_GE(r.first_command, cycle);
        EXPECT_GE(r.latency(), (write ? c.timing().WL : c.timing().RL) + c.timing().burst_clocks());
        out.end = std::max(out.end, r.completion);
        ++out.accesses;
    }
    c.refresh_until(out.end);
    return out;
}

void check_random_traffic(const test::Overrides& overrides, std::uint64_t seed) {
    for (const char* mapping : {"row_bank_column", "bank_row_column", "row_column_bank"})
        for (const char* policy : {"open", "closed"}) {
            test::Overrides o = overrides;
            o.push_back({"address_mapping", mapping});
            o.push_back({"page_policy", policy});
            Controller c(test::controller_config(o));
            const TrafficResult traffic = random_traffic(c, seed, 4000);
            test::Checker checker(c.timing(), c.geometry().banks);
            checker.check(traffic.log, traffic.end);
            EXPECT_TRUE(checker.errors.empty()) << mapping << " / " << policy << ":" << checker.report();
            // The traffic really exercised the state machines (closed page never leaves a row open to
            // conflict with; with row_column_bank and BL 8 it has no hits either, each burst is a new bank).
            const std::string where = std::string(mapping) + " / " + policy;
            EXPECT_GT(c.stats().misses, 100u) << where;
            if (std::string(policy) == "open") {
                EXPECT_GT(c.stats().hits, 100u) << where;
                EXPECT_GT(c.stats().conflicts, 100u) << where;
            } else {
                EXPECT_EQ(c.stats().conflicts, 0u) << where;
            }
            EXPECT_GT(c.stats().refreshes, 20u) << where;
        }
}

}  // namespace

TEST(Ddr2ControllerLegality, RandomTrafficDefaultTiming) { check_random_traffic({}, 1); }

TEST(Ddr2ControllerLegality, RandomTrafficBurst4AdditiveLatency2) {
    check_random_traffic({{"burst_length", "4"}, {"AL", "2"}}, 2);
}

TEST(Ddr2ControllerLegality, RandomTrafficFawBindsAndSlowRefresh) {
    // tFAW longer than 4 x tRRD so the four-activate window limits ACTs; a short tREFI refreshes often.
    check_random_traffic({{"tFAW", "80ns"}, {"tREFI", "3.9us"}, {"CL", "5"}, {"tWTR", "10ns"}}, 3);
}

TEST(Ddr2ControllerLegality, RandomTrafficEightBanksFawBinds) {
    // A 1 Gb x16 part: 8 banks, tFAW 50 ns (2 KB page) > 4 x tRRD at tCK 2.5 ns (DDR2-800, CL 5).
    check_random_traffic({{"banks", "8"}, {"tCK", "2.5ns"}, {"CL", "5"}, {"tRFC", "127.5ns"}}, 4);
}

TEST(Ddr2ControllerLegality, RandomTrafficFrontEndLatency) { check_random_traffic({{"front_end_latency", "6"}}, 6); }

TEST(Ddr2ControllerLegality, RandomTrafficOpenBankLimit) {
    check_random_traffic({{"banks", "8"}, {"open_banks", "3"}, {"rows", "16384"}, {"columns", "2048"}}, 5);
}

TEST(Ddr2ControllerLegality, CheckerCatchesAViolation) {
    // The checker itself: an ACT tRCD - 1 before its READ must be reported.
    const Timing t = Timing::defaults();
    test::Checker checker(t);
    checker.check({{100, CommandKind::ACT, 0, 5, -1}, {100 + t.tRCD - 1, CommandKind::RD, 0, 5, 0}}, 200);
    ASSERT_EQ(checker.errors.size(), 1u);
    EXPECT_NE(checker.errors[0].find("tRCD"), std::string::npos);
}

namespace {
// Saturated traffic: 64-byte accesses at random addresses arriving 0..2 clocks apart (each needs at
// least BL/2 = 4 clocks of data bus), so the controller's backlog runs far ahead of the arrivals.
// Bank 3 (row|bank|column: bits 14:13) is touched rarely: its row stays open and idle while the
// other banks' work runs ahead, so its next conflict PRE lands far behind the newest command.
TrafficResult saturated_traffic(Controller& c, std::uint64_t seed, int count) {
    std::mt19937_64 rng(seed);
    TrafficResult out;
    c.set_command_log(&out.log);
    std::int64_t cycle = 0;
    for (int i = 0; i < count; ++i) {
        cycle += static_cast<std::int64_t>(rng() % 3);
        std::uint64_t address = (rng() % (Geometry{}.capacity() - 1024)) & ~std::uint64_t{7};
        if (rng() % 500 != 0 && (address >> 13 & 3) == 3) address ^= std::uint64_t{1} << 13;
        const AccessResult r = c.access(cycle, address, rng() % 2, 64);
        EXPECT_EQ(r.front_end_cycles + r.queue_cycles + r.refresh_cycles + r.bank_cycles + r.transfer_cycles,
                  r.latency());
        EXPECT_GE(r.first_command, cycle);
        out.end = std::max(out.end, r.completion);
        ++out.accesses;
    }
    c.refresh_until(out.end);
    return out;
}
}  // namespace

TEST(Ddr2ControllerLegality, LongRefreshIntervalUnderSaturatedTraffic) {
    // tREFI 70 us at tCK 1.875 ns is 37333 clocks: the commands of one refresh interval span more
    // clocks than a fixed 16384-clock command-bus history holds (here a PRE lands ~28000 clocks behind
    // the newest command), and it must still see the command already on its clock.
    Controller c(test::controller_config({{"tCK", "1.875ns"}, {"CL", "7"}, {"tREFI", "70us"}}));
    const TrafficResult traffic = saturated_traffic(c, 5, 200000);
    std::int64_t newest = 0, behind = 0;
    for (const Command& command : traffic.log) {
        newest = std::max(newest, command.cycle);
        behind = std::max(behind, newest - command.cycle);
    }
    EXPECT_GT(behind, 16384);  // the case the fixed ring got wrong
    test::Checker checker(c.timing());
    checker.check(traffic.log, traffic.end);
    EXPECT_TRUE(checker.errors.empty()) << checker.report();
    EXPECT_GT(c.stats().refreshes, 50u);
}

// A pause of 10^9 clocks with a row left open (found by fuzz_ddr2_trace): the refreshes of the gap
// are skipped in one step and the command ring stays small. Before, it grew to span the gap (8 GiB,
// 10 s). The bound: 256 MiB of resident growth, far below the 8 GiB and far above the ring's size.
TEST(Ddr2Controller, ALongIdleGapWithAnOpenRowNeedsNoMemoryForTheGap) {
    Controller c(test::controller_config());
    const auto resident_kib = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return usage.ru_maxrss;
    };
    const long before = resident_kib();
    c.access(0, 0, false, 64);
    const std::int64_t gap = 1000000000;
    const AccessResult r = c.access(gap, 0x40, false, 64);
    EXPECT_LT(resident_kib() - before, 256 * 1024);
    EXPECT_GE(r.first_command, gap);
    EXPECT_EQ(c.stats().refreshes, static_cast<std::uint64_t>(gap / test::controller_config().timing.tREFI));
}
