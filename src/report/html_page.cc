#include "report/html_page.h"

namespace halfcar {

namespace report_assets {
extern const char kScript[];
extern const char kStyle[];
}  // namespace report_assets

void AppendHtmlEscaped(std::string& out, std::string_view text) {
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
}

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  AppendHtmlEscaped(out, text);
  return out;
}

std::string ScriptSafe(std::string_view json) {
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && i + 2 < json.size() && json[i + 1] == '\x80' &&
               (json[i + 2] == '\xa8' || json[i + 2] == '\xa9')) {
      out += json[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string ScriptJson(const nlohmann::json& value) {
  // Invalid UTF-8 (a file name, a reason) becomes U+FFFD rather than an exception.
  return ScriptSafe(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::string RenderHtmlPage(const HtmlPage& page, const ChartLibrary& library) {
  std::string html;
  size_t size = page.body.size() + page.data.size() + 16384;
  for (const auto& s : library.scripts) size += s.text.size() + s.license.size() + 64;
  html.reserve(size);
  html +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      // Nothing may be fetched, framed or connected to: the page is its own whole world.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; font-src data:; "
      "connect-src 'none'; frame-src 'none'; form-action 'none'; base-uri 'none'\">\n"
      "<meta name=\"generator\" content=\"halfcar\">\n<title>";
  AppendHtmlEscaped(html, page.title);
  html += "</title>\n<style>\n";
  html += report_assets::kStyle;
  html += "</style>\n</head>\n<body>\n<main>\n";
  html += page.body;
  html += "\n</main>\n<script type=\"application/json\" id=\"halfcar-data\">";
  html += page.data;
  html += "</script>\n";
  for (const auto& s : library.scripts) {
    html += "<!-- " + s.name + " " + s.version + ", inlined; its license:\n";
    std::string license = s.license;
    for (size_t at = 0; (at = license.find("--", at)) != std::string::npos;) license.replace(at, 2, "- -");
    html += license;
    html += "\n-->\n<script>\n";
    html += s.text;
    html += "\n</script>\n";
  }
  html += "<script>\n";
  html += report_assets::kScript;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace halfcar
