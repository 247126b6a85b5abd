// ASTERIX encoders: CAT048 target reports, CAT001 plots (every field the decoder reads, so
// encode → decode round trips exist for each), CAT021 ADS-B reports (the
// same), CAT062 system tracks and CAT063 sensor status (the
// bias estimates per radar), data blocks, and the framings the reader accepts
// (pcap / pcapng of UDP datagrams, the "final" recording format).
//
// Values are SI at the edge, rounded to the nearest LSB of each item. A value
// that does not fit its item (a range beyond 256 NM, a gain beyond ±0.327, a
// NaN) is refused with a message naming the item; nothing is clamped.
#pragma once

#include "ssrbias/io/asterix.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ssrbias::io::asterix {

/// Appends one CAT048 record (FSPEC and the present items in UAP order) to
/// *out. I048/040 needs both range and azimuth, I048/200 both speed and
/// heading. false (nothing appended) with *error set when a value does not fit.
[[nodiscard]] bool EncodeCat048(const Cat048Report& report, std::vector<std::uint8_t>* out,
                                std::string* error);

/// Appends one CAT001 (edition 1.4) plot record by the plot UAP: I001/010,
/// /020 (one or two octets as has_second_octet says), /040 (1/128 NM),
/// /070, /090 and /141 (truncated_time_s in [0, 512)), each when present.
/// A descriptor with TYP track is refused: tracks are not encoded here.
[[nodiscard]] bool EncodeCat001(const Cat001Report& report, std::vector<std::uint8_t>* out, std::string* error);

/// Appends one CAT062 system track record: I062/010, /015, /070, /105 or
/// /100, /185, /060, /380 (subfield ADR only), /040, /080 (one octet: a
/// confirmed track) and /136, each when present (I062/080 always).
[[nodiscard]] bool EncodeCat062(const Cat062Track& track, std::vector<std::uint8_t>* out, std::string* error);

/// Appends one CAT021 (edition 2.7) ADS-B target report: I021/010, /040,
/// /071, /131 (high_resolution_position) or /130, /080, /073, /140, /090 (one,
/// two or three octets as the quality's has_*_octet say), /210, /070, /145,
/// /155, /160, each when present. Latitude and longitude go together.
[[nodiscard]] bool EncodeCat021(const Cat021Report& report, std::vector<std::uint8_t>* out, std::string* error);

/// Appends one CAT063 record. I063/080 needs both range gain and range bias.
[[nodiscard]] bool EncodeCat063(const Cat063Status& status, std::vector<std::uint8_t>* out,
                                std::string* error);

/// Appends a data block: CAT, LEN, then `records` (already encoded, concatenated).
/// false when the block would exceed 65535 bytes.
[[nodiscard]] bool AppendDataBlock(int category, std::span<const std::uint8_t> records,
                                   std::vector<std::uint8_t>* out);

/// UDP port the captures use (Wireshark's default port for ASTERIX).
inline constexpr std::uint16_t kAsterixUdpPort = 8600;

/// Classic pcap (microsecond time stamps, Ethernet link type).
void AppendPcapHeader(std::vector<std::uint8_t>* out);
/// One Ethernet/IPv4/UDP frame 127.0.0.1 → 127.0.0.1:`port` carrying
/// `payload`, captured at `time_s` (seconds since the epoch or of the day).
void AppendPcapUdp(double time_s, std::span<const std::uint8_t> payload, std::vector<std::uint8_t>* out,
                   std::uint16_t port = kAsterixUdpPort);
/// pcapng: section header and one Ethernet interface.
void AppendPcapngHeader(std::vector<std::uint8_t>* out);
/// One enhanced packet block (microsecond resolution) with the same frame.
void AppendPcapngUdp(double time_s, std::span<const std::uint8_t> payload, std::vector<std::uint8_t>* out,
                     std::uint16_t port = kAsterixUdpPort);
/// One "final" recording record: 8-byte header (length, board, line, day,
/// time of day in 1/100 s), the data blocks, the A5A5A5A5 trailer.
void AppendFinalRecord(double time_of_day_s, std::span<const std::uint8_t> blocks,
                       std::vector<std::uint8_t>* out);

}  // namespace ssrbias::io::asterix
