// The binary's reference reader (cpp/inputs): its limits, and the edges the fuzz target found worth a test.
#include <gtest/gtest.h>

#include <string>

#include "loadersim/inputs/reference.hpp"

namespace loadersim {
namespace {

ReadStatus parse(const std::string& text, Reference& ref, std::string& err, const ReferenceLimits& lim = {}) {
  static const Mechanism mech;
  return parse_reference(text, "r.csv", mech, 0.0, ref, err, lim);
}

TEST(ReferenceReader, RowsBytesAndSamplesAreBounded) {
  Reference ref;
  std::string err;
  const std::string three = "t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5\n0.02,0.5,0.5\n";
  ReferenceLimits lim;
  ASSERT_EQ(parse(three, ref, err, lim), ReadStatus::kOk) << err;
  lim.max_rows = 2;
  EXPECT_EQ(parse(three, ref, err, lim), ReadStatus::kBadInput);
  EXPECT_EQ(err, "r.csv:4:1: more than 2 samples");
  lim = ReferenceLimits{};
  lim.max_bytes = three.size() - 1;
  EXPECT_EQ(parse(three, ref, err, lim), ReadStatus::kBadInput);
  EXPECT_EQ(err, "r.csv: " + std::to_string(three.size()) + " bytes; the limit is " + std::to_string(three.size() - 1));
  lim = ReferenceLimits{};
  ASSERT_EQ(parse(three, ref, err, lim), ReadStatus::kOk);
  Trajectory tr;
  lim.max_samples = 39;  // 0.02 s at 2 kHz is 40 periods
  EXPECT_FALSE(resample(ref, Mechanism(), 5e-4, "r.csv", tr, err, lim));
  EXPECT_NE(err.find("at most 39 of them"), std::string::npos) << err;
  lim.max_samples = 40;
  EXPECT_TRUE(resample(ref, Mechanism(), 5e-4, "r.csv", tr, err, lim)) << err;
  EXPECT_EQ(tr.n, 41);
}

TEST(ReferenceReader, AFileMayEndInACommentButNotInADataLine) {
  Reference ref;
  std::string err;
  EXPECT_EQ(parse("t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5\n# end", ref, err), ReadStatus::kOk) << err;
  EXPECT_EQ(parse("t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5\n   ", ref, err), ReadStatus::kOk) << err;
  EXPECT_EQ(parse("t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5", ref, err), ReadStatus::kBadInput);
  EXPECT_EQ(err, "r.csv:3:1: no newline at the end of the file: it may be cut off (every line ends with one)");
}

TEST(ReferenceReader, NumbersPastADoubleAreNotFiniteAndBelowOneAreZero) {
  Reference ref;
  std::string err;
  EXPECT_EQ(parse("t,s1,s4\n0,0.5,0.5\n1e-400,0.5,0.5\n", ref, err), ReadStatus::kBadInput);  // ≈ 0: not after 0
  EXPECT_NE(err.find("time must increase strictly"), std::string::npos) << err;
  EXPECT_EQ(parse("t,s1,s4\n-1e400,0.5,0.5\n0,0.5,0.5\n", ref, err), ReadStatus::kBadInput);
  EXPECT_EQ(err, "r.csv:2:1: column 't' is not finite");
  EXPECT_EQ(parse("t,s1,s4\n0,0.5,0.5\n0.01,0.5,0.5\n0.02,0.5,0.5" + std::string(60, 'x') + "\xc3\xa9\n", ref, err),
            ReadStatus::kBadInput);
  EXPECT_NE(err.find("is not a decimal number: '0.5"), std::string::npos) << err;
}

}  // namespace
}  // namespace loadersim
