#include <gtest/gtest.h>

#include "xml_scan.hpp"

namespace quadmpc::dds::security {
namespace {

TEST(XmlScan, AcceptsAWellFormedDocumentWithDeclarationAndComments) {
  const char* xml =
      "<?xml version=\"1.0\"?>\n<!-- a <comment> -->\n<dds a=\"1\">\n  <x>text</x>\n  <y/>\n"
      "</dds>\n";
  EXPECT_EQ(xmlProblem(xml), "");
}

TEST(XmlScan, NamesWhatIsWrongAndWhere) {
  EXPECT_NE(xmlProblem("<a>\n<b>\n</a>").find("</a> on line 3 closes <b>"), std::string::npos);
  EXPECT_NE(xmlProblem("<a>\n<b></b>").find("<a> is never closed"), std::string::npos);
  EXPECT_NE(xmlProblem("<a></a>\n<b></b>").find("second root element <b> on line 2"),
            std::string::npos);
  EXPECT_NE(xmlProblem("stray <a></a>").find("text outside the root element on line 1"),
            std::string::npos);
  EXPECT_NE(xmlProblem("<a>\n<!-- open").find("comment opened on line 2"), std::string::npos);
  EXPECT_NE(xmlProblem("<a\n").find("tag opened on line 1"), std::string::npos);
  EXPECT_EQ(xmlProblem(""), "no root element");
}

TEST(XmlScan, FindsTheTextOfTheFirstElementOfAName) {
  const char* xml = "<g><subject_name> CN=/robot </subject_name><subject_name>x</subject_name></g>";
  EXPECT_EQ(xmlElementText(xml, "subject_name").value_or("?"), "CN=/robot");
  EXPECT_FALSE(xmlElementText(xml, "not_after").has_value());
}

}  // namespace
}  // namespace quadmpc::dds::security
