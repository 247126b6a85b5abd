// Pass-through (every data block that is not CAT048, whole, in its place,
// A/B copies dropped once) and the raw framing's run search (a damaged start
// skipped and reported, any category, no run: refused).
#include "asterix_test_util.hpp"

#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ssrbias::io::asterix {
namespace {

using testing::Block;
using testing::Bytes;
using testing::Concat;
using testing::Encode048;
using testing::Join;
using testing::Plot048;
using testing::ReadBytes;

Bytes Plots048(double tod, int n) {
  Bytes recs;
  for (int k = 0; k < n; ++k) {
    const Bytes r = Encode048(Plot048(tod + 0.01 * k, 0x400000U + k, 50000.0 + 1000.0 * k, 10.0 * k));
    recs.insert(recs.end(), r.begin(), r.end());
  }
  Bytes b;
  EXPECT_TRUE(AppendDataBlock(48, recs, &b));
  return b;
}

Bytes NorthMarker(double tod) {
  const auto t = static_cast<std::uint32_t>(tod * 128.0);
  return Block(34, {0xE0, 25, 11, 0x01, static_cast<std::uint8_t>(t >> 16), static_cast<std::uint8_t>(t >> 8),
                    static_cast<std::uint8_t>(t)});
}

/// n seconds of one radar: a north marker, a CAT001 plot (passed through
/// whole, its bytes unique per second), 3 CAT048 plots.
std::vector<Bytes> Seconds(int n) {
  std::vector<Bytes> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(NorthMarker(36000.0 + i));
    out.push_back(Block(1, {0xE0, 25, 11, 0x20, 0x11, static_cast<std::uint8_t>(i), 0x40, 0x00}));
    out.push_back(Plots048(36000.0 + i + 0.5, 3));
  }
  return out;
}

TEST(AsterixPassThrough, DecoderHandsEveryOtherBlockOverWholeBeforeItsRecords) {
  const Bytes marker = NorthMarker(36000.0), foreign = Block(240, {1, 2, 3, 4}), plots = Plots048(36000.5, 2);
  BlockDecoder d("test");
  d.SetPassBlocks(true);
  const Bytes frame = Concat({marker, foreign, plots});
  d.Reset(frame, 100);
  Record r;
  std::vector<std::pair<bool, int>> seen;
  while (d.Next(&r)) {
    seen.emplace_back(r.whole_block, static_cast<int>(r.category));
    if (r.whole_block) {
      EXPECT_EQ(Bytes(r.bytes.begin(), r.bytes.end()), static_cast<int>(r.category) == 34 ? marker : foreign);
      EXPECT_EQ(r.offset, static_cast<int>(r.category) == 34 ? 100U : 100U + marker.size());
      EXPECT_FALSE(r.time_of_day_s().has_value());
    }
  }
  // The CAT034 block, its record; the CAT240 block (not decoded); the CAT048 records, never whole.
  const std::vector<std::pair<bool, int>> want = {{true, 34}, {false, 34}, {true, 240}, {false, 48}, {false, 48}};
  EXPECT_EQ(seen, want);
}

TEST(AsterixPassThrough, ReaderPassesEachBlockOnceAndDropsAByteIdenticalCopy) {
  std::vector<Bytes> blocks = Seconds(20);
  blocks.insert(blocks.begin() + 31, blocks[30]);  // the A/B copy of a north marker
  blocks.insert(blocks.begin() + 33, blocks[32]);  // ... and of a CAT001 block
  ReaderOptions o;
  o.pass_blocks = true;
  Reader reader(Join(blocks), "test", o);
  std::vector<Bytes> passed;
  Record r;
  int plots = 0;
  while (reader.Next(&r)) {
    if (r.whole_block) passed.emplace_back(r.bytes.begin(), r.bytes.end());
    plots += !r.whole_block && r.category == Category::kCat048;
  }
  std::vector<Bytes> want;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i][0] != 48 && i != 31 && i != 33) want.push_back(blocks[i]);
  }
  EXPECT_EQ(passed, want);
  EXPECT_EQ(plots, 60);
  EXPECT_EQ(reader.stats().blocks_passed, 40U);
  EXPECT_EQ(reader.stats().duplicate_blocks, 2U);
}

TEST(AsterixPassThrough, OutputStreamSendsThePendingBlockFirstThenThePassedOneUnchanged) {
  std::vector<Bytes> sent;
  OutputStream out({}, DataSource{7, 9}, [&sent](std::span<const std::uint8_t> b) { sent.emplace_back(b.begin(), b.end()); });
  const Bytes rec = Encode048(Plot048(36000.0, 0x400001U, 50000.0, 10.0));
  const Bytes marker = NorthMarker(36000.0);
  out.CopyRecord(rec);
  out.PassBlock(marker);
  out.CopyRecord(rec);
  out.Flush();
  ASSERT_EQ(sent.size(), 3U);
  EXPECT_EQ(sent[0][0], 48);
  EXPECT_EQ(sent[1], marker);
  EXPECT_EQ(sent[2][0], 48);
  EXPECT_EQ(out.stats().passed, 1U);
  EXPECT_EQ(out.stats().passed_by_category[34], 1U);
  EXPECT_EQ(FormatByCategory(out.stats().passed_by_category), "34:1");
}

