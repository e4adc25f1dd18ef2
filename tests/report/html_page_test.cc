// The self-contained page: escaping, script-safe JSON, what the page holds and does not.
#include "report/html_page.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

ChartLibrary FakeLibrary() {
  ChartLibrary library;
  library.scripts.push_back({"vega", "1.2.3", "var vega = {};", "Copyright -- someone"});
  return library;
}

TEST(HtmlPage, EscapesTextForElementsAndAttributes) {
  EXPECT_EQ(HtmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(HtmlEscape("plain 1.5 m/s²"), "plain 1.5 m/s²");
}

TEST(HtmlPage, JsonInAScriptCannotCloseItAndReadsBackTheSame) {
  const nlohmann::json value = {{"reason", "</script><!-- & \u2028 done"}, {"x", 1e-05}};
  const std::string text = ScriptJson(value);
  EXPECT_EQ(text.find('<'), std::string::npos) << text;
  EXPECT_EQ(text.find('>'), std::string::npos) << text;
  EXPECT_EQ(text.find('&'), std::string::npos) << text;
  EXPECT_EQ(text.find("\xe2\x80\xa8"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text), value);
}

TEST(HtmlPage, InvalidUtf8BecomesAReplacementCharacterNotAnException) {
  const std::string text = ScriptJson(nlohmann::json{{"file", std::string("bad\xff")}});
  EXPECT_NE(text.find("\xef\xbf\xbd"), std::string::npos) << text;
}

TEST(HtmlPage, ThePageInlinesEverythingAndForbidsEveryConnection) {
  HtmlPage page{"study <1>", "<p>body</p>", ScriptJson({{"charts", nlohmann::json::array()}})};
  const std::string html = RenderHtmlPage(page, FakeLibrary());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>study &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
  EXPECT_NE(html.find("connect-src 'none'"), std::string::npos);
  EXPECT_NE(html.find("var vega = {};"), std::string::npos);
  EXPECT_NE(html.find("<p>body</p>"), std::string::npos);
  EXPECT_NE(html.find("<script type=\"application/json\" id=\"halfcar-data\">{\"charts\":[]}</script>"),
            std::string::npos);
  // Nothing is loaded from anywhere: no src or href attribute but in-page anchors, no @import.
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // The license stays a comment: its "--" cannot end it early.
  EXPECT_NE(html.find("Copyright - - someone"), std::string::npos);
}

}  // namespace
}  // namespace halfcar
