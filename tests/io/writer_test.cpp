// Estimates CSV, corrected-plots CSV and summary JSON: the columns, units,
// and that every double reads back exactly.
#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/summary.hpp"
#include "ssrbias/io/text.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

class TempDir {
 public:
  TempDir() : path_(std::filesystem::temp_directory_path() / ("ssrbias_writer_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double ToDouble(const std::string& s) {
  double v = 0;
  EXPECT_EQ(ParseDouble(s, &v), NumberParse::kOk) << s;
  return v;
}

TEST(Text, ShortestRoundTrip) {
  for (const double v : {0.1, 1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, 123456789.123456789,
                         0.04 * kDegToRad * kRadToDeg}) {
    double back = 0;
    ASSERT_EQ(ParseDouble(FormatDouble(v), &back), NumberParse::kOk) << FormatDouble(v);
    EXPECT_EQ(back, v);
  }
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(kNaN), "nan");
}

// The fast formatter writes std::to_chars's text, byte for byte: random bit
// patterns (every exponent), the magnitudes of plots and estimates, whole
// numbers around the fixed/scientific switch and the exactly printed large
// integers, powers of ten, subnormals and the extremes.
TEST(Text, ToCharsShortestIsToCharsByteForByte) {
  std::mt19937_64 rng(20261225);
  std::vector<double> values = {1.0, -1.0, 0.1, 1e5, 1e-5, 123456.0, 1234567.0, 1e16, 1e22, 1e23, 5e-324,
                                2.2250738585072014e-308, 1.7976931348623157e308, 9007199254740993.0,
                                12300000000000001048576.0, 0.000123, 1.5e-7, 100.0, 1e15, 999999.0};
  for (int k = -325; k <= 308; ++k) {
    values.push_back(std::pow(10.0, k));
    values.push_back(-std::pow(10.0, k) * 3.0);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 300000; ++i) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
    values.push_back(unit(rng) * std::pow(10.0, static_cast<int>(rng() % 14) - 6));  // 1e-6 … 1e8
    values.push_back(std::round(unit(rng) * 1e7) * std::pow(10.0, static_cast<int>(rng() % 24) - 6));
    values.push_back(static_cast<double>(rng() >> (rng() % 64)));
  }
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    char want[64], got[64];
    char* we = std::to_chars(want, want + sizeof want, v).ptr;
    char* ge = ToCharsShortest(got, v);
    ASSERT_EQ(std::string(got, ge), std::string(want, we)) << "bits " << std::hexfloat << v;
  }
}

TEST(Text, ParseDoubleIsStrict) {
  double v = 0;
  EXPECT_EQ(ParseDouble("1e-400", &v), NumberParse::kOk);  // underflow: a tiny finite value
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(ParseDouble("-1e400", &v), NumberParse::kNotFinite);
  EXPECT_EQ(ParseDouble("0." + std::string(400, '0') + "1", &v), NumberParse::kOk);
  EXPECT_EQ(ParseDouble("1" + std::string(400, '0'), &v), NumberParse::kNotFinite);
  EXPECT_EQ(ParseDouble("", &v), NumberParse::kNotANumber);
  EXPECT_EQ(ParseDouble("+", &v), NumberParse::kNotANumber);
  EXPECT_EQ(ParseDouble("++1", &v), NumberParse::kNotANumber);
  EXPECT_EQ(ParseDouble("1 ", &v), NumberParse::kNotANumber);
  EXPECT_EQ(ParseDouble("infinity", &v), NumberParse::kNotFinite);
  std::int64_t i = 0;
  EXPECT_TRUE(ParseInt64("-12", &i));
  EXPECT_EQ(i, -12);
  EXPECT_FALSE(ParseInt64("12.0", &i));
  EXPECT_FALSE(ParseInt64("99999999999999999999", &i));
}

BlockReport TwoRadarReport() {
  BlockReport b;
  b.block = 7;
  b.time_s = 36480.25;
  b.radars.resize(2);
  RadarEstimate& e = b.radars[0];
  e.bias.range_bias_m = 99.2 + 1e-13;
  e.bias.range_gain = 3.1e-4;
  e.bias.azimuth_bias_rad = 0.0398 * kDegToRad;
  e.covariance << 34.81, 1e-5, 2e-6,  //
      1e-5, 8.41e-10, 3e-9,           //
      2e-6, 3e-9, 6.9e-10;
  e.status = EstimateStatus::kValid;
  e.pairs_in_block = 151;
  b.radars[1].status = EstimateStatus::kNoEstimate;
  return b;
}

