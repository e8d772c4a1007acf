// The byte-level part of the GDB Remote Serial Protocol: checksums, framing, escaping of binary
// data, run-length encoding of replies, hex conversions, and a streaming packet reader. Kept apart
// from the server so it can be tested against bytes worked out by hand from the protocol spec.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rvp::rsp {

// Modulo-256 sum of the bytes between '$' and '#', as transmitted (escapes included).
std::uint8_t checksum(std::string_view body);

// "$" body "#" two lower-case hex checksum digits. The body is sent as given: escape binary data
// and run-length encode before framing.
std::string frame(std::string_view body);

// Binary data: '#', '$', '}' and '*' become '}' followed by the byte XOR 0x20.
std::string escape_binary(std::string_view data);
// The reverse; false when the data ends in a lone '}'.
bool unescape_binary(std::string_view data, std::string& out);

// Run-length encoding for replies: a run of N+1 equal characters (N >= 3) becomes the character,
// '*' and the character N+29. Counts that would give '#' or '$' (N = 6, 7) are shortened, N stays
// at most 97 ('~'). Meant for text replies; runs of '#', '$', '}', '*' stay literal.
std::string run_length_encode(std::string_view text);

// Hex helpers. Memory and registers travel as target-order (little-endian) byte pairs.
std::string to_hex(const std::uint8_t* data, std::size_t length);
bool from_hex(std::string_view hex, std::vector<std::uint8_t>& out);
// 1 to 8 hex digits, nothing else.
bool parse_hex_u32(std::string_view hex, std::uint32_t& value);
// A 32-bit register value as 8 hex digits, least significant byte first.
std::string le32_hex(std::uint32_t value);
bool parse_le32_hex(std::string_view hex, std::uint32_t& value);

struct Event {
    enum class Kind {
        Ack,        // '+'
        Nak,        // '-'
        Interrupt,  // 0x03 outside a packet (Ctrl-C)
        Packet,     // a packet with a good checksum; payload is raw (escapes left in place)
        Corrupt,    // a packet that must be NAKed; problem says why
    };
    Kind kind = Kind::Ack;
    std::string payload;
    std::string problem;
};

// Turns the incoming byte stream into events, one byte at a time.
class PacketReader {
public:
    explicit PacketReader(std::size_t max_payload = 0x4000) : max_payload_(max_payload) {}
    std::optional<Event> feed(char byte);

private:
    enum class State { Idle, Payload, ChecksumHigh, ChecksumLow };
    std::size_t max_payload_;
    State state_ = State::Idle;
    std::string payload_;
    std::uint8_t running_sum_ = 0;
    bool overflow_ = false;
    int checksum_high_ = 0;
};

}  // namespace rvp::rsp
