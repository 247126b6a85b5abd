// Plot and track CSV readers: column order, comments, identities, every kind
// of bad line (counted, with a file:line message), fatal header errors, chunk
// boundaries, over-long lines and random garbage; the data-line loop the
// plot, track and ADS-B readers share.
#include "ssrbias/io/csv_reader.hpp"

#include "ssrbias/io/adsb_csv.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

NetworkOptions TwoRadars() {
  NetworkOptions n;
  n.radars.resize(2);
  n.radars[0].id = "R1";
  n.radars[1].id = "R2";
  n.radars[1].x_m = 150000;
  return n;
}

struct ReadAll {
  std::vector<PlotRecord> records;  // text views are not kept valid: compare plots only
  std::vector<LineIssue> issues;
  ReadStats stats;
};

ReadAll Read(PlotCsvReader& reader) {
  ReadAll out;
  reader.SetIssueCallback([&](const LineIssue& i) { out.issues.push_back(i); });
  PlotRecord r;
  while (reader.Next(&r)) {
    r.text = {};
    out.records.push_back(r);
  }
  out.stats = reader.stats();
  return out;
}

ReadAll ReadText(const std::string& text, AircraftRegistry* registry = nullptr) {
  AircraftRegistry local;
  PlotCsvReader reader(CsvLineSource::FromText(text, "plots.csv"), TwoRadars(), registry ? registry : &local);
  return Read(reader);
}

