#include "store/row_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/printable_text.h"
#include "common/input_error.h"

namespace rheo {
namespace {

bool is_number(const QueryValue& value) {
  return std::holds_alternative<std::int64_t>(value) || std::holds_alternative<double>(value);
}

// Plain text of a value; empty for NULL.
std::string text_of(const QueryValue& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) return fmt::format("{}", *d);
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return "";
}

// Characters on screen, counting a UTF-8 sequence as one.
std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

// Keeps a cell on one line so the columns stay aligned, and no byte of it (ESC) reaches
// the terminal as a control sequence.
std::string one_line(const std::string& text) {
  return printable_text(text, std::numeric_limits<std::size_t>::max());
}

std::string format_table(const QueryResult& result) {
  const std::size_t n = result.columns.size();
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> width(n, 0);
  std::vector<bool> numeric(n, true);  // every non-NULL value is a number
  for (std::size_t c = 0; c < n; ++c) width[c] = display_width(result.columns[c]);
  for (const auto& row : result.rows) {
    std::vector<std::string> line;
    for (std::size_t c = 0; c < n; ++c) {
      const QueryValue& value = row[c];
      if (!std::holds_alternative<std::monostate>(value) && !is_number(value)) {
        numeric[c] = false;
      }
      line.push_back(std::holds_alternative<std::monostate>(value) ? "NULL"
                                                                   : one_line(text_of(value)));
      width[c] = std::max(width[c], display_width(line.back()));
    }
    cells.push_back(std::move(line));
  }
  std::string out;
  const auto append_line = [&](const std::vector<std::string>& line) {
    std::string text;
    for (std::size_t c = 0; c < n; ++c) {
      const std::string pad(width[c] - display_width(line[c]), ' ');
      if (c > 0) text += "  ";
      text += numeric[c] ? pad + line[c] : line[c] + pad;
    }
    text.erase(text.find_last_not_of(' ') + 1);
    out += text + "\n";
  };
  append_line(result.columns);
  std::vector<std::string> rule;
  for (std::size_t c = 0; c < n; ++c) rule.emplace_back(width[c], '-');
  append_line(rule);
  for (const auto& line : cells) append_line(line);
  return out;
}

std::string csv_field(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string format_csv(const QueryResult& result) {
  std::string out;
  const auto append_line = [&](const auto& values, auto to_text) {
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (c > 0) out += ',';
      out += csv_field(to_text(values[c]));
    }
    out += '\n';
  };
  append_line(result.columns, [](const std::string& name) { return name; });
  for (const auto& row : result.rows) append_line(row, text_of);
  return out;
}

std::string format_json(const QueryResult& result) {
  auto rows = nlohmann::ordered_json::array();
  for (const auto& row : result.rows) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < result.columns.size(); ++c) {
      const QueryValue& value = row[c];
      nlohmann::ordered_json& field = object[result.columns[c]];
      if (const auto* i = std::get_if<std::int64_t>(&value)) field = *i;
      else if (const auto* d = std::get_if<double>(&value)) {
        if (std::isfinite(*d)) field = *d;
      } else if (const auto* s = std::get_if<std::string>(&value)) field = *s;
    }
    rows.push_back(std::move(object));
  }
  return rows.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace

RowFormat parse_row_format(std::string_view text) {
  if (text == "table") return RowFormat::table;
  if (text == "csv") return RowFormat::csv;
  if (text == "json") return RowFormat::json;
  throw InputError("--format", std::string(text), "expected table, csv or json");
}

std::string format_rows(const QueryResult& result, RowFormat format) {
  switch (format) {
    case RowFormat::csv: return format_csv(result);
    case RowFormat::json: return format_json(result);
    case RowFormat::table: break;
  }
  return format_table(result);
}

std::string format_rows(const QueryResult& result, std::string_view format) {
  return format_rows(result, parse_row_format(format));
}

}  // namespace rheo