TEST(AsterixFraming, ForeignBytesInFrontAreSkippedAndReportedAtByteZero) {
  const Bytes clean = Join(Seconds(10));
  const Bytes file = Concat({Bytes{0x12, 0x34, 0x56, 0x00, 0x07, 0xAB, 0xCD}, clean});
  EXPECT_EQ(FirstBlockRun(file), 7U);
  const auto all = ReadBytes(file);
  const auto ref = ReadBytes(clean);
  EXPECT_EQ(all.framing, Framing::kRaw);
  EXPECT_EQ(all.decode.bytes_skipped_at_start, 7U);
  EXPECT_EQ(all.records.size(), ref.records.size());
  ASSERT_FALSE(all.issues.empty());
  EXPECT_EQ(all.issues.front().offset, 0U);
  EXPECT_NE(all.issues.front().message.find("byte 0: 7 byte(s) before the first run of data blocks (byte 7) skipped"),
            std::string::npos);
}

TEST(AsterixFraming, ABadLengthInTheFirstBlockSkipsThatBlockOnly) {
  std::vector<Bytes> blocks = Seconds(10);
  std::swap(blocks[0], blocks[2]);  // a CAT048 block first
  Bytes file = Join(blocks);
  file[1] = 0xFF;  // LEN 0xFF.. : past the end
  EXPECT_EQ(FirstBlockRun(file), blocks[0].size());
  file[1] = 0x00;
  file[2] = 0x40;  // LEN 64: inside the file, lands mid-block
  EXPECT_EQ(FirstBlockRun(file), blocks[0].size());
  const auto all = ReadBytes(file);
  EXPECT_EQ(all.decode.bytes_skipped_at_start, blocks[0].size());
  EXPECT_EQ(all.decode.records_by_category[48], 27U);  // 30 plots but the first block's 3
}

TEST(AsterixFraming, ALenPastTheEndFurtherOnResumesAtTheNextRun) {
  std::vector<Bytes> blocks = Seconds(20);
  std::size_t at = 0;
  for (int i = 0; i < 30; ++i) at += blocks[static_cast<std::size_t>(i)].size();
  ASSERT_EQ(blocks[30][0], 34);
  Bytes file = Join(blocks);
  file[at + 1] = 0xFF;  // the north marker's LEN runs past the end of the file
  const auto all = ReadBytes(file);
  EXPECT_EQ(all.decode.records_by_category[48], 60U);  // every plot: the decoder does not give up the rest
  EXPECT_EQ(all.decode.records_by_category[34], 19U);  // the damaged marker's record only lost
  EXPECT_EQ(all.decode.count(Error::kBlockLengthPastEnd), 1U);
  bool resumed = false;
  for (const Issue& i : all.issues) {
    resumed |= i.offset == at && i.message.find("reading resumes at the next run of data blocks (byte " +
                                                std::to_string(at + blocks[30].size()) + ")") != std::string::npos;
  }
  EXPECT_TRUE(resumed);
}

TEST(AsterixFraming, CategoriesNotDecodedHereAreARecordingToo) {
  std::vector<Bytes> blocks;
  for (int i = 0; i < 40; ++i) {
    blocks.push_back(Block(i % 8 == 0 ? 2 : 8, {0xF0, 25, 11, 0x20, static_cast<std::uint8_t>(i), 0x11}));
  }
  const Bytes file = Join(blocks);
  EXPECT_EQ(DetectFraming(file), Framing::kRaw);
  EXPECT_EQ(FirstBlockRun(file), 0U);
  const auto all = ReadBytes(file);
  EXPECT_EQ(all.decode.blocks_skipped_by_category[8], 35U);
  EXPECT_EQ(all.decode.blocks_skipped_by_category[2], 5U);
  EXPECT_EQ(all.decode.total_errors(), 0U);
}

TEST(AsterixFraming, BytesWithoutARunAreRefused) {
  std::mt19937 rng(20260101);
  for (int trial = 0; trial < 20; ++trial) {
    Bytes junk(65536);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(FirstBlockRun(junk), junk.size()) << "trial " << trial;
    EXPECT_THROW(Reader(junk, "junk"), IoError);
  }
}

}  // namespace
}  // namespace ssrbias::io::asterix
