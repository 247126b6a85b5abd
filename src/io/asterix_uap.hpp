// Length rules of the ASTERIX items (internal to the io layer): how to step
// over any item of the UAPs in asterix_uap_tables.inc, generated from the
// asterix-specs definitions by tools/gen_asterix_uap.py.
#pragma once

#include "ssrbias/io/asterix.hpp"

#include <cstddef>
#include <cstdint>

namespace ssrbias::io::asterix::detail {

enum class Rule : std::uint8_t {
  kAbsent,        ///< spare FRN / unused compound bit: must not be set
  kFixed,         ///< `size` bytes
  kExtended,      ///< first part `size` bytes, then `next` bytes while the FX bit (LSB) is set
  kRepetitive,    ///< REP octet, then REP × `size` bytes
  kRepetitiveFx,  ///< `size`-byte elements while the last byte's FX bit is set
  kExplicit,      ///< length octet (counting itself), then the content
  kCompound,      ///< FX-chained presence bits (7 per octet), then the subfields
};

struct ItemRule {
  Rule rule = Rule::kAbsent;
  std::uint8_t size = 0;
  std::uint8_t next = 0;
  std::uint8_t subfields = 0;
  const ItemRule* sub = nullptr;
};

struct UapEntry {
  const char* name;  ///< "010", "SP"; "" for a spare FRN
  ItemRule rule;
};

struct Uap {
  int category;
  const UapEntry* entries;
  int frns;
};

constexpr ItemRule Absent() { return {}; }
constexpr ItemRule Fixed(int n) { return {Rule::kFixed, static_cast<std::uint8_t>(n), 0, 0, nullptr}; }
constexpr ItemRule Extended(int first, int next) {
  return {Rule::kExtended, static_cast<std::uint8_t>(first), static_cast<std::uint8_t>(next), 0, nullptr};
}
constexpr ItemRule Repetitive(int n) { return {Rule::kRepetitive, static_cast<std::uint8_t>(n), 0, 0, nullptr}; }
constexpr ItemRule RepetitiveFx(int n) { return {Rule::kRepetitiveFx, static_cast<std::uint8_t>(n), 0, 0, nullptr}; }
constexpr ItemRule Explicit() { return {Rule::kExplicit, 0, 0, 0, nullptr}; }
template <std::size_t N>
constexpr ItemRule Compound(const ItemRule (&sub)[N]) {
  return {Rule::kCompound, 0, 0, static_cast<std::uint8_t>(N), sub};
}

/// The UAP of a category here, nullptr for others.
const Uap* UapOf(int category);

/// Length of the item at p (n bytes available) by its rule; 0 on failure with
/// *error set (kItemTruncated, kUndefinedItem, kBadExplicitLength) and *need
/// the bytes it needed when truncated.
std::size_t ItemLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                       std::size_t* need);

}  // namespace ssrbias::io::asterix::detail
