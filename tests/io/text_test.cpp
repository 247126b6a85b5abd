// EscapeForMessage / QuoteForMessage: the one way user text enters a message
// Known answers for every class of byte.
#include "ssrbias/io/text.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace ssrbias::io {
namespace {

TEST(EscapeForMessage, PrintableAsciiPassesThrough) {
  EXPECT_EQ(EscapeForMessage("R1 radar_2-a.b [x]"), "R1 radar_2-a.b [x]");
  EXPECT_EQ(EscapeForMessage(""), "");
  EXPECT_EQ(EscapeForMessage("say \"hi\""), "say \"hi\"");  // quotes only matter inside quotes
}

TEST(EscapeForMessage, LineBreaksAndTabsAreVisible) {
  EXPECT_EQ(EscapeForMessage("a\nb"), "a\\nb");
  EXPECT_EQ(EscapeForMessage("a\r\nb"), "a\\r\\nb");
  EXPECT_EQ(EscapeForMessage("a\tb"), "a\\tb");
  EXPECT_EQ(EscapeForMessage("a\\nb"), "a\\\\nb");  // a real backslash stays distinguishable
}

TEST(EscapeForMessage, ControlBytesAndTerminalEscapes) {
  EXPECT_EQ(EscapeForMessage("\x1b[31mred\x1b[0m"), "\\x1b[31mred\\x1b[0m");
  EXPECT_EQ(EscapeForMessage(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(EscapeForMessage("\x07\x7f"), "\\x07\\x7f");
  // UTF-8 C1 control CSI (U+009B) and any other byte >= 0x80.
  EXPECT_EQ(EscapeForMessage("\xc2\x9b" "2J"), "\\xc2\\x9b2J");
  EXPECT_EQ(EscapeForMessage("\xc3\xa9"), "\\xc3\\xa9");
}

TEST(EscapeForMessage, LongTextIsCut) {
  EXPECT_EQ(EscapeForMessage(std::string(100, 'x'), 5), "xxxxx...");
  EXPECT_EQ(EscapeForMessage("abc", 3), "abc");
  EXPECT_EQ(EscapeForMessage(std::string(61, 'y')), std::string(60, 'y') + "...");  // default 60
}

TEST(EscapeForMessage, OutputIsAlwaysOnePrintableLine) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string e = EscapeForMessage(all, all.size());
  for (const char ch : e) {
    const auto c = static_cast<unsigned char>(ch);
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << static_cast<int>(c);
  }
  EXPECT_EQ(e.size(), 95u + 3 * 2 + 1 /* backslash doubled */ + (256 - 95 - 3) * 4);
}

TEST(QuoteForMessage, QuotesAndEscapes) {
  EXPECT_EQ(QuoteForMessage("R9"), "\"R9\"");
  EXPECT_EQ(QuoteForMessage("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(QuoteForMessage("a\\b"), "\"a\\\\b\"");
  EXPECT_EQ(QuoteForMessage("x\ny"), "\"x\\ny\"");
  EXPECT_EQ(QuoteForMessage("\x01\x02\xff"), "\"\\x01\\x02\\xff\"");
  EXPECT_EQ(QuoteForMessage(std::string(50, 'z')), "\"" + std::string(40, 'z') + "...\"");  // default 40
}

// An address and a code are written as they are read: every value round-trips
// through its text, the text has its fixed width, and only the low bits count.
TEST(IdentityText, ModeSAndMode3ARoundTrip) {
  EXPECT_EQ(FormatModeSAddress(0x3C4A5B), "3C4A5B");
  EXPECT_EQ(FormatModeSAddress(0xA), "00000A");
  EXPECT_EQ(FormatModeSAddress(0x1FFFFFF), "FFFFFF");
  EXPECT_EQ(FormatMode3ACode(01234), "1234");
  EXPECT_EQ(FormatMode3ACode(07), "0007");
  for (std::uint32_t a = 0; a <= 0xFFFFFFu; a += 0x10F1) {
    std::uint32_t back = 0;
    ASSERT_TRUE(ParseModeSAddress(FormatModeSAddress(a), &back));
    EXPECT_EQ(back, a);
  }
  for (std::uint16_t c = 0; c <= 07777; ++c) {
    std::uint16_t back = 0;
    ASSERT_TRUE(ParseMode3ACode(FormatMode3ACode(c), &back));
    EXPECT_EQ(back, c);
  }
}

}  // namespace
}  // namespace ssrbias::io
