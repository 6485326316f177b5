// The scene grammar (apps/parameter_table.h) against what a .prm file means: deal.II's
// ParameterHandler grammar, inclusive ranges, numbers read to the same bits as the compiler
// reads the same literal, and refusals that name the line, the entry, the value and what is
// allowed.
#include "coupling/parameter_table.h"

#include <gtest/gtest.h>

#include <limits>

namespace softimpact::coupling {
namespace {

ParameterTable small_table() {
  ParameterTable t;
  t.enter("Run");
  t.declare("Time step", "0.1", Pattern::real(1e-6, 10), "dt");
  t.declare("Max steps", "100", Pattern::integer(1), "cap");
  t.declare("Snapshots", "true", Pattern::flag(), "write frames");
  t.declare("Output directory", "out", Pattern::text(), "where");
  t.leave();
  t.enter("Target");
  t.declare("Type", "rigid plane", Pattern::choice("rigid plane|spring mass|plate"), "what");
  t.leave();
  return t;
}

std::string refusal(const std::string& text) {
  ParameterTable t = small_table();
  try {
    t.parse(text, "s.prm");
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

double time_step_of(const std::string& text) {
  ParameterTable t = small_table();
  t.parse(text, "s.prm");
  t.enter("Run");
  return t.real("Time step");
}

TEST(ParameterTable, RangesAreInclusiveAndOnlyWholeNumbersInRangeMatch) {
  const Pattern unit = Pattern::real(0, 1);
  for (const char* ok : {"0", "1", "0.5", "+0.25", "1e-3", "-0"})
    EXPECT_TRUE(unit.matches(ok)) << ok;
  // Not numbers to a stream: hexadecimal, nan, inf, overflow, trailing text, two numbers.
  for (const char* bad :
       {"1.0000001", "-1e-300", "nan", "inf", "0x1p-3", "1e400", "", "1 2", "0.5abc", "0.5 "})
    EXPECT_FALSE(unit.matches(bad)) << bad;
  const Pattern count = Pattern::integer(0);
  EXPECT_TRUE(count.matches("2147483647"));
  for (const char* bad : {"-1", "2147483648", "7.0", "1e3", "seven"})
    EXPECT_FALSE(count.matches(bad)) << bad;
  EXPECT_TRUE(Pattern::flag().matches("false"));
  for (const char* bad : {"yes", "True", "1"})
    EXPECT_FALSE(Pattern::flag().matches(bad)) << bad;
  const Pattern type = Pattern::choice("rigid plane|plate");
  EXPECT_TRUE(type.matches("rigid plane"));
  for (const char* bad : {"rigid  plane", "Rigid plane", "rigid", "plate|rigid plane"})
    EXPECT_FALSE(type.matches(bad)) << bad;
}

TEST(ParameterTable, DescriptionsAreDealIIs) {
  EXPECT_EQ(Pattern::real(1e-6, 10).description(), "[Double 1e-06...10 (inclusive)]");
  EXPECT_EQ(Pattern::real(0, std::numeric_limits<double>::max()).description(),
            "[Double 0...MAX_DOUBLE (inclusive)]");
  EXPECT_EQ(Pattern::integer(1).description(), "[Integer range 1...2147483647 (inclusive)]");
  EXPECT_EQ(Pattern::flag().description(), "[Bool]");
  EXPECT_EQ(Pattern::choice("a|b").description(), "[Selection a|b ]");
  EXPECT_EQ(Pattern::text().description(), "[Anything]");
}

TEST(ParameterTable, ValuesAreTheBitsOfTheSameLiteral) {
  EXPECT_EQ(time_step_of("subsection Run\n set Time step = 0.1\nend\n"), 0.1);
  EXPECT_EQ(time_step_of("subsection Run\n set Time step = 2.5e-3\nend\n"), 2.5e-3);
  EXPECT_EQ(time_step_of("subsection Run\n set Time step = 0.0333333333333\nend\n"),
            0.0333333333333);
  // Unset: the default, read from its text the same way.
  EXPECT_EQ(time_step_of(""), 0.1);
}

TEST(ParameterTable, ReadsTheGrammarOfAPrmFile) {
  ParameterTable t = small_table();
  t.parse("# a scene\n"
          "SUBSECTION Run\n"
          "\tSET Time step = 0.05   # a comment\n"
          "  set Output directory = a b \\\n"
          "      c\n"
          "  set Max steps = 7\n"
          "  set Snapshots = false\n"
          "END\n"
          "subsection   Target  \n"
          "  set Type=spring mass\n"
          "end\n",
          "s.prm");
  t.enter("Run");
  EXPECT_EQ(t.real("Time step"), 0.05);
  EXPECT_EQ(t.text("Output directory"), "a b c"); // the backslash joins the next line
  EXPECT_EQ(t.integer("Max steps"), 7);
  EXPECT_FALSE(t.flag("Snapshots"));
  t.leave();
  t.enter("Target");
  EXPECT_EQ(t.text("Type"), "spring mass");
}

TEST(ParameterTable, RefusalsNameTheLineTheEntryTheValueAndWhatIsAllowed) {
  struct Case {
    std::string text;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {"subsection Run\n\n  set Time step = 11\nend\n",
       {"Line <3>", "s.prm", "Run/Time step", "<11>", "[Double 1e-06...10 (inclusive)]"}},
      {"subsection Run\n  set Tme step = 1\nend\n", {"Line <2>", "<Tme step>", "Time step"}},
      // Spaces inside a name are part of it, as in deal.II.
      {"subsection Run\n  set Time  step = 1\nend\n", {"Line <2>", "<Time  step>"}},
      {"subsection Rn\nend\n", {"Line <1>", "<Rn>", "Run, Target"}},
      {"subsection Run\n  set Time step = 1\n", {"subsection Run is never closed"}},
      {"end\n", {"Line <1>", "no subsection to leave"}},
      {"subsection Run\n  end now\nend\n", {"Line <2>", "text after 'end'"}},
      {"subsection Run\n  set Time step 1\nend\n", {"Line <2>", "no '='"}},
      {"subsection Run\n  Time step = 1\nend\n", {"Line <2>", "could not be parsed"}},
      {"set Time step = 1\n", {"Line <1>", "outside a subsection"}},
      {"subsection Run\nsubsection Target\nend\nend\n", {"Line <2>", "one level"}},
      {"subsection Target\n  set Type = plane\nend\n",
       {"Target/Type", "<plane>", "rigid plane|spring mass|plate"}}};
  for (const Case& c : cases) {
    const std::string m = refusal(c.text);
    ASSERT_FALSE(m.empty()) << c.text;
    for (const std::string& s : c.says)
      EXPECT_NE(m.find(s), std::string::npos) << "'" << m << "' lacks '" << s << "'";
  }
}

TEST(ParameterTable, TheDocumentedListingReadsBackToTheDefaults) {
  const std::string listing = small_table().documented();
  // Sections and entries in deal.II's order (sorted by name), each entry after its pattern.
  EXPECT_LT(listing.find("subsection Run"), listing.find("subsection Target"));
  EXPECT_LT(listing.find("set Max steps"), listing.find("set Output directory"));
  EXPECT_NE(listing.find("# allowed: [Bool]\n  set Snapshots = true\n"), std::string::npos);
  ParameterTable t = small_table();
  t.parse(listing, "listing.prm");
  t.enter("Target");
  EXPECT_EQ(t.text("Type"), "rigid plane");
}

} // namespace
} // namespace softimpact::coupling
