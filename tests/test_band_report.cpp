// The band report of an analyzed sweep: the summary's class counts, shares and widest bands against band lists
// built by hand and against band_summary of a synthetic classification, its length against the number of bands,
// and the full table line by line.
#include "sweep/analysis.hpp"
#include "sweep/band_report.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace vs::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// One row of the summary's class table.
struct ClassRow {
  bool found = false;
  long long lanes = -1, bands = -1;
  std::string share;
};

/// The row of class `name` ("harmonic (P-n, 1 impact)", ...) in a summary.
ClassRow class_row(const std::string& report, const std::string& name) {
  ClassRow r;
  for (const std::string& line : lines_of(report)) {
    if (line.compare(0, name.size(), name) != 0 || line.size() <= name.size() || line[name.size()] != ' ') continue;
    char share[32] = {};
    EXPECT_FALSE(r.found) << "two rows for " << name;
    r.found = std::sscanf(line.c_str() + name.size(), "%lld %31s %lld", &r.lanes, share, &r.bands) >= 2;
    r.share = share;
  }
  return r;
}

/// A table row as print_bands writes it.
std::string row(const Band& b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%12.6f %12.6f %7d  %s", b.omega_lo, b.omega_hi, b.lanes, b.label.c_str());
  return buf;
}

Band band(double lo, double hi, int32_t code, int period, int impacts, int lanes) {
  return {lo, hi, code, period, impacts, lanes, label_text(code, period, impacts)};
}

/// The rows between the widest-bands title and the last line.
std::vector<std::string> widest_rows(const std::string& report) {
  const std::vector<std::string> lines = lines_of(report);
  std::vector<std::string> out;
  bool in = false;
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    if (in && lines[i].find("omega* from") == std::string::npos) out.push_back(lines[i]);
    if (lines[i].find("in frequency order:") != std::string::npos) in = true;
  }
  return out;
}

const std::vector<Band> kHand = {
    band(0.50, 0.80, kLabelHarmonic, 1, 1, 300), band(0.81, 0.82, kLabelChaotic, 0, 0, 10),
    band(0.83, 1.20, kLabelHarmonic, 2, 1, 200), band(1.21, 1.30, kLabelFractional, 3, 2, 50),
    band(1.31, 1.40, kLabelNoContact, 1, 0, 40), band(1.41, 1.42, kLabelQuasiPeriodic, 0, 0, 5),
    band(1.43, 1.44, kLabelChaotic, 0, 0, 2),    band(1.45, 1.46, kLabelUnresolved, 0, 0, 3),
    band(1.47, 1.48, kLabelFailed, 0, 0, 2),     band(1.49, 1.60, kLabelPeriodic, 4, 3, 8),
};

TEST(BandReport, SummaryCountsSharesAndBandsPerClass) {
  const std::string r = band_report(kHand, 620, "sweep.h5", false);
  SCOPED_TRACE(r);
  EXPECT_EQ(lines_of(r).front(), "620 lanes in 10 bands over omega* 0.500000 to 1.600000");
  const ClassRow harmonic = class_row(r, "harmonic (P-n, 1 impact)");
  ASSERT_TRUE(harmonic.found);
  EXPECT_EQ(harmonic.lanes, 500);
  EXPECT_EQ(harmonic.share, "80.6%");
  EXPECT_EQ(harmonic.bands, 2);
  const ClassRow chaotic = class_row(r, "chaotic");
  EXPECT_EQ(chaotic.lanes, 12);
  EXPECT_EQ(chaotic.share, "1.9%");
  EXPECT_EQ(chaotic.bands, 2);
  EXPECT_EQ(class_row(r, "fractional harmonic (P-m, m-1 impacts)").lanes, 50);
  EXPECT_EQ(class_row(r, "no contact (P-n)").lanes, 40);
  EXPECT_EQ(class_row(r, "other periodic (P-p, q impacts)").lanes, 8);
  EXPECT_EQ(class_row(r, "quasi-periodic").lanes, 5);
  EXPECT_EQ(class_row(r, "unresolved").lanes, 3);
  EXPECT_EQ(class_row(r, "failed").lanes, 2);
  EXPECT_FALSE(class_row(r, "not in any band").found);
  // No period detail in the class table: the periods are in the bands' labels below.
  EXPECT_EQ(r.find("P-2, 1 impact (n = 2 harmonic)"), r.find("P-2"));
  EXPECT_EQ(lines_of(r).back(), "full table (10 bands): /bands in sweep.h5 (--bands prints it)");
}

