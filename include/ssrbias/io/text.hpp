// Small allocation-free text helpers shared by the config, CSV and JSON code:
// strict number parsing with std::from_chars and shortest round-trip number
// formatting with std::to_chars. Nothing here throws.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ssrbias::io {

enum class NumberParse { kOk, kNotANumber, kNotFinite };

/// Parses the whole of `text` as a decimal floating-point number (an optional
/// leading '+' is accepted). "nan"/"inf" parse as kNotFinite with *value set,
/// anything else left over is kNotANumber.
[[nodiscard]] NumberParse ParseDouble(std::string_view text, double* value);

/// Parses the whole of `text` as a decimal integer (optional sign).
[[nodiscard]] bool ParseInt64(std::string_view text, std::int64_t* value);

/// Exactly `digits` hexadecimal digits (Mode S address: 6).
[[nodiscard]] bool IsHexDigits(std::string_view text, std::size_t digits);
/// A 24-bit Mode S address from exactly 6 hex digits; false (and *address
/// untouched) otherwise.
[[nodiscard]] bool ParseModeSAddress(std::string_view text, std::uint32_t* address);
/// Exactly `digits` octal digits (Mode 3/A code: 4).
[[nodiscard]] bool IsOctalDigits(std::string_view text, std::size_t digits);
/// A 12-bit Mode 3/A code from exactly 4 octal digits; false (and *code
/// untouched) otherwise.
[[nodiscard]] bool ParseMode3ACode(std::string_view text, std::uint16_t* code);
/// The texts those two read: 6 upper-case hex digits of the address's low
/// 24 bits, 4 octal digits of the code's low 12 bits.
[[nodiscard]] std::string FormatModeSAddress(std::uint32_t address);
[[nodiscard]] std::string FormatMode3ACode(std::uint16_t code);

/// Removes leading and trailing spaces, tabs and carriage returns. (Inline:
/// the CSV readers trim every field of every line.)
[[nodiscard]] inline std::string_view Trim(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  std::size_t b = 0;
  std::size_t e = text.size();
  while (b < e && blank(text[b])) ++b;
  while (e > b && blank(text[e - 1])) --e;
  return text.substr(b, e - b);
}

/// Appends the shortest decimal text that reads back as exactly `value`
/// ("nan", "inf", "-inf" for non-finite values).
void AppendDouble(std::string* out, double value);
void AppendInt(std::string* out, std::int64_t value);
/// Writes exactly what `std::to_chars(p, p + 32, value)` writes for a finite
/// value (its plain form: the shortest digits that read back as `value`, in
/// fixed or scientific notation, whichever is shorter, fixed on a tie) and
/// returns the end; at about a fifth of libstdc++'s cost: Dragonbox's
/// shortest digits ({fmt}'s, the same digits as Ryu's) laid out by
/// to_chars's rule, std::to_chars itself for the whole numbers it prints
/// exactly and for zero. `p` has 32 bytes of room. Not for NaN or infinity.
char* ToCharsShortest(char* p, double value);
/// Shortest round-trip text of a double as a new string.
[[nodiscard]] std::string FormatDouble(double value);

/// User text (a YAML key or value, a CSV field, a radar id) made safe for a
/// one-line message: printable ASCII as is, a backslash doubled, newline,
/// carriage return and tab as \n \r \t, every other control byte, DEL and
/// every byte >= 0x80 as \xNN — so no line break and no terminal escape
/// sequence (ESC = \x1b, or a UTF-8 C1 control) reaches the log. Cut to
/// `max_chars` input bytes with "..." so a garbage line cannot flood it.
/// Every message that quotes user text goes through this function.
[[nodiscard]] std::string EscapeForMessage(std::string_view text, std::size_t max_chars = 60);

/// EscapeForMessage in double quotes, a double quote inside escaped too.
[[nodiscard]] std::string QuoteForMessage(std::string_view text, std::size_t max_chars = 40);

}  // namespace ssrbias::io
