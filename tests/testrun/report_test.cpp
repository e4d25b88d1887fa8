// The printed lines and summaries, and JUnit XML that a CI parser reads back with the counts,
// failure messages and errors of each file.
#include "testrun/report.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

namespace plexus::testrun {
namespace {

AssertionResult Result(bool passed, int line, std::string measurement) {
  AssertionResult result;
  result.spec = {
      .kind = AssertionKind::kValue, .where = {"a.test.xml", line}, .topic = "y", .field = "value"};
  result.passed = passed;
  result.subject = "y.value";
  result.measurement = std::move(measurement);
  result.expected = "1 ± 0.1";
  return result;
}

std::vector<TestOutcome> Outcomes() {
  TestOutcome ran{.file = "a.test.xml", .name = "a"};
  ran.results = {Result(true, 3, "value at 1 s is 1"),
                 Result(false, 4, "value at 2 s is 2 <& \"quoted\">")};
  TestOutcome broken{.file = "b.test.xml", .name = "b"};
  broken.errors = {{{"b.test.xml", 2}, "unknown element <expct_value> in <test>"}};
  return {ran, broken};
}

TEST(Report, LinesAndSummaries) {
  const auto outcomes = Outcomes();
  EXPECT_EQ(FormatResult(outcomes[0].results[0]),
            "PASS a.test.xml:3: expect_value y.value: value at 1 s is 1; expected 1 ± 0.1");
  EXPECT_EQ(FormatResult(outcomes[0].results[1]),
            "FAIL a.test.xml:4: expect_value y.value: value at 2 s is 2 <& \"quoted\">; expected "
            "1 ± 0.1");
  EXPECT_EQ(FormatSummary(outcomes[0]), "a.test.xml: 2 assertions, 1 passed, 1 failed");
  EXPECT_EQ(FormatSummary(outcomes[1]), "b.test.xml: error, not run: 1 problem");
  EXPECT_FALSE(outcomes[0].passed());
  EXPECT_FALSE(outcomes[1].passed());
}

TEST(Report, JUnitIsWellFormedAndCountsEveryCase) {
  const std::string xml = JUnitXml(Outcomes());
  tinyxml2::XMLDocument document;
  ASSERT_EQ(document.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << xml;
  const tinyxml2::XMLElement* suites = document.RootElement();
  ASSERT_STREQ(suites->Name(), "testsuites");
  EXPECT_EQ(suites->IntAttribute("tests"), 3);
  EXPECT_EQ(suites->IntAttribute("failures"), 1);
  EXPECT_EQ(suites->IntAttribute("errors"), 1);

  const tinyxml2::XMLElement* a = suites->FirstChildElement("testsuite");
  ASSERT_NE(a, nullptr);
  EXPECT_STREQ(a->Attribute("name"), "a");
  EXPECT_STREQ(a->Attribute("file"), "a.test.xml");
  EXPECT_EQ(a->IntAttribute("tests"), 2);
  const tinyxml2::XMLElement* passed = a->FirstChildElement("testcase");
  EXPECT_STREQ(passed->Attribute("name"), "line 3: expect_value y.value");
  EXPECT_EQ(passed->FirstChildElement("failure"), nullptr);
  const tinyxml2::XMLElement* failed = passed->NextSiblingElement("testcase");
  ASSERT_NE(failed->FirstChildElement("failure"), nullptr);
  EXPECT_STREQ(failed->FirstChildElement("failure")->Attribute("message"),
               "expect_value y.value: value at 2 s is 2 <& \"quoted\">; expected 1 ± 0.1");
  EXPECT_EQ(failed->IntAttribute("line"), 4);

  const tinyxml2::XMLElement* b = a->NextSiblingElement("testsuite");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->IntAttribute("errors"), 1);
  const tinyxml2::XMLElement* error = b->FirstChildElement("testcase")->FirstChildElement("error");
  ASSERT_NE(error, nullptr);
  EXPECT_STREQ(error->Attribute("message"),
               "b.test.xml:2: error: unknown element <expct_value> in <test>");
}

}  // namespace
}  // namespace plexus::testrun