TEST(BandReport, SummaryListsTheTenWidestInFrequencyOrder) {
  const std::string r = band_report(kHand, 620, "sweep.h5", false);
  SCOPED_TRACE(r);
  EXPECT_NE(r.find("all 10 bands, in frequency order:"), std::string::npos);
  std::vector<Band> many;
  // 30 bands: 1 .. 29 lanes in a scrambled order, then a second band of 20 lanes that loses the tie for tenth place
  // to the earlier one.
  for (int i = 0; i < 30; ++i) {
    const int lanes = i == 29 ? 20 : (i * 7) % 29 + 1;
    many.push_back(band(1 + i * 0.01, 1 + i * 0.01 + 0.005, i % 2 ? kLabelChaotic : kLabelHarmonic, i % 2 ? 0 : 1,
                        i % 2 ? 0 : 1, lanes));
  }
  int64_t total = 0;
  for (const Band& b : many) total += b.lanes;
  const std::string s = band_report(many, total, "x.h5", false);
  SCOPED_TRACE(s);
  EXPECT_NE(s.find("the 10 widest of 30 bands, in frequency order:"), std::string::npos);
  std::vector<std::string> expected;
  for (const Band& b : many)
    if (b.lanes >= 20 && &b != &many[29]) expected.push_back(row(b)); // 29 .. 20, the first 20: ten bands
  ASSERT_EQ(expected.size(), 10u);
  EXPECT_EQ(widest_rows(s), expected);
}

TEST(BandReport, FullTableHasEveryBandInPrintBandsColumns) {
  std::vector<Band> bands = kHand;
  for (int i = 0; i < 50; ++i) bands.push_back(band(2 + i * 0.01, 2 + i * 0.01, kLabelChaotic, 0, 0, 1));
  const std::vector<std::string> lines = lines_of(band_report(bands, 670, "sweep.h5", true));
  ASSERT_EQ(lines.size(), bands.size() + 1);
  EXPECT_EQ(lines[0], " omega* from           to   lanes  response");
  for (size_t i = 0; i < bands.size(); ++i) EXPECT_EQ(lines[i + 1], row(bands[i]));
  EXPECT_EQ(lines[3], "    0.830000     1.200000     200  P-2, 1 impact (n = 2 harmonic)");
}

TEST(BandReport, LanesOutsideTheBandsAreCounted) {
  const std::string r = band_report(kHand, 1000, "sweep.h5", false);
  const ClassRow rest = class_row(r, "not in any band");
  ASSERT_TRUE(rest.found) << r;
  EXPECT_EQ(rest.lanes, 380);
  EXPECT_EQ(rest.share, "38.0%");
  EXPECT_EQ(band_report({}, 5, "e.h5", false), "5 lanes, no bands\n");
}

/// A synthetic classification of n lanes: blocks of classes with single chaotic lanes sprinkled in.
std::vector<LaneAnalysis> synthetic(int n) {
  std::vector<LaneAnalysis> a(n);
  for (int l = 0; l < n; ++l) {
    LaneAnalysis& x = a[l];
    const int block = l / 97 % 5;
    x.label_code = block == 0   ? kLabelHarmonic
                   : block == 1 ? kLabelFractional
                   : block == 2 ? kLabelHarmonic
                   : block == 3 ? kLabelQuasiPeriodic
                                : kLabelNoContact;
    x.period = block == 0 ? 1 : block == 1 ? 3 : block == 2 ? 2 : block == 3 ? 0 : 1;
    x.impacts_per_cycle = block == 0 ? 1 : block == 1 ? 2 : block == 2 ? 1 : 0;
    if (l % 31 == 5) {
      x.label_code = kLabelChaotic;
      x.period = x.impacts_per_cycle = 0;
    }
    x.label = label_text(x.label_code, x.period, x.impacts_per_cycle);
  }
  return a;
}