TEST(EstimatesCsv, OneRowPerRadarInInterfaceUnitsThatReadBackExactly) {
  TempDir dir;
  const std::string path = dir.path("estimates.csv");
  const BlockReport b = TwoRadarReport();
  {
    EstimatesCsvWriter w(path, {"R1", "R2"});
    w.Write(b);
    w.Close();
  }
  const std::vector<std::string> lines = Split(Slurp(path), '\n');
  ASSERT_EQ(lines.size(), 4u);  // header, two rows, "" after the last newline
  EXPECT_EQ(lines[0], kEstimatesHeader);
  EXPECT_EQ(lines[3], "");
  const std::vector<std::string> f = Split(lines[1], ',');
  ASSERT_EQ(f.size(), Split(kEstimatesHeader, ',').size());
  const RadarEstimate& e = b.radars[0];
  EXPECT_EQ(f[0], "7");
  EXPECT_EQ(ToDouble(f[1]), b.time_s);
  EXPECT_EQ(f[2], "R1");
  EXPECT_EQ(ToDouble(f[3]), e.bias.range_bias_m);
  EXPECT_EQ(ToDouble(f[4]), e.bias.range_gain);
  EXPECT_EQ(ToDouble(f[5]), e.bias.azimuth_bias_rad * kRadToDeg);
  EXPECT_EQ(ToDouble(f[6]), std::sqrt(e.covariance(0, 0)));
  EXPECT_EQ(ToDouble(f[7]), std::sqrt(e.covariance(1, 1)));
  EXPECT_EQ(ToDouble(f[8]), std::sqrt(e.covariance(2, 2)) * kRadToDeg);
  EXPECT_EQ(f[9], "valid");
  EXPECT_EQ(f[10], "151");
  EXPECT_EQ(ToDouble(f[11]), 1e-5);
  EXPECT_EQ(ToDouble(f[12]), 2e-6 * kRadToDeg);
  EXPECT_EQ(ToDouble(f[13]), 3e-9 * kRadToDeg);
  EXPECT_EQ(Split(lines[2], ',')[2], "R2");
  EXPECT_EQ(Split(lines[2], ',')[9], "no_estimate");
}

TEST(EstimatesCsv, UnwritablePathIsAnIoError) {
  try {
    EstimatesCsvWriter w("/nonexistent/dir/e.csv", {"R1"});
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/e.csv: cannot write: No such file or directory");
  }
}

TEST(CorrectedCsv, InputColumnsAsReadThenTheCorrection) {
  TempDir dir;
  const std::string path = dir.path("corrected.csv");
  std::array<bool, kPlotColumnCount> present{};
  present[static_cast<int>(PlotColumn::kTime)] = true;
  present[static_cast<int>(PlotColumn::kRadar)] = true;
  present[static_cast<int>(PlotColumn::kRange)] = true;
  present[static_cast<int>(PlotColumn::kAzimuth)] = true;
  present[static_cast<int>(PlotColumn::kTrackId)] = true;
  std::array<std::string_view, kPlotColumnCount> text{};
  text[static_cast<int>(PlotColumn::kTime)] = "36000.50";
  text[static_cast<int>(PlotColumn::kRadar)] = "R1";
  text[static_cast<int>(PlotColumn::kRange)] = "1.2e5";
  text[static_cast<int>(PlotColumn::kAzimuth)] = "45";
  text[static_cast<int>(PlotColumn::kTrackId)] = "T1";
  CorrectedPlot c;
  c.range_corrected_m = 119900.123456789;
  c.azimuth_corrected_rad = 44.96 * kDegToRad;
  c.transponder_bias_m = 12.5;
  c.x_m = 1.0 / 3.0;
  c.y_m = -2.0;
  CorrectedPlot wrap = c;
  wrap.azimuth_corrected_rad = -0.01 * kDegToRad;  // corrected across north
  {
    CorrectedCsvWriter w(path, present);
    w.Write(text, c);
    w.Write(text, wrap);
    w.Close();
  }
  const std::vector<std::string> lines = Split(Slurp(path), '\n');
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "time_s,radar,range_m,azimuth_deg,track_id,range_corrected_m,azimuth_corrected_deg,"
                      "transponder_bias_m,x_m,y_m,height_source,status");
  const std::vector<std::string> f = Split(lines[1], ',');
  ASSERT_EQ(f.size(), 12u);
  EXPECT_EQ(f[11], "corrected");
  EXPECT_EQ(f[0], "36000.50");  // verbatim
  EXPECT_EQ(f[10], "default");  // no Mode C, no fallback
  EXPECT_EQ(f[2], "1.2e5");
  EXPECT_EQ(ToDouble(f[5]), c.range_corrected_m);
  EXPECT_EQ(ToDouble(f[6]), c.azimuth_corrected_rad * kRadToDeg);
  EXPECT_EQ(ToDouble(f[7]), 12.5);
  EXPECT_EQ(ToDouble(f[8]), 1.0 / 3.0);
  const double wrapped = ToDouble(Split(lines[2], ',')[6]);
  EXPECT_NEAR(wrapped, 359.99, 1e-9);
}

