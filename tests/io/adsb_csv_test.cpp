// The ADS-B CSV reader (docs/design.md "Files", --adsb): columns, both position
// forms, every line rejection with its counter and message, fatal files.
#include "ssrbias/io/adsb_csv.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

struct Read {
  std::vector<AdsbRecord> records;
  std::vector<LineIssue> issues;
  ReadStats stats;
};

Read ReadText(const std::string& text, GeodeticToPlane to_plane = {}) {
  AdsbCsvReader r(CsvLineSource::FromText(text, "a.csv"), std::move(to_plane));
  Read out;
  r.SetIssueCallback([&](const LineIssue& i) { out.issues.push_back(i); });
  AdsbRecord rec;
  while (r.Next(&rec)) out.records.push_back(rec);
  out.stats = r.stats();
  return out;
}

TEST(AdsbCsv, ReadsPlanePositionsQualityAndAddress) {
  const Read r = ReadText(
      "# ADS-B\n"
      "time_s,mode_s,x_m,y_m,nacp,nic,geo_alt_m\n"
      "10.5,3C4A21,-1000.25,2000.5,9,8,10000\n"
      "11.5,abcdef,1,2,,,\n");
  ASSERT_EQ(r.records.size(), 2u);
  EXPECT_DOUBLE_EQ(r.records[0].report.time_s, 10.5);
  EXPECT_EQ(r.records[0].report.address, 0x3C4A21u);
  EXPECT_DOUBLE_EQ(r.records[0].report.p.x(), -1000.25);
  EXPECT_DOUBLE_EQ(r.records[0].report.p.y(), 2000.5);
  EXPECT_EQ(r.records[0].report.nacp, 9);
  EXPECT_EQ(r.records[0].report.nic, 8);
  EXPECT_EQ(r.records[0].line, 3u);
  EXPECT_EQ(r.records[1].report.address, 0xABCDEFu);
  EXPECT_EQ(r.records[1].report.nacp, -1);  // absent: not given
  EXPECT_TRUE(r.issues.empty());
}

TEST(AdsbCsv, GeodeticPositionsGoThroughTheCallersPlane) {
  const Read r = ReadText("time_s,mode_s,lat_deg,lon_deg,nacp\n1,000001,40.5,-3.25,10\n2,000001,95,0,10\n",
                          [](double lat, double lon, Vec2* p) {
                            *p = Vec2(lon * 1000.0, lat * 1000.0);
                            return true;
                          });
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_DOUBLE_EQ(r.records[0].report.p.x(), -3250.0);
  EXPECT_DOUBLE_EQ(r.records[0].report.p.y(), 40500.0);
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].message, "a.csv:3: lat_deg/lon_deg 95/0 cannot be placed");
}

TEST(AdsbCsv, EveryBadLineIsSkippedCountedAndNamed) {
  const Read r = ReadText(
      "time_s,mode_s,x_m,y_m,nacp,nic\n"
      "1,3C4A21,0,0,9,8\n"
      "2,3C4A2,0,0,9,8\n"      // 5 digits
      "3,3C4A2G,0,0,9,8\n"     // not hex
      "x,3C4A21,0,0,9,8\n"     // time not a number
      "4,3C4A21,nan,0,9,8\n"   // not finite
      "5,3C4A21,0,0,12,8\n"    // NACp out of range
      "6,3C4A21,0,0,9,-1\n"    // NIC out of range
      "7,3C4A21,0,0,9\n"       // a field missing
      "8,3C4A21,0,0,9,8\n");
  ASSERT_EQ(r.records.size(), 2u);
  EXPECT_EQ(r.stats.count(LineError::kBadModeS), 2u);
  EXPECT_EQ(r.stats.count(LineError::kNotFinite), 1u);
  EXPECT_EQ(r.stats.count(LineError::kMalformed), 4u);
  EXPECT_EQ(r.stats.data_lines, 9u);
  ASSERT_EQ(r.issues.size(), 7u);
  EXPECT_EQ(r.issues[0].message, "a.csv:3: mode_s \"3C4A2\" is not 6 hex digits");
  EXPECT_EQ(r.issues[2].message, "a.csv:5: time_s \"x\" is not a number");
  EXPECT_EQ(r.issues[3].message, "a.csv:6: x_m \"nan\" is not finite");
  EXPECT_EQ(r.issues[4].message, "a.csv:7: nacp \"12\" is not an integer in [0, 11]");
  EXPECT_EQ(r.issues[6].message, "a.csv:9: expected 6 fields, found 5");
}

TEST(AdsbCsv, UnusableFilesAreRefusedWithOneLine) {
  auto error = [](const std::string& text, GeodeticToPlane f = {}) {
    try {
      AdsbCsvReader r(CsvLineSource::FromText(text, "a.csv"), std::move(f));
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error(""), "a.csv: no header row (empty ADS-B file)");
  EXPECT_EQ(error("mode_s,x_m,y_m\n"), "a.csv:1: missing required column \"time_s\"");
  EXPECT_EQ(error("time_s,x_m,y_m\n"), "a.csv:1: missing required column \"mode_s\"");
  EXPECT_EQ(error("time_s,mode_s,x_m\n"),
            "a.csv: the ADS-B file needs a position: columns x_m,y_m or lat_deg,lon_deg");
  EXPECT_EQ(error("time_s,mode_s,lat_deg,lon_deg\n"),
            "a.csv: lat_deg,lon_deg positions need system.projection: wgs84, or flat with system.origin (flat mode reads x_m,y_m)");
  EXPECT_EQ(error("time_s,mode_s,lat_deg,lon_deg\n", [](double, double, Vec2*) { return true; }), "accepted");
}

}  // namespace
}  // namespace ssrbias::io