TEST(BandReport, SummaryOfBandSummaryAddsUpToTheLanes) {
  const int n = 2000;
  std::vector<double> omega(n);
  for (int l = 0; l < n; ++l) omega[l] = 0.5 + 3.0 * l / (n - 1);
  const std::vector<LaneAnalysis> a = synthetic(n);
  const std::vector<Band> bands = band_summary(omega, a);
  const std::string r = band_report(bands, n, "paper2007.h5", false);
  SCOPED_TRACE(r);
  long long lanes = 0, nbands = 0;
  for (int c = kLabelNoContact; c <= kLabelFailed; ++c) {
    long long expect_lanes = 0, expect_bands = 0;
    for (const LaneAnalysis& x : a) expect_lanes += x.label_code == c;
    for (const Band& b : bands) expect_bands += b.label_code == c;
    const ClassRow row = class_row(r, label_class_text(c));
    EXPECT_EQ(row.found, expect_lanes > 0) << label_class_text(c);
    if (!row.found) continue;
    EXPECT_EQ(row.lanes, expect_lanes) << label_class_text(c);
    EXPECT_EQ(row.bands, expect_bands) << label_class_text(c);
    lanes += row.lanes;
    nbands += row.bands;
  }
  EXPECT_EQ(lanes, n);
  EXPECT_EQ(nbands, static_cast<long long>(bands.size()));
  EXPECT_GT(bands.size(), 40u);
  EXPECT_EQ(lines_of(r).front(),
            "2000 lanes in " + std::to_string(bands.size()) + " bands over omega* 0.500000 to 3.500000");
  // The widest ten are full blocks of 97 lanes less their chaotic lanes, never a single chaotic lane.
  const std::vector<std::string> widest = widest_rows(r);
  ASSERT_EQ(widest.size(), 10u);
  for (const std::string& w : widest) EXPECT_EQ(w.find("chaotic"), std::string::npos) << w;
}

/// Alternating harmonic and chaotic bands of 3 lanes each.
std::vector<Band> alternating(int count) {
  std::vector<Band> b;
  for (int i = 0; i < count; ++i)
    b.push_back(band(0.5 + i * 3e-4, 0.5 + i * 3e-4 + 2e-4, i % 2 ? kLabelChaotic : kLabelHarmonic, i % 2 ? 0 : 1,
                     i % 2 ? 0 : 1, 3 + i % 7));
  return b;
}

TEST(BandReport, SummaryLengthDoesNotGrowWithTheBands) {
  const std::vector<Band> few = alternating(10), many = alternating(10000);
  int64_t few_lanes = 0, many_lanes = 0;
  for (const Band& b : few) few_lanes += b.lanes;
  for (const Band& b : many) many_lanes += b.lanes;
  const std::string s10 = band_report(few, few_lanes, "s.h5", false);
  const std::string s10000 = band_report(many, many_lanes, "s.h5", false);
  SCOPED_TRACE(s10000);
  EXPECT_EQ(lines_of(s10).size(), lines_of(s10000).size());
  EXPECT_LE(s10000.size(), s10.size() + 200); // wider numbers only
  EXPECT_LT(s10000.size(), 2000u);
  EXPECT_EQ(class_row(s10000, "harmonic (P-n, 1 impact)").bands, 5000);
  EXPECT_EQ(class_row(s10000, "chaotic").bands, 5000);
  EXPECT_EQ(class_row(s10000, "harmonic (P-n, 1 impact)").lanes + class_row(s10000, "chaotic").lanes, many_lanes);
  EXPECT_EQ(widest_rows(s10000).size(), 10u);
  EXPECT_EQ(lines_of(band_report(many, many_lanes, "s.h5", true)).size(), 10001u);
}

} // namespace
} // namespace vs::test