TEST(SummaryJson, DesignShapeWithNullsForNonFiniteValues) {
  Summary s;
  s.radars.push_back({"R1", TwoRadarReport().radars[0]});
  s.radars.push_back({"R\"2", {}});
  s.radars[1].estimate.bias.range_bias_m = kNaN;
  s.transponders.push_back({"track:T100", {48.7, 4.2, 310, 155}});
  s.counters.plots_in = 3000;
  s.counters.plots_accepted = 2995;
  s.counters.rejected[static_cast<int>(Reject::kTimeBackwards)] = 2;
  s.counters.rejected[static_cast<int>(Reject::kNotFinite)] = 3;
  s.counters.pairs = 1500;
  s.counters.blocks = 10;
  s.counters.tracks_in = 40;
  s.plot_file.skipped[static_cast<int>(LineError::kNotFinite)] = 4;
  s.plot_file.skipped[static_cast<int>(LineError::kMalformed)] = 1;
  s.track_file.skipped[static_cast<int>(LineError::kMalformed)] = 1;
  const std::string text = SummaryToJson(s);
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(text);
  // The design's shape, in this order.
  std::vector<std::string> top;
  const auto ordered = nlohmann::ordered_json::parse(text);
  for (const auto& [key, value] : ordered.items()) top.push_back(key);
  EXPECT_EQ(top, (std::vector<std::string>{"radars", "transponders", "counts"}));
  const RadarEstimate& e = s.radars[0].estimate;
  const auto& r1 = j.at("radars").at("R1");
  EXPECT_EQ(r1.at("range_bias_m").get<double>(), e.bias.range_bias_m);  // every bit
  EXPECT_EQ(r1.at("range_gain").get<double>(), 0.00031);
  EXPECT_EQ(r1.at("azimuth_bias_deg").get<double>(), e.bias.azimuth_bias_rad * kRadToDeg);
  EXPECT_EQ(r1.at("sigma_range_bias_m").get<double>(), std::sqrt(34.81));
  EXPECT_EQ(r1.at("status"), "valid");
  EXPECT_TRUE(j.at("radars").at("R\"2").at("range_bias_m").is_null());  // escaped key, NaN as null
  const auto& t = j.at("transponders").at("track:T100");
  EXPECT_EQ(t.at("bias_m").get<double>(), 48.7);
  EXPECT_EQ(t.at("sigma_m").get<double>(), 4.2);
  EXPECT_EQ(t.at("plots").get<std::int64_t>(), 310);
  EXPECT_EQ(t.at("updates").get<std::int64_t>(), 155);
  // Reader skips and pipeline refusals add up; same-named reasons merge.
  const auto& c = j.at("counts");
  EXPECT_EQ(c.at("plots").get<std::int64_t>(), 3005);
  EXPECT_EQ(c.at("pairs").get<std::int64_t>(), 1500);
  EXPECT_EQ(c.at("blocks").get<std::int64_t>(), 10);
  EXPECT_EQ(c.at("rejected").get<std::int64_t>(), 10);
  EXPECT_EQ(c.at("rejected_by_reason").at("not_finite").get<std::int64_t>(), 7);
  EXPECT_EQ(c.at("rejected_by_reason").at("time_backwards").get<std::int64_t>(), 2);
  EXPECT_EQ(c.at("rejected_by_reason").at("malformed").get<std::int64_t>(), 1);
  EXPECT_EQ(c.at("tracks").get<std::int64_t>(), 41);
  EXPECT_EQ(c.at("tracks_rejected").get<std::int64_t>(), 1);
}

TEST(SummaryJson, EmptySummaryIsStillValidShape) {
  const auto j = nlohmann::json::parse(SummaryToJson(Summary{}));
  EXPECT_TRUE(j.at("radars").is_object());
  EXPECT_TRUE(j.at("radars").empty());
  EXPECT_TRUE(j.at("transponders").is_object());
  EXPECT_TRUE(j.at("transponders").empty());
  EXPECT_EQ(j.at("counts").at("plots").get<std::int64_t>(), 0);
  EXPECT_FALSE(j.contains("adsb"));
  // Every reason, zeros included, so the shape never changes.
  EXPECT_EQ(j.at("counts").at("rejected_by_reason").at("unknown_radar").get<std::int64_t>(), 0);
}

TEST(SummaryJson, WrittenAtomically) {
  TempDir dir;
  const std::string path = dir.path("s.json");
  WriteSummaryJson(path, Summary{});
  EXPECT_EQ(Slurp(path), SummaryToJson(Summary{}));
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path(""))) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THROW(WriteSummaryJson("/nonexistent/s.json", Summary{}), IoError);
  EXPECT_THROW(CheckWritable("/nonexistent/s.json"), IoError);
  CheckWritable(dir.path("other.json"));
  EXPECT_FALSE(std::filesystem::exists(dir.path("other.json")));
  files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path(""))) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace ssrbias::io