std::string ErrorOf(const std::string& text) {
  AircraftRegistry registry;
  try {
    PlotCsvReader reader(CsvLineSource::FromText(text, "plots.csv"), TwoRadars(), &registry);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("ssrbias_csv_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

TEST(PlotCsv, ColumnOrderIsFreeAndUnknownColumnsAreIgnored) {
  const ReadAll a = ReadText(
      "azimuth_deg,quality,radar,time_s,range_m\n"
      "90,good,R2,10.5,12000\n"
      "0,bad,R1,11,0\n");
  ASSERT_EQ(a.records.size(), 2u);
  EXPECT_TRUE(a.issues.empty());
  const Plot& p = a.records[0].plot;
  EXPECT_EQ(p.time_s, 10.5);
  EXPECT_EQ(p.radar, 1);
  EXPECT_EQ(p.range_m, 12000.0);
  EXPECT_DOUBLE_EQ(p.azimuth_rad, kPi / 2);  // degrees in the file, radians inside
  EXPECT_EQ(p.aircraft, kNoAircraft);
  EXPECT_TRUE(std::isnan(p.flight_level));
  EXPECT_EQ(p.seq, 0u);
  EXPECT_EQ(a.records[1].plot.seq, 1u);
  EXPECT_EQ(a.records[1].plot.radar, 0);
  EXPECT_EQ(a.records[0].line, 2u);
  EXPECT_EQ(a.records[1].line, 3u);
}

TEST(PlotCsv, KeepsTheTextOfEachColumn) {
  AircraftRegistry registry;
  PlotCsvReader reader(CsvLineSource::FromText("radar,time_s,range_m,azimuth_deg,flight_level\nR1, 1.50 ,2e4,45,350\n",
                                               "plots.csv"),
                       TwoRadars(), &registry);
  EXPECT_TRUE(reader.has_column(PlotColumn::kFlightLevel));
  EXPECT_FALSE(reader.has_column(PlotColumn::kTrackId));
  PlotRecord r;
  ASSERT_TRUE(reader.Next(&r));
  EXPECT_EQ(r.text[static_cast<int>(PlotColumn::kTime)], "1.50");  // trimmed, not reformatted
  EXPECT_EQ(r.text[static_cast<int>(PlotColumn::kRange)], "2e4");
  EXPECT_EQ(r.text[static_cast<int>(PlotColumn::kTrackId)], "");
  EXPECT_EQ(r.plot.flight_level, 350.0);
  EXPECT_FALSE(reader.Next(&r));
}

TEST(PlotCsv, CommentsBlankLinesCrlfBomAndMissingFinalNewline) {
  const ReadAll a = ReadText(
      "\xEF\xBB\xBF# recorded 2024-06-11\r\n"
      "\r\n"
      "time_s,radar,range_m,azimuth_deg\r\n"
      "   # indented comment\r\n"
      "1,R1,100,10\r\n"
      "\t\r\n"
      "2,R2,200,20");  // no newline at the end
  ASSERT_EQ(a.records.size(), 2u);
  EXPECT_TRUE(a.issues.empty());
  EXPECT_EQ(a.records[0].line, 5u);
  EXPECT_EQ(a.records[1].line, 7u);
  EXPECT_EQ(a.records[1].plot.range_m, 200.0);
  EXPECT_EQ(a.stats.data_lines, 2u);
}

TEST(PlotCsv, WhitespaceAroundFieldsAndPlusSign) {
  const ReadAll a = ReadText("time_s , radar , range_m , azimuth_deg\n 1 , R1 , +100 , 10 \n");
  ASSERT_EQ(a.records.size(), 1u);
  EXPECT_EQ(a.records[0].plot.range_m, 100.0);
}

TEST(PlotCsv, QuotedFieldsLoseTheirQuotes) {
  const ReadAll a = ReadText("\"time_s\",\"radar\",range_m,azimuth_deg\n1,\"R2\", \"100\" ,10\n1,\"R1,R2\",100,10\n");
  ASSERT_EQ(a.records.size(), 1u);
  EXPECT_EQ(a.records[0].plot.radar, 1);
  EXPECT_EQ(a.records[0].plot.range_m, 100.0);
  ASSERT_EQ(a.issues.size(), 1u);
  EXPECT_EQ(a.issues[0].message, "plots.csv:3: expected 4 fields, found 5");
}

TEST(PlotCsv, AzimuthJustBelow360StaysBelowTwoPi) {
  const ReadAll a = ReadText("time_s,radar,range_m,azimuth_deg\n1,R1,100,359.9999999999999\n");
  ASSERT_EQ(a.records.size(), 1u);
  EXPECT_LT(a.records[0].plot.azimuth_rad, 2 * kPi);
  EXPECT_GE(a.records[0].plot.azimuth_rad, 0.0);
}

TEST(PlotCsv, IdentityPrecedenceTrackThenModeSThenMode3A) {
  AircraftRegistry registry;
  const ReadAll a = ReadText(
      "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a\n"
      "1,R1,100,10,T1,4CA2F1,7421\n"   // track wins
      "2,R1,100,10,,4ca2f1,7421\n"     // mode S (case-insensitive hex)
      "3,R1,100,10,,4CA2F1,\n"
      "4,R1,100,10,,,7421\n"           // mode 3/A
      "5,R1,100,10,,,\n"               // none: not paired
      "6,R2,100,10,T1,,\n",
      &registry);
  ASSERT_EQ(a.records.size(), 6u);
  EXPECT_EQ(registry.Name(a.records[0].plot.aircraft), "track:T1");
  EXPECT_EQ(registry.Name(a.records[1].plot.aircraft), "mode_s:4CA2F1");
  EXPECT_EQ(a.records[1].plot.aircraft, a.records[2].plot.aircraft);
  EXPECT_EQ(registry.Name(a.records[3].plot.aircraft), "mode_3a:7421");
  EXPECT_EQ(a.records[4].plot.aircraft, kNoAircraft);
  EXPECT_EQ(a.records[5].plot.aircraft, a.records[0].plot.aircraft);
  EXPECT_EQ(registry.size(), 3u);
  // The identity check's columns beside the identity (core Plot).
  const IdentityKind kinds[6] = {IdentityKind::kTrack, IdentityKind::kModeS, IdentityKind::kModeS,
                                 IdentityKind::kMode3A, IdentityKind::kNone, IdentityKind::kTrack};
  const std::uint32_t addresses[6] = {0x4CA2F1, 0x4CA2F1, 0x4CA2F1, 0, 0, 0};
  const std::uint16_t codes[6] = {07421, 07421, kNoMode3A, 07421, kNoMode3A, kNoMode3A};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(a.records[i].plot.identity_kind, kinds[i]) << i;
    EXPECT_EQ(a.records[i].plot.mode_s, addresses[i]) << i;
    EXPECT_EQ(a.records[i].plot.mode_3a, codes[i]) << i;
  }
}

// ---- every kind of bad line --------------------------------------------------

struct BadLine {
  const char* name;
  const char* line;  // data line under kFullHeader
  LineError reason;
  const char* message;  // expected, after "plots.csv:3: "
};

constexpr const char* kFullHeader = "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level";
constexpr const char* kGood = "1,R1,100,10,T1,4CA2F1,7421,350";

class PlotCsvBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(PlotCsvBadLine, IsSkippedCountedAndReportedWithFileAndLine) {
  const BadLine& b = GetParam();
  const ReadAll a = ReadText(std::string(kFullHeader) + "\n" + kGood + "\n" + b.line + "\n" + kGood + "\n");
  EXPECT_EQ(a.records.size(), 2u) << "the good lines around it are read";
  EXPECT_EQ(a.stats.data_lines, 3u);
  EXPECT_EQ(a.stats.total_skipped(), 1u);
  EXPECT_EQ(a.stats.count(b.reason), 1u);
  ASSERT_EQ(a.issues.size(), 1u);
  EXPECT_EQ(a.issues[0].line, 3u);
  EXPECT_EQ(a.issues[0].file, "plots.csv");
  EXPECT_STREQ(a.issues[0].reason, ToString(b.reason));
  EXPECT_EQ(a.issues[0].message, std::string("plots.csv:3: ") + b.message);
}

const BadLine kBadLines[] = {
    {"too_few_fields", "1,R1,100", LineError::kMalformed, "expected 8 fields, found 3"},
    {"too_many_fields", "1,R1,100,10,T1,4CA2F1,7421,350,9", LineError::kMalformed, "expected 8 fields, found 9"},
    {"time_not_number", "noon,R1,100,10,T1,4CA2F1,7421,350", LineError::kMalformed, "time_s \"noon\" is not a number"},
    {"range_trailing_garbage", "1,R1,100m,10,T1,4CA2F1,7421,350", LineError::kMalformed, "range_m \"100m\" is not a number"},
    {"azimuth_empty", "1,R1,100,,T1,4CA2F1,7421,350", LineError::kMalformed, "azimuth_deg \"\" is not a number"},
    {"double_sign", "1,R1,+-100,10,T1,4CA2F1,7421,350", LineError::kMalformed, "range_m \"+-100\" is not a number"},
    {"hex_number", "0x10,R1,100,10,T1,4CA2F1,7421,350", LineError::kMalformed, "time_s \"0x10\" is not a number"},
    {"flight_level_text", "1,R1,100,10,T1,4CA2F1,7421,FL350", LineError::kMalformed, "flight_level \"FL350\" is not a number"},
    {"time_nan", "nan,R1,100,10,T1,4CA2F1,7421,350", LineError::kNotFinite, "time_s \"nan\" is not finite"},
    {"range_inf", "1,R1,inf,10,T1,4CA2F1,7421,350", LineError::kNotFinite, "range_m \"inf\" is not finite"},
    {"azimuth_minus_inf", "1,R1,100,-inf,T1,4CA2F1,7421,350", LineError::kNotFinite, "azimuth_deg \"-inf\" is not finite"},
    {"range_overflow", "1,R1,1e400,10,T1,4CA2F1,7421,350", LineError::kNotFinite, "range_m \"1e400\" is not finite"},
    {"flight_level_nan", "1,R1,100,10,T1,4CA2F1,7421,NaN", LineError::kNotFinite, "flight_level \"NaN\" is not finite"},
    {"unknown_radar", "1,R9,100,10,T1,4CA2F1,7421,350", LineError::kUnknownRadar, "unknown radar \"R9\""},
    {"empty_radar", "1,,100,10,T1,4CA2F1,7421,350", LineError::kUnknownRadar, "unknown radar \"\""},
    {"radar_case", "1,r1,100,10,T1,4CA2F1,7421,350", LineError::kUnknownRadar, "unknown radar \"r1\""},
    {"negative_range", "1,R1,-0.5,10,T1,4CA2F1,7421,350", LineError::kNegativeRange, "range_m -0.5 is negative"},
    {"azimuth_360", "1,R1,100,360,T1,4CA2F1,7421,350", LineError::kAzimuthOutOfRange, "azimuth_deg 360 is outside [0, 360)"},
    {"azimuth_negative", "1,R1,100,-0.1,T1,4CA2F1,7421,350", LineError::kAzimuthOutOfRange, "azimuth_deg -0.1 is outside [0, 360)"},
    {"mode_s_short", "1,R1,100,10,T1,4CA2F,7421,350", LineError::kBadModeS, "mode_s \"4CA2F\" is not 6 hex digits"},
    {"mode_s_not_hex", "1,R1,100,10,T1,4CA2FG,7421,350", LineError::kBadModeS, "mode_s \"4CA2FG\" is not 6 hex digits"},
    {"mode_3a_not_octal", "1,R1,100,10,T1,4CA2F1,7428,350", LineError::kBadMode3A, "mode_3a \"7428\" is not 4 octal digits"},
    {"mode_3a_short", "1,R1,100,10,T1,4CA2F1,742,350", LineError::kBadMode3A, "mode_3a \"742\" is not 4 octal digits"},
    {"terminal_escape_radar", "1,R\x1b[2J,100,10,T1,4CA2F1,7421,350", LineError::kUnknownRadar,
     "unknown radar \"R\\x1b[2J\""},
    {"tab_in_mode_s", "1,R1,100,10,T1,4C\tA2F,7421,350", LineError::kBadModeS, "mode_s \"4C\\tA2F\" is not 6 hex digits"},
    {"binary_garbage", "\x01\x02\xff,R1,100,10,T1,4CA2F1,7421,350", LineError::kMalformed,
     "time_s \"\\x01\\x02\\xff\" is not a number"},
};

INSTANTIATE_TEST_SUITE_P(Every, PlotCsvBadLine, ::testing::ValuesIn(kBadLines),
                         [](const ::testing::TestParamInfo<BadLine>& p) { return p.param.name; });

TEST(PlotCsv, ALongGarbageValueIsCutInTheMessage) {
  const ReadAll a = ReadText("time_s,radar,range_m,azimuth_deg\n1," + std::string(500, 'X') + ",100,10\n");
  ASSERT_EQ(a.issues.size(), 1u);
  EXPECT_LT(a.issues[0].message.size(), 100u);
  EXPECT_NE(a.issues[0].message.find("...\""), std::string::npos);
}

TEST(PlotCsv, WithoutACallbackBadLinesAreStillCounted) {
  AircraftRegistry registry;
  PlotCsvReader reader(CsvLineSource::FromText("time_s,radar,range_m,azimuth_deg\n1,R9,1,1\n2,R1,1,1\n", "p.csv"),
                       TwoRadars(), &registry);
  PlotRecord r;
  ASSERT_TRUE(reader.Next(&r));
  EXPECT_EQ(r.plot.time_s, 2.0);
  EXPECT_EQ(reader.stats().count(LineError::kUnknownRadar), 1u);
}

TEST(PlotCsv, OverLongLineIsSkippedAndTheLineCountStaysRight) {
  for (const bool from_file : {false, true}) {
    const std::string text = "time_s,radar,range_m,azimuth_deg\n1,R1,100,10\n" +
                             std::string(3 * CsvLineSource::kMaxLineBytes, '7') + "\n" +  // line 3
                             std::string(CsvLineSource::kMaxLineBytes + 10, 'x') +        // line 4, ends the file
                             "\n2,R2,200,20\n";                                            // line 5
    TempDir dir;
    AircraftRegistry registry;
    PlotCsvReader reader(from_file ? CsvLineSource::OpenFile(dir.Write("long.csv", text))
                                   : CsvLineSource::FromText(text, "long.csv"),
                         TwoRadars(), &registry);
    const ReadAll a = Read(reader);
    ASSERT_EQ(a.records.size(), 2u) << from_file;
    EXPECT_EQ(a.records[1].line, 5u);
    EXPECT_EQ(a.stats.count(LineError::kMalformed), 2u);
    ASSERT_EQ(a.issues.size(), 2u);
    EXPECT_EQ(a.issues[0].line, 3u);
    EXPECT_EQ(a.issues[1].line, 4u);
    EXPECT_NE(a.issues[0].message.find("line longer than 65536 bytes"), std::string::npos);
  }
}

TEST(PlotCsv, BinaryFileWithoutNewlinesDoesNotStall) {
  std::string text = "time_s,radar,range_m,azimuth_deg\n";
  std::mt19937 rng(7);
  for (int i = 0; i < 3 * (1 << 20); ++i) {
    char c = static_cast<char>(rng());
    if (c == '\n') c = ' ';
    text += c;
  }
  TempDir dir;
  AircraftRegistry registry;
  PlotCsvReader reader(CsvLineSource::OpenFile(dir.Write("bin.csv", text)), TwoRadars(), &registry);
  const ReadAll a = Read(reader);
  EXPECT_TRUE(a.records.empty());
  EXPECT_EQ(a.stats.count(LineError::kMalformed), 1u);  // one 3 MiB "line", reported once
  EXPECT_EQ(reader.bytes_consumed(), text.size());
}

// ---- fatal: the file cannot be used ---------------------------------------------

TEST(PlotCsv, MissingRequiredColumnIsFatal) {
  EXPECT_EQ(ErrorOf("# c\ntime_s,radar,range_m\n1,R1,100\n"), "plots.csv:2: missing required column \"azimuth_deg\"");
  EXPECT_EQ(ErrorOf("time,radar,range_m,azimuth_deg\n"), "plots.csv:1: missing required column \"time_s\"");
  EXPECT_EQ(ErrorOf("1,R1,100,10\n"), "plots.csv:1: missing required column \"time_s\"");  // no header row
}

TEST(PlotCsv, EmptyFileOrOnlyCommentsIsFatal) {
  EXPECT_EQ(ErrorOf(""), "plots.csv: no header row (empty plot file)");
  EXPECT_EQ(ErrorOf("# nothing\n\n"), "plots.csv: no header row (empty plot file)");
}

TEST(PlotCsv, DuplicateColumnIsFatal) {
  EXPECT_EQ(ErrorOf("time_s,radar,range_m,azimuth_deg,range_m\n"), "plots.csv:1: duplicate column \"range_m\"");
}

TEST(PlotCsv, HeaderOnlyGivesNoPlots) {
  const ReadAll a = ReadText("time_s,radar,range_m,azimuth_deg\n");
  EXPECT_TRUE(a.records.empty());
  EXPECT_EQ(a.stats.data_lines, 0u);
}

TEST(PlotCsv, UnreadableFileIsFatal) {
  try {
    (void)CsvLineSource::OpenFile("/nonexistent/plots.csv");
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/plots.csv: cannot open: No such file or directory");
  }
  try {
    (void)CsvLineSource::OpenFile("/tmp");
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "/tmp: cannot open: is a directory");
  }
}

// ---- chunking: a file much larger than a chunk reads exactly like the text ----

TEST(PlotCsv, FileAcrossManyChunksEqualsTheText) {
  std::string text = "time_s,radar,range_m,azimuth_deg,track_id\n";
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(0, 1);
  int n = 0;
  while (text.size() < 3 * CsvLineSource::kChunkBytes + 12345) {
    char line[128];
    std::snprintf(line, sizeof line, "%.6f,R%d,%.3f,%.9f,T%d\n", n * 0.01, 1 + n % 2, 1000 + 3e5 * U(rng),
                  360 * U(rng), n % 97);
    text += line;
    if (n % 1000 == 0) text += "# comment\n\n";
    ++n;
  }
  TempDir dir;
  AircraftRegistry r1;
  AircraftRegistry r2;
  PlotCsvReader from_file(CsvLineSource::OpenFile(dir.Write("big.csv", text)), TwoRadars(), &r1);
  PlotCsvReader from_text(CsvLineSource::FromText(text, "big.csv"), TwoRadars(), &r2);
  const ReadAll a = Read(from_file);
  const ReadAll b = Read(from_text);
  ASSERT_EQ(a.records.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(b.records.size(), a.records.size());
  EXPECT_TRUE(a.issues.empty());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    ASSERT_EQ(a.records[i].plot.time_s, b.records[i].plot.time_s) << i;
    ASSERT_EQ(a.records[i].plot.range_m, b.records[i].plot.range_m) << i;
    ASSERT_EQ(a.records[i].plot.azimuth_rad, b.records[i].plot.azimuth_rad) << i;
    ASSERT_EQ(a.records[i].plot.aircraft, b.records[i].plot.aircraft) << i;
    ASSERT_EQ(a.records[i].line, b.records[i].line) << i;
  }
  EXPECT_EQ(from_file.bytes_consumed(), text.size());
  EXPECT_EQ(from_file.size_bytes(), text.size());
}

// ---- fuzz-ish: garbage never crashes and every line is accounted for ----------

TEST(PlotCsv, RandomGarbageIsAccountedFor) {
  std::mt19937 rng(1234);
  const char* pieces[] = {"1", "R1", "R2", "R9", "-", "nan", "inf", "1e400", "", " ", ",", "360", "4CA2F1",
                          "7421", "0x1", "\"", "\xff", "\t", "#", "12.5e-3", "+", ".", "e5", "99999999999999999999"};
  std::string text = std::string(kFullHeader) + "\n";
  int expected_good = 0;
  int data_lines = 0;
  for (int i = 0; i < 20000; ++i) {
    if (rng() % 4 == 0) {
      text += kGood;
      ++expected_good;
    } else {
      const int n = static_cast<int>(rng() % 12);
      for (int k = 0; k < n; ++k) text += pieces[rng() % std::size(pieces)];
      if (n > 0 && text.back() == '\r') text += 'x';
    }
    // Count what the reader will see as a data line: not blank, not a comment.
    const std::size_t start = text.rfind('\n') + 1;
    std::string_view line(text.data() + start, text.size() - start);
    std::size_t b = line.find_first_not_of(" \t\r");
    if (b != std::string_view::npos && line[b] != '#') ++data_lines;
    text += '\n';
  }
  const ReadAll a = ReadText(text);
  EXPECT_EQ(a.stats.data_lines, static_cast<std::uint64_t>(data_lines));
  EXPECT_EQ(a.stats.records + a.stats.total_skipped(), a.stats.data_lines);
  EXPECT_EQ(a.issues.size(), a.stats.total_skipped());
  EXPECT_GE(a.records.size(), static_cast<std::size_t>(expected_good));
  for (const PlotRecord& r : a.records) {
    EXPECT_TRUE(std::isfinite(r.plot.time_s) && std::isfinite(r.plot.range_m) && r.plot.range_m >= 0);
    EXPECT_TRUE(r.plot.azimuth_rad >= 0 && r.plot.azimuth_rad < 2 * kPi);
    EXPECT_TRUE(r.plot.radar == 0 || r.plot.radar == 1);
  }
}

// ---- tracks ---------------------------------------------------------------------

// Every track of a track file's text, with the reader's messages and counts.
struct TrackRead {
  std::vector<TrackState> tracks;
  std::vector<std::string> messages;
  ReadStats stats;
};
TrackRead ReadTrackText(const std::string& text, AircraftRegistry* registry) {
  TrackRead out;
  TrackCsvReader reader(CsvLineSource::FromText(text, "tracks.csv"), registry);
  reader.SetIssueCallback([&](const LineIssue& i) { out.messages.push_back(i.message); });
  TrackRecord t;
  while (reader.Next(&t)) out.tracks.push_back(t.track);
  out.stats = reader.stats();
  return out;
}

TEST(TrackCsv, ReadsTracksWithTheSameIdentitiesAsPlots) {
  AircraftRegistry registry;
  const ReadAll plots = ReadText("time_s,radar,range_m,azimuth_deg,track_id\n1,R1,100,10,T7\n", &registry);
  TrackCsvReader reader(CsvLineSource::FromText("# tracker\ny_m,vy_mps,track_id,time_s,vx_mps,mode_s\n"
                                                "5,-2.5,T7,0.5,200,4CA2F1\n"
                                                "5,1,T8,1.5,3,\n",
                                                "tracks.csv"),
                        &registry);
  TrackRecord t;
  ASSERT_TRUE(reader.Next(&t));
  EXPECT_EQ(t.track.time_s, 0.5);
  EXPECT_EQ(t.track.vx_mps, 200.0);
  EXPECT_EQ(t.track.vy_mps, -2.5);
  EXPECT_EQ(t.track.aircraft, plots.records[0].plot.aircraft);
  EXPECT_EQ(t.line, 3u);
  // The address the tracker gives the track (its link to address-only plots).
  EXPECT_EQ(t.track.mode_s, 0x4CA2F1U);
  EXPECT_EQ(t.track.mode_3a, kNoMode3A);
  ASSERT_TRUE(reader.Next(&t));
  EXPECT_EQ(registry.Name(t.track.aircraft), "track:T8");
  EXPECT_EQ(t.track.mode_s, 0U);
  EXPECT_FALSE(reader.Next(&t));
}

TEST(TrackCsv, AddressAndCodeAreReadAndCheckedAsAPlotsAre) {
  AircraftRegistry registry;
  const TrackRead r = ReadTrackText("time_s,track_id,mode_s,mode_3a,vx_mps,vy_mps\n"
                                    "1,T1,4ca2f1,7421,1,1\n"  // 2 good (hex in either case)
                                    "2,T1,4CA2F,,1,1\n"      // 3 not 6 hex digits
                                    "3,T1,,7481,1,1\n"       // 4 not octal
                                    "4,T2,,0123,1,1\n",      // 5 good, code only
                                    &registry);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(registry.Name(r.tracks[0].aircraft), "track:T1");
  EXPECT_EQ(r.tracks[0].mode_s, 0x4CA2F1U);
  EXPECT_EQ(r.tracks[0].mode_3a, 07421);
  EXPECT_EQ(registry.Name(r.tracks[1].aircraft), "track:T2");
  EXPECT_EQ(r.tracks[1].mode_s, 0U);
  EXPECT_EQ(r.tracks[1].mode_3a, 0123);
  EXPECT_EQ(r.stats.count(LineError::kBadModeS), 1u);
  EXPECT_EQ(r.stats.count(LineError::kBadMode3A), 1u);
  ASSERT_EQ(r.messages.size(), 2u);
  EXPECT_EQ(r.messages[0], "tracks.csv:3: mode_s \"4CA2F\" is not 6 hex digits");
  EXPECT_EQ(r.messages[1], "tracks.csv:4: mode_3a \"7481\" is not 4 octal digits");
}

TEST(TrackCsv, BadLinesAreSkippedAndCounted) {
  AircraftRegistry registry;
  const TrackRead r = ReadTrackText("time_s,track_id,vx_mps,vy_mps\n"
                                    "1,T1,nan,0\n"     // 2 not finite
                                    "1,,1,1\n"         // 3 no track id
                                    "x,T1,1,1\n"       // 4 malformed
                                    "1,T1,1\n"         // 5 malformed
                                    "2,T1,1,1e999\n"   // 6 not finite
                                    "3,T1,10,20\n",    // 7 good
                                    &registry);
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].time_s, 3.0);
  EXPECT_EQ(r.stats.count(LineError::kNotFinite), 2u);
  EXPECT_EQ(r.stats.count(LineError::kMissingTrackId), 1u);
  EXPECT_EQ(r.stats.count(LineError::kMalformed), 2u);
  ASSERT_EQ(r.messages.size(), 5u);
  EXPECT_EQ(r.messages[0], "tracks.csv:2: vx_mps \"nan\" is not finite");
  EXPECT_EQ(r.messages[1], "tracks.csv:3: empty track_id");
  EXPECT_EQ(r.messages[3], "tracks.csv:5: expected 4 fields, found 3");
}

