#pragma once
// A self-contained HTML page: every script, style and datum inlined, so that the file opens
// offline from file:// and makes no request at all. Its Content-Security-Policy forbids any
// connection, frame or external resource, and the charting library runs without eval (Vega's
// expression interpreter), so not even a stray URL in a spec can reach the network.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "report/chart_library.h"

namespace halfcar {

// `text` with &, <, >, " and ' as character references, for element text and attributes.
std::string HtmlEscape(std::string_view text);
// Appends HtmlEscape(text) to `out`.
void AppendHtmlEscaped(std::string& out, std::string_view text);

// JSON text that may stand inside a <script> element: "<", ">" and "&" as \u escapes, so that
// no string in it can close the element or open a comment; U+2028 and U+2029 escaped too.
std::string ScriptJson(const nlohmann::json& value);
// The same for JSON text already written (e.g. a table assembled piece by piece).
std::string ScriptSafe(std::string_view json_text);

struct HtmlPage {
  std::string title;   // <title>, also the first heading's text
  std::string body;    // the HTML inside <main>, written by the caller (escaped where needed)
  // The page's data (charts, tables), JSON text already ScriptSafe: read by the page's script
  // from <script type="application/json" id="halfcar-data">.
  std::string data = "{}";
};

// The whole document: the page's style, `page.body`, its data, the charting library's
// scripts with their licenses, and the page's own script (report/html/report.js), which draws
// the charts and makes the tables sortable and filterable.
std::string RenderHtmlPage(const HtmlPage& page, const ChartLibrary& library);

}  // namespace halfcar
