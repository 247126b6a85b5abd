// The framings' signatures and byte readers, shared by the framing detection
// (asterix_framing.cpp) and the reader (asterix_reader.cpp); internal to the
// io layer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ssrbias::io::asterix::detail {

inline constexpr std::uint32_t kPcapMagicUs = 0xA1B2C3D4U;
inline constexpr std::uint32_t kPcapMagicNs = 0xA1B23C4DU;
inline constexpr std::uint32_t kPcapngShb = 0x0A0D0D0AU;
inline constexpr std::uint32_t kPcapngByteOrder = 0x1A2B3C4DU;
/// "final" records: 8-byte header, A5A5A5A5 trailer.
inline constexpr std::size_t kFinalHeader = 8;
inline constexpr std::size_t kFinalTrailer = 4;

inline std::uint32_t Be16(const std::uint8_t* p) { return (std::uint32_t{p[0]} << 8) | p[1]; }
inline std::uint32_t Be32(const std::uint8_t* p) { return (Be16(p) << 16) | Be16(p + 2); }
inline std::uint32_t Le16(const std::uint8_t* p) { return (std::uint32_t{p[1]} << 8) | p[0]; }
inline std::uint32_t Le32(const std::uint8_t* p) { return (Le16(p + 2) << 16) | Le16(p); }

inline bool IsTrailer(const std::uint8_t* p) { return p[0] == 0xA5 && p[1] == 0xA5 && p[2] == 0xA5 && p[3] == 0xA5; }

}  // namespace ssrbias::io::asterix::detail