TEST(TrackCsv, MissingRequiredColumnIsFatal) {
  AircraftRegistry registry;
  try {
    TrackCsvReader reader(CsvLineSource::FromText("time_s,track_id,vx_mps\n", "tracks.csv"), &registry);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "tracks.csv:1: missing required column \"vy_mps\"");
  }
  try {
    TrackCsvReader reader(CsvLineSource::FromText("", "tracks.csv"), &registry);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "tracks.csv: no header row (empty track file)");
  }
}

// ---- the shared data-line loop ---------------------------------------------------

// What a reader saw of a file: its counts and messages, and the line of each
// record it delivered.
struct LoopRead {
  ReadStats stats;
  std::vector<LineIssue> issues;
  std::vector<std::uint64_t> lines;
};

template <class Reader, class Record>
LoopRead ReadLoop(Reader& reader) {
  LoopRead out;
  reader.SetIssueCallback([&](const LineIssue& i) { out.issues.push_back(i); });
  Record r;
  while (reader.Next(&r)) out.lines.push_back(r.line);
  out.stats = reader.stats();
  return out;
}

// The plot, track and ADS-B readers walk their files with one loop: the same
// comment, blank, over-long and bad lines around the same good ones give each
// the same counts, the same lines and the same messages (the file name aside).
TEST(CsvReaders, ShareOneDataLineLoop) {
  const std::string too_long(CsvLineSource::kMaxLineBytes + 1, '7');
  auto file = [&](const std::string& header, const std::string& good, const std::string& bad) {
    return "# comment\n" + header + "\n\n" + good + "\n" + too_long + "\n# another\n" + bad + "\n" + good + "\n";
  };
  AircraftRegistry registry;
  PlotCsvReader plots(CsvLineSource::FromText(file("time_s,radar,range_m,azimuth_deg", "1,R1,100,10", "2,R1,100"),
                                              "f.csv"),
                      TwoRadars(), &registry);
  TrackCsvReader tracks(CsvLineSource::FromText(file("time_s,track_id,vx_mps,vy_mps", "1,T1,10,20", "2,T1,10"),
                                                "f.csv"),
                        &registry);
  AdsbCsvReader adsb(CsvLineSource::FromText(file("time_s,mode_s,x_m,y_m", "1,4CA2F1,10,20", "2,4CA2F1,10"), "f.csv"),
                     GeodeticToPlane{});
  const LoopRead p = ReadLoop<PlotCsvReader, PlotRecord>(plots);
  const LoopRead t = ReadLoop<TrackCsvReader, TrackRecord>(tracks);
  const LoopRead a = ReadLoop<AdsbCsvReader, AdsbRecord>(adsb);
  EXPECT_EQ(p.stats.data_lines, 4u);
  EXPECT_EQ(p.stats.records, 2u);
  EXPECT_EQ(p.stats.count(LineError::kMalformed), 2u);
  EXPECT_EQ(p.lines, (std::vector<std::uint64_t>{4, 8}));
  ASSERT_EQ(p.issues.size(), 2u);
  EXPECT_EQ(p.issues[0].message, "f.csv:5: line longer than 65536 bytes");
  EXPECT_EQ(p.issues[1].message, "f.csv:7: expected 4 fields, found 3");
  for (const LoopRead* other : {&t, &a}) {
    EXPECT_EQ(other->stats.data_lines, p.stats.data_lines);
    EXPECT_EQ(other->stats.records, p.stats.records);
    EXPECT_EQ(other->stats.skipped, p.stats.skipped);
    EXPECT_EQ(other->lines, p.lines);
    ASSERT_EQ(other->issues.size(), p.issues.size());
    for (std::size_t i = 0; i < p.issues.size(); ++i) {
      EXPECT_EQ(other->issues[i].message, p.issues[i].message);
      EXPECT_EQ(other->issues[i].line, p.issues[i].line);
      EXPECT_STREQ(other->issues[i].reason, p.issues[i].reason);
      EXPECT_EQ(other->issues[i].file, p.issues[i].file);
    }
  }
}

}  // namespace
}  // namespace ssrbias::io
