#include "models/ddr2/ddr2_controller.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/core.h>

#include "core/input_error.h"

namespace rvp::ddr2 {

namespace {
// Command-bus ring to start with: covers a refresh interval at the default keys, grows when needed.
constexpr std::size_t kInitialSlots = 1u << 14;
}  // namespace

const char* mapping_name(AddressMapping mapping) { return kAddressMappings.name(mapping); }

const char* policy_name(PagePolicy policy) { return kPagePolicies.name(policy); }

const char* command_name(CommandKind kind) {
    switch (kind) {
    case CommandKind::ACT: return "ACT";
    case CommandKind::RD: return "RD";
    case CommandKind::WR: return "WR";
    case CommandKind::PRE: return "PRE";
    case CommandKind::PREA: return "PREA";
    case CommandKind::REF: return "REF";
    }
    return "?";
}

const char* outcome_name(RowOutcome outcome) {
    switch (outcome) {
    case RowOutcome::Hit: return "hit";
    case RowOutcome::Miss: return "miss";
    case RowOutcome::Conflict: return "conflict";
    }
    return "?";
}

Location decode(std::uint64_t address, AddressMapping mapping, const Geometry& g) {
    const std::uint64_t beat = address / Geometry::beat_bytes;
    const int cb = g.column_bits(), bb = g.bank_bits(), rb = g.row_bits();
    auto field = [&](int shift, int bits) {
        return static_cast<int>((beat >> shift) & ((std::uint64_t{1} << bits) - 1));
    };
    Location l;
    switch (mapping) {
    case AddressMapping::RowBankColumn:
        l.column = field(0, cb);
        l.bank = field(cb, bb);
        l.row = field(cb + bb, rb);
        break;
    case AddressMapping::BankRowColumn:
        l.column = field(0, cb);
        l.row = field(cb, rb);
        l.bank = field(cb + rb, bb);
        break;
    case AddressMapping::RowColumnBank:
        // The 3 low column bits are one 64-byte block (8 beats); the banks rotate above them.
        l.column = field(0, 3) | (field(3 + bb, cb - 3) << 3);
        l.bank = field(3, bb);
        l.row = field(cb + bb, rb);
        break;
    }
    return l;
}

namespace {
constexpr auto kBankCounts = config::choices<int>({{"4", 4}, {"8", 8}});
constexpr auto kRowCounts =
    config::choices<int>({{"4096", 4096}, {"8192", 8192}, {"16384", 16384}, {"32768", 32768}, {"65536", 65536}});
constexpr auto kColumnCounts = config::choices<int>({{"512", 512}, {"1024", 1024}, {"2048", 2048}});
}  // namespace

std::vector<config::KeySpec> ControllerConfig::key_specs() {
    using config::Kind;
    return {
        {"banks", Kind::Choice, "4", "", "", kBankCounts.names(),
         "Banks per device: 4 (512 Mb DDR2 and smaller) or 8 (1 Gb and larger; tFAW applies only then)"},
        {"rows", Kind::Choice, "8192", "", "", kRowCounts.names(), "Rows per bank (row address bits: 12 .. 16)"},
        {"columns", Kind::Choice, "1024", "", "", kColumnCounts.names(),
         "Columns per row, one 64-bit beat each (x16 and x8 dies: 1024, x4: 2048)"},
        {"open_banks",
         Kind::Integer,
         "0",
         "0",
         "8",
         {},
         "Most banks the controller keeps open at once (0: all); opening one more precharges the least "
         "recently used open bank first"},
        {"front_end_latency",
         Kind::Integer,
         "0",
         "0",
         "1000",
         {},
         "Controller clocks from a request reaching the controller to its earliest command (the "
         "controller's front end; 0: a command may issue in the clock the request arrives)"},
        {"address_mapping", Kind::Choice, mapping_name(AddressMapping::RowBankColumn), "", "", kAddressMappings.names(),
         "Byte offset to DRAM address, fields from the top: row|bank|column (one row after the other, in "
         "turn over the banks), bank|row|column (each bank one contiguous part), row|column|bank (64-byte "
         "blocks rotate over the banks)"},
        {"page_policy", Kind::Choice, policy_name(PagePolicy::Open), "", "", kPagePolicies.names(),
         "open: a row stays open until another row of its bank is needed; closed: precharge after each access"}};
}

ControllerConfig ControllerConfig::from_section(const config::Section& section) {
    ControllerConfig c;
    c.timing = Timing::from_section(section);
    c.geometry.banks = section.choice(kBankCounts, "banks");
    c.geometry.rows = section.choice(kRowCounts, "rows");
    c.geometry.columns = section.choice(kColumnCounts, "columns");
    c.open_banks = static_cast<int>(section.integer("open_banks"));
    c.front_end_latency = static_cast<int>(section.integer("front_end_latency"));
    if (c.open_banks > c.geometry.banks)
        throw InputError(fmt::format(
            "ddr2.open_banks = {} (from {}) is more than ddr2.banks = {} (from {}): the "
            "controller cannot keep more banks open than the part has",
            c.open_banks, section.origin("open_banks").where(), c.geometry.banks, section.origin("banks").where()));
    c.mapping = section.choice(kAddressMappings, "address_mapping");
    c.policy = section.choice(kPagePolicies, "page_policy");
    return c;
}

Controller::Controller(const ControllerConfig& config)
    : config_(config),
      banks_(static_cast<std::size_t>(config.geometry.banks)),
      open_limit_(config.open_banks > 0 ? config.open_banks : config.geometry.banks),
      next_refresh_due_(config.timing.tREFI),
      slots_(kInitialSlots, -1),
      slot_mask_(kInitialSlots - 1) {}

Controller::Source Controller::classify(const Bound& b) const {
    if (b.refresh && b.command < 0) return Source::Refresh;  // a refresh's due cycle
    if (b.owner == current_) return b.command < 0 ? Source::Arrival : Source::Own;
    if (b.refresh) return Source::Refresh;
    return b.bank_state ? Source::OtherBank : Source::OtherShared;
}

void Controller::raise(Bound& best, const Bound& candidate) const {
    if (candidate.cycle > best.cycle || (candidate.cycle == best.cycle && classify(candidate) < classify(best)))
        best = candidate;
}

std::int64_t Controller::free_slot(std::int64_t cycle) const {
    while (slots_[static_cast<std::size_t>(cycle) & slot_mask_] == cycle) ++cycle;
    return cycle;
}

// The earliest cycle any later command can take, whatever its arrival: an ACT waits for tRRD after
// the last ACT and for its bank (at least the least constrained bank); a RD/WR for tCCD and the data
// bus (a read's data follows the previous burst, RL after its command; a write's WL = RL - 1 plus the
// turnaround); a PRE for tRAS/tRTP/tWR of its open bank; PREA and REF for the refresh due cycle. Each
// term is a lower bound on every later command of its kind (ACTs and column commands issue in order, a
// newly opened bank's bound lies after its ACT), so no later command lands below a watermark once
// computed, even where the formula's value dips when a bank opens after a time with all closed.
std::int64_t Controller::watermark() const {
    std::int64_t bank_act = banks_[0].next_act.cycle;
    for (const Bank& b : banks_) bank_act = std::min(bank_act, b.next_act.cycle);
    const std::int64_t next_act = std::max(act_to_act_.cycle, bank_act);
    // With every bank closed a column command needs an ACT first, so it comes after next_act.
    const std::int64_t next_column =
        open_count_ == 0 ? next_act : std::max(column_to_column_.cycle, data_free_.cycle - config_.timing.RL);
    std::int64_t w = std::min({next_act, next_column, next_refresh_due_});
    for (const Bank& b : banks_)
        if (b.open_row >= 0) w = std::min(w, b.next_pre.cycle);
    return w;
}

void Controller::grow_slots(std::int64_t watermark) {
    std::size_t size = slots_.size();
    while (static_cast<std::int64_t>(size) <= newest_ - watermark) size *= 2;
    std::vector<std::int64_t> grown(size, -1);
    for (const std::int64_t c : slots_)
        if (c >= watermark) grown[static_cast<std::size_t>(c) & (size - 1)] = c;
    slots_ = std::move(grown);
    slot_mask_ = size - 1;
}

void Controller::occupy(std::int64_t cycle) {
    newest_ = std::max(newest_, cycle);
    std::int64_t* slot = &slots_[static_cast<std::size_t>(cycle) & slot_mask_];
    // An entry at or above the watermark is a command a later one could still collide with: keep it.
    if (*slot >= watermark_floor_ && *slot != cycle && *slot >= 0) {
        watermark_floor_ = std::min(watermark(), cycle);
        if (*slot >= watermark_floor_) {
            grow_slots(watermark_floor_);
            slot = &slots_[static_cast<std::size_t>(cycle) & slot_mask_];
        }
    }
    *slot = cycle;
}

void Controller::log(CommandKind kind, std::int64_t cycle, int bank, int row, int column) {
    if (log_) log_->push_back({cycle, kind, bank, row, column});
}

Controller::BurstPlan Controller::plan(const Location& where, bool is_write, bool close_after,
                                       std::int64_t arrival) const {
    const Timing& t = config_.timing;
    const Bank& bank = banks_[static_cast<std::size_t>(where.bank)];
    BurstPlan p;
    p.where = where;
    p.outcome = bank.open_row == where.row ? RowOutcome::Hit
                : bank.open_row < 0        ? RowOutcome::Miss
                                           : RowOutcome::Conflict;
    const int base = static_cast<int>(own_.size());  // own_ index of p.commands[0]
    const Bound at_arrival{arrival, current_, -1, false};
    auto add = [&](CommandKind kind, const Bound& bound, int bank_index) {
        const std::int64_t cycle = free_slot(bound.cycle);
        p.commands[static_cast<std::size_t>(p.count)] = {kind, cycle, bound, classify(bound), false, bank_index};
        return base + p.count++;
    };
    auto cycle_of = [&](int own_index) { return p.commands[static_cast<std::size_t>(own_index - base)].cycle; };

    Bound column = bank.next_column;
    std::int64_t act_cycle = -1;
    int act_index = -1;
    if (p.outcome != RowOutcome::Hit) {
        Bound act = at_arrival;
        raise(act, bank.next_act);
        if (p.outcome == RowOutcome::Conflict) {
            Bound pre = at_arrival;
            raise(pre, bank.next_pre);
            const int pre_index = add(CommandKind::PRE, pre, where.bank);
            raise(act, {cycle_of(pre_index) + t.tRP, current_, pre_index, true});
        } else if (open_count_ >= open_limit_) {
            // One bank more than open_banks would be open: close the least recently used one first.
            const Bank* victim = nullptr;
            for (const Bank& b : banks_)
                if (b.open_row >= 0 && (!victim || b.last_used < victim->last_used)) victim = &b;
            const int victim_index = static_cast<int>(victim - banks_.data());
            Bound pre = at_arrival;
            raise(pre, victim->next_pre);
            const int pre_index = add(CommandKind::PRE, pre, victim_index);
            raise(act, {cycle_of(pre_index) + 1, current_, pre_index, true});  // the PRE goes first
        }
        raise(act, act_to_act_);
        // JESD79-2 and the Micron 1 Gb DDR2 datasheet specify tFAW for 8-bank devices; with 4 banks
        // a fifth ACT in the window would reopen a bank, which tRC already spaces.
        if (config_.geometry.banks == 8) {
            const Bound& oldest = last_acts_[static_cast<std::size_t>(act_ring_)];
            raise(act, {oldest.cycle + t.tFAW, oldest.owner, oldest.command, false});
        }
        act_index = add(CommandKind::ACT, act, where.bank);
        p.commands[static_cast<std::size_t>(act_index - base)].reopen =
            bank.refresh_closed_in == current_ && bank.refresh_closed_row == where.row;
        act_cycle = cycle_of(act_index);
        column = {act_cycle + t.tRCD - t.AL, current_, act_index, true};
    }

    Bound cas = at_arrival;
    raise(cas, column);
    raise(cas, column_to_column_);
    if (is_write) {
        // Read-to-write needs one idle clock on the data bus (JEDEC: RD to WR = BL/2 + 2 clocks).
        const int gap = last_data_was_write_ ? 0 : 1;
        raise(cas, {data_free_.cycle + gap - t.WL, data_free_.owner, data_free_.command, false});
    } else {
        raise(cas, {data_free_.cycle - t.RL, data_free_.owner, data_free_.command, false});
        // tWTR runs from the end of write data to the internal READ (AL after the command).
        raise(cas, {write_data_end_.cycle + t.tWTR - t.AL, write_data_end_.owner, write_data_end_.command, false});
    }
    p.column_index = add(is_write ? CommandKind::WR : CommandKind::RD, cas, where.bank);
    const std::int64_t cas_cycle = cycle_of(p.column_index);
    p.data_end = cas_cycle + (is_write ? t.WL : t.RL) + t.burst_clocks();

    if (close_after) {
        Bound pre = {cas_cycle + (is_write ? t.write_to_precharge() : t.read_to_precharge()), current_, p.column_index,
                     true};
        raise(pre, act_cycle >= 0 ? Bound{act_cycle + t.tRAS, current_, act_index, true} : bank.next_pre);
        add(CommandKind::PRE, pre, where.bank);
    }
    return p;
}

void Controller::commit(const BurstPlan& p, bool is_write) {
    const Timing& t = config_.timing;
    Bank& bank = banks_[static_cast<std::size_t>(p.where.bank)];
    const int base = static_cast<int>(own_.size());
    ++bursts_committed_;
    for (int i = 0; i < p.count; ++i) {
        const Planned& c = p.commands[static_cast<std::size_t>(i)];
        const int index = base + i;
        occupy(c.cycle);
        own_.push_back(c);
        switch (c.kind) {
        case CommandKind::PRE: {
            Bank& closed = banks_[static_cast<std::size_t>(c.bank)];  // this bank, or the LRU one
            log(c.kind, c.cycle, c.bank, closed.open_row, -1);
            closed.open_row = -1;
            --open_count_;
            raise(closed.next_act, {c.cycle + t.tRP, current_, index, true});
            break;
        }
        case CommandKind::ACT:
            log(c.kind, c.cycle, p.where.bank, p.where.row, -1);
            bank.open_row = p.where.row;
            ++open_count_;
            bank.last_used = bursts_committed_;
            bank.refresh_closed_in = 0;
            raise(bank.next_act, {c.cycle + t.tRC, current_, index, true});
            bank.next_pre = {c.cycle + t.tRAS, current_, index, true};
            bank.next_column = {c.cycle + t.tRCD - t.AL, current_, index, true};
            act_to_act_ = {c.cycle + t.tRRD, current_, index, false};
            last_acts_[static_cast<std::size_t>(act_ring_)] = {c.cycle, current_, index, false};
            act_ring_ = (act_ring_ + 1) % 4;
            break;
        case CommandKind::RD:
        case CommandKind::WR: {
            log(c.kind, c.cycle, p.where.bank, p.where.row, p.where.column);
            bank.last_used = bursts_committed_;
            column_to_column_ = {c.cycle + t.tCCD, current_, index, false};
            raise(bank.next_pre,
                  {c.cycle + (is_write ? t.write_to_precharge() : t.read_to_precharge()), current_, index, true});
            data_free_ = {p.data_end, current_, index, false};
            last_data_was_write_ = is_write;
            if (is_write) write_data_end_ = {p.data_end, current_, index, false};
            break;
        }
        default: break;
        }
    }
    ++stats_.bursts;
    stats_.data_cycles += static_cast<std::uint64_t>(t.burst_clocks());
    if (p.outcome == RowOutcome::Hit)
        ++stats_.hits;
    else if (p.outcome == RowOutcome::Miss)
        ++stats_.misses;
    else
        ++stats_.conflicts;
}

void Controller::refresh() {
    const Timing& t = config_.timing;
    // Inside an access the PREA and REF join its command list, so its critical-path walk can follow
    // them (refresh_until runs with current_ = 0, which no access has).
    const bool inside = current_ != 0;
    auto own = [&](CommandKind kind, std::int64_t cycle, const Bound& bound) {
        if (!inside) return -1;
        own_.push_back({kind, cycle, bound, classify(bound)});
        return static_cast<int>(own_.size()) - 1;
    };
    const Bound due{next_refresh_due_, current_, -1, true, true};
    bool any_open = false;
    Bound precharge = due;
    for (const Bank& b : banks_)
        if (b.open_row >= 0) {
            any_open = true;
            raise(precharge, b.next_pre);
        }
    if (any_open) {
        const std::int64_t cycle = free_slot(precharge.cycle);
        occupy(cycle);
        log(CommandKind::PREA, cycle, -1, -1, -1);
        const int index = own(CommandKind::PREA, cycle, precharge);
        for (Bank& b : banks_) {
            if (b.open_row >= 0) {
                b.refresh_closed_row = b.open_row;
                b.refresh_closed_in = current_;
            }
            b.open_row = -1;
            raise(b.next_act, {cycle + t.tRP, current_, index, true, true});
        }
        open_count_ = 0;
    }
    Bound ref = due;
    for (const Bank& b : banks_) raise(ref, b.next_act);
    raise(ref, refresh_done_);
    const std::int64_t cycle = free_slot(ref.cycle);
    occupy(cycle);
    log(CommandKind::REF, cycle, -1, -1, -1);
    refresh_done_ = {cycle + t.tRFC, current_, own(CommandKind::REF, cycle, ref), true, true};
    for (Bank& b : banks_) b.next_act = refresh_done_;
    next_refresh_due_ += t.tREFI;
    ++stats_.refreshes;
}

namespace {
bool is_column(CommandKind kind) { return kind == CommandKind::RD || kind == CommandKind::WR; }
bool is_refresh(CommandKind kind) { return kind == CommandKind::PREA || kind == CommandKind::REF; }
}  // namespace

// Walks the critical path back from the last data beat to the arrival. Every step covers the clocks
// from one command (or the arrival) to the next on the path, so the parts sum to the latency; a
// refresh's PREA or REF may lie before the arrival, so steps are clipped to it.
void Controller::walk(AccessResult& r, int last_column_index) const {
    const std::int64_t arrival = r.arrival + r.front_end_cycles;  // the clocks before are front end
    // Without the refresh the next column command would have followed this far behind.
    const std::int64_t column_spacing = std::max(config_.timing.tCCD, config_.timing.burst_clocks());
    r.transfer_cycles = r.completion - r.last_column;
    int index = last_column_index;
    for (;;) {
        const Planned& c = own_[static_cast<std::size_t>(index)];
        const std::int64_t at = std::max(c.bound.cycle, arrival);
        r.queue_cycles += c.cycle - at;  // command bus taken by another command
        if (c.bound.cycle <= arrival || c.source == Source::Arrival) return;
        if (c.source == Source::Refresh) {
            r.refresh_cycles += at - arrival;
            return;
        }
        if (c.source == Source::OtherBank) {
            r.bank_cycles += at - arrival;
            return;
        }
        if (c.source == Source::OtherShared) {
            r.queue_cycles += at - arrival;
            return;
        }
        const Planned& before = own_[static_cast<std::size_t>(c.bound.command)];
        const std::int64_t step = at - std::max(before.cycle, arrival);
        if (is_column(c.kind) && is_column(before.kind)) {
            r.transfer_cycles += step;
        } else if (is_column(c.kind) && before.kind == CommandKind::ACT) {
            (before.reopen ? r.refresh_cycles : r.bank_cycles) += step;
        } else if (is_refresh(c.kind) && is_column(before.kind)) {
            const std::int64_t transfer = std::min(step, column_spacing);
            r.transfer_cycles += transfer;
            r.refresh_cycles += step - transfer;
        } else if (is_refresh(c.kind) || is_refresh(before.kind)) {
            r.refresh_cycles += step;
        } else {
            r.bank_cycles += step;
        }
        if (before.cycle <= arrival) return;
        index = c.bound.command;
    }
}

void Controller::refresh_until(std::int64_t cycle) {
    current_ = 0;
    while (next_refresh_due_ <= cycle) {
        skip_idle_refreshes(cycle);
        refresh();
    }
}

// A long idle gap: with every bank closed, nothing on the command bus from the due cycle on, and
// tRFC of the last REF over by then, each refresh is a REF exactly at its due cycle and leaves the
// same state (tREFI > tRFC), so all but the last of those due at or before `cycle` are counted at
// once; the last goes through refresh() as usual. The command log still gets every REF.
void Controller::skip_idle_refreshes(std::int64_t cycle) {
    const Timing& t = config_.timing;
    const std::int64_t due = next_refresh_due_;
    if (open_count_ > 0 || due <= newest_ || refresh_done_.cycle > due) return;
    for (const Bank& b : banks_)
        if (b.next_act.cycle > due) return;
    const std::int64_t skipped = cycle >= due ? (cycle - due) / t.tREFI : 0;  // of the (cycle - due) / tREFI + 1 due
    if (skipped == 0) return;
    if (log_)
        for (std::int64_t k = 0; k < skipped; ++k) log(CommandKind::REF, due + k * t.tREFI, -1, -1, -1);
    const std::int64_t last = due + (skipped - 1) * t.tREFI;
    // Owned by no access: any bound it sets lies before the access that triggered it arrived.
    refresh_done_ = {last + t.tRFC, 0, -1, true, true};
    for (Bank& b : banks_) b.next_act = refresh_done_;
    next_refresh_due_ = last + t.tREFI;
    stats_.refreshes += static_cast<std::uint64_t>(skipped);
    // After the bounds: the watermark is then past the idle gap, so the command ring stays small
    // (occupying first grew it to span the gap: 8 GiB for a 10^9-cycle pause).
    occupy(last);
}

AccessResult Controller::access(std::int64_t arrival, std::uint64_t address, bool is_write, std::uint64_t length) {
    if (length == 0) throw std::invalid_argument("DDR2 access of zero bytes");
    const std::uint64_t capacity = config_.geometry.capacity();
    if (address >= capacity || length > capacity - address)
        throw std::invalid_argument("DDR2 access beyond the capacity of " + std::to_string(capacity >> 20) + " MiB");
    const Timing& t = config_.timing;
    const std::uint64_t burst_bytes = static_cast<std::uint64_t>(t.burst_bytes());
    const std::uint64_t first = address / burst_bytes, last = (address + length - 1) / burst_bytes;

    ++current_;
    if (current_ == 0) current_ = 1;  // 0 is refresh_until's
    own_.clear();
    AccessResult r;
    r.arrival = arrival;
    // The front end passes the request on this many clocks later; no command issues before.
    const std::int64_t ready = arrival + config_.front_end_latency;
    std::int64_t data_end = arrival;
    int last_column_index = 0;
    for (std::uint64_t burst = first; burst <= last; ++burst) {
        const Location where = decode(burst * burst_bytes, config_.mapping, config_.geometry);
        // Closed page: precharge once the access leaves this bank's row.
        bool close_after = false;
        if (config_.policy == PagePolicy::Closed) {
            if (burst == last)
                close_after = true;
            else {
                const Location next = decode((burst + 1) * burst_bytes, config_.mapping, config_.geometry);
                close_after = next.bank != where.bank || next.row != where.row;
            }
        }
        BurstPlan p = plan(where, is_write, close_after, ready);
        // A refresh due before this burst's first command goes first (refresh is never postponed
        // behind new work; an access already under way finishes its burst).
        while (p.commands[0].cycle >= next_refresh_due_) {
            skip_idle_refreshes(p.commands[0].cycle);
            refresh();
            p = plan(where, is_write, close_after, ready);
        }
        if (burst == first) {
            r.first_command = p.commands[0].cycle;
            r.first_column = p.commands[static_cast<std::size_t>(p.column_index - static_cast<int>(own_.size()))].cycle;
            r.outcome = p.outcome;
        }
        last_column_index = p.column_index;
        commit(p, is_write);
        data_end = p.data_end;
        ++r.bursts;
        if (p.outcome == RowOutcome::Hit)
            ++r.hits;
        else if (p.outcome == RowOutcome::Miss)
            ++r.misses;
        else
            ++r.conflicts;
    }
    r.completion = data_end;
    r.last_column = own_[static_cast<std::size_t>(last_column_index)].cycle;

    r.front_end_cycles = ready - arrival;
    walk(r, last_column_index);

    if (is_write)
        ++stats_.writes;
    else
        ++stats_.reads;
    stats_.bytes += length;
    return r;
}

}  // namespace rvp::ddr2
