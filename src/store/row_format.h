#pragma once
// Prints query rows for `rheo-campaign query --format table|csv|json`.
//   table: aligned columns (numbers right-aligned), NULL shown as NULL;
//   csv:   RFC 4180 (quoted when needed, quotes doubled), header row, NULL as empty field,
//          "\n" line ends;
//   json:  an array of objects in column order, NULL and non-finite numbers as null.
// Numbers are printed in the shortest form that reads back to the same double.
#include <string>
#include <string_view>

#include "store/query_result.h"

namespace rheo {

enum class RowFormat { table, csv, json };

// InputError("--format", text, ...) for anything but table, csv, json.
RowFormat parse_row_format(std::string_view text);

std::string format_rows(const QueryResult& result, RowFormat format);
std::string format_rows(const QueryResult& result, std::string_view format);

}  // namespace rheo
