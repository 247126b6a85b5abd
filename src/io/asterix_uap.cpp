// The UAPs of the categories decoded here and the length of any of their
// items by its rule (see asterix_uap.hpp).
#include "asterix_uap.hpp"

namespace ssrbias::io::asterix::detail {

#include "asterix_uap_tables.inc"

namespace {
constexpr Uap kUap001{1, kCat001PlotUap, static_cast<int>(std::size(kCat001PlotUap))};
constexpr Uap kUap001Track{1, kCat001TrackUap, static_cast<int>(std::size(kCat001TrackUap))};
constexpr Uap kUap021{21, kCat021Uap, static_cast<int>(std::size(kCat021Uap))};
constexpr Uap kUap034{34, kCat034Uap, static_cast<int>(std::size(kCat034Uap))};
constexpr Uap kUap048{48, kCat048Uap, static_cast<int>(std::size(kCat048Uap))};
constexpr Uap kUap062{62, kCat062Uap, static_cast<int>(std::size(kCat062Uap))};
constexpr Uap kUap063{63, kCat063Uap, static_cast<int>(std::size(kCat063Uap))};
}  // namespace

const Uap* UapOf(int category) {
  switch (category) {
    case 1: return &kUap001;
    case 21: return &kUap021;
    case 34: return &kUap034;
    case 48: return &kUap048;
    case 62: return &kUap062;
    case 63: return &kUap063;
    default: return nullptr;
  }
}

const Uap& Cat001TrackUap() { return kUap001Track; }

namespace {

/// An item that runs past the n bytes available: it needed `need`.
std::size_t Truncated(std::size_t need, Error* error, std::size_t* need_out) {
  *error = Error::kItemTruncated;
  *need_out = need;
  return 0;
}

// Bytes of an FX chain of `first`-byte then `next`-byte parts starting at p;
// 0 when it runs past n (then *need is what the next part needed).
std::size_t FxChain(const std::uint8_t* p, std::size_t n, std::size_t first, std::size_t next,
                    std::size_t* need) {
  std::size_t len = first;
  if (len > n) {
    *need = len;
    return 0;
  }
  while (p[len - 1] & 1U) {
    len += next;
    if (len > n) {
      *need = len;
      return 0;
    }
  }
  return len;
}

/// kExtended and kRepetitiveFx: an FX chain of parts.
std::size_t FxChainLength(const std::uint8_t* p, std::size_t n, std::size_t first, std::size_t next, Error* error,
                          std::size_t* need) {
  const std::size_t len = FxChain(p, n, first, next, need);
  if (len == 0) *error = Error::kItemTruncated;
  return len;
}

/// kRepetitive: the REP octet, then REP elements of rule.size bytes.
std::size_t RepetitiveLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                             std::size_t* need) {
  if (n < 1) return Truncated(1, error, need);
  const std::size_t len = 1 + static_cast<std::size_t>(p[0]) * rule.size;
  if (len > n) return Truncated(len, error, need);
  return len;
}

/// kExplicit: a length octet that counts itself (0 is malformed).
std::size_t ExplicitLength(const std::uint8_t* p, std::size_t n, Error* error, std::size_t* need) {
  if (n < 1) return Truncated(1, error, need);
  const std::size_t len = p[0];
  if (len == 0) {
    *error = Error::kBadExplicitLength;
    return 0;
  }
  if (len > n) return Truncated(len, error, need);
  return len;
}

/// kCompound: the primary subfield (7 presence bits per octet, FX in the
/// LSB), then each present subfield by its own rule.
std::size_t CompoundLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                           std::size_t* need) {
  const std::size_t max_primary = (rule.subfields + 6U) / 7U;
  std::size_t primary = 0;
  for (;;) {
    if (primary >= n) return Truncated(primary + 1, error, need);
    if (!(p[primary++] & 1U)) break;
    if (primary >= max_primary) {
      *error = Error::kUndefinedItem;
      return 0;
    }
  }
  std::size_t len = primary;
  for (std::size_t i = 0; i < primary; ++i) {
    for (int bit = 0; bit < 7; ++bit) {
      if (!(p[i] & (0x80U >> bit))) continue;
      const std::size_t sub = i * 7 + static_cast<std::size_t>(bit);
      if (sub >= rule.subfields) {
        *error = Error::kUndefinedItem;
        return 0;
      }
      std::size_t sub_need = 0;
      const std::size_t sub_len = ItemLength(rule.sub[sub], p + len, n - len, error, &sub_need);
      if (sub_len == 0) {
        *need = len + sub_need;
        return 0;
      }
      len += sub_len;
    }
  }
  return len;
}

}  // namespace

std::size_t ItemLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                       std::size_t* need) {
  *need = 0;
  switch (rule.rule) {
    case Rule::kAbsent:
      *error = Error::kUndefinedItem;
      return 0;
    case Rule::kFixed:
      if (rule.size > n) return Truncated(rule.size, error, need);
      return rule.size;
    case Rule::kExtended: return FxChainLength(p, n, rule.size, rule.next, error, need);
    case Rule::kRepetitive: return RepetitiveLength(rule, p, n, error, need);
    case Rule::kRepetitiveFx: return FxChainLength(p, n, rule.size, rule.size, error, need);
    case Rule::kExplicit: return ExplicitLength(p, n, error, need);
    case Rule::kCompound: return CompoundLength(rule, p, n, error, need);
  }
  *error = Error::kUndefinedItem;
  return 0;
}

}  // namespace ssrbias::io::asterix::detail
