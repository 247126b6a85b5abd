// Length rules of the ASTERIX items (internal to the io layer): how to step
// over any item of the UAPs in asterix_uap_tables.inc, generated from the
// asterix-specs definitions by tools/gen_asterix_uap.py; the FSPEC walk over a
// record's items (WalkRecord), and the per-category decoders built on it
// (asterix_cat001.cpp, asterix_cat048.cpp, asterix_cat021.cpp, asterix_cat062.cpp).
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

/// The UAP of a category here, nullptr for others (CAT001: the plot UAP).
const Uap* UapOf(int category);
/// CAT001's track UAP, and the UAP of the CAT001 record at p (n bytes) by
/// its I001/020 TYP bit (the plot UAP when the record is too short to tell).
const Uap& Cat001TrackUap();
const Uap& Cat001UapOf(const std::uint8_t* p, std::size_t n);

/// Length of the item at p (n bytes available) by its rule; 0 on failure with
/// *error set (kItemTruncated, kUndefinedItem, kBadExplicitLength) and *need
/// the bytes it needed when truncated.
std::size_t ItemLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                       std::size_t* need);

/// Where a record went wrong; the message is composed off the hot path
/// (asterix_decode.cpp).
struct Fault {
  Error error = Error::kCount;
  int frn = 0;
  std::size_t need = 0;
  std::size_t left = 0;
  bool absent = false;  // the FRN itself is undefined (not a subfield)
};

/// Walks the FSPEC and the items of one record, calling on_item(frn, ptr, len)
/// for every present item. Returns false on a malformed record (*fault set).
template <class OnItem>
bool WalkRecord(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                OnItem&& on_item) {
  const std::size_t max_fspec = (static_cast<std::size_t>(uap.frns) + 6U) / 7U;
  std::size_t fspec = 0;
  for (;;) {
    if (fspec >= n) [[unlikely]] {
      fault->error = Error::kFspecTruncated;
      fault->left = n;
      return false;
    }
    if (!(p[fspec++] & 1U)) break;
    if (fspec >= max_fspec) [[unlikely]] {
      fault->error = Error::kFspecTooLong;
      return false;
    }
  }
  if (fspec == 1 && p[0] == 0) [[unlikely]] {
    fault->error = Error::kUndefinedItem;
    fault->frn = 0;
    return false;
  }
  std::size_t pos = fspec;
  for (std::size_t i = 0; i < fspec; ++i) {
    unsigned bits = p[i] & 0xFEU;
    while (bits != 0) {
      const int bit = __builtin_clz(bits) - 24;  // 0 = most significant
      bits &= ~(0x80U >> bit);
      const int frn = static_cast<int>(i) * 7 + bit + 1;
      if (frn > uap.frns) [[unlikely]] {
        fault->error = Error::kUndefinedItem;
        fault->frn = frn;
        return false;
      }
      const ItemRule& rule = uap.entries[frn - 1].rule;
      std::size_t len;
      if (rule.rule == Rule::kFixed) [[likely]] {
        len = rule.size;
        if (len > n - pos) [[unlikely]] {
          fault->error = Error::kItemTruncated;
          fault->frn = frn;
          fault->need = len;
          fault->left = n - pos;
          return false;
        }
      } else {
        std::size_t need = 0;
        len = ItemLength(rule, p + pos, n - pos, &fault->error, &need);
        if (len == 0) [[unlikely]] {
          fault->frn = frn;
          fault->need = need;
          fault->left = n - pos;
          fault->absent = rule.rule == Rule::kAbsent;
          return false;
        }
      }
      on_item(frn, p + pos, len);
      pos += len;
    }
  }
  *used = pos;
  return true;
}

/// A record into *out (reset first): WalkRecord with the category's item
/// decoder Item(frn, ptr, len, out). false on a malformed record (*fault set).
template <auto Item, class Out>
bool DecodeWith(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault, Out* out) {
  *out = Out{};
  return WalkRecord(uap, p, n, used, fault,
                    [out](int frn, const std::uint8_t* q, std::size_t len) { Item(frn, q, len, out); });
}

/// One record of each category (DecodeWith its item decoder; CAT001 by the
/// variation `uap` is, from Cat001UapOf).
bool DecodeCat001(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat001Report* out);
bool DecodeCat048(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat048Report* out);
bool DecodeCat034(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat034Message* out);
bool DecodeCat021(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat021Report* out);
bool DecodeCat062(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat062Track* out);
bool DecodeCat063(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat063Status* out);

}  // namespace ssrbias::io::asterix::detail
