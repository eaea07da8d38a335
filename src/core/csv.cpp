#include "socnav/core/csv.h"

#include <cmath>
#include <sstream>

#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav {

void write_numbers_csv(const std::string& path, const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows) {
  std::ostringstream out;
  out.precision(9);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n';
  for (const std::vector<double>& row : rows) {
    if (row.size() != columns.size()) {
      throw Error(path + ": a row of " + std::to_string(row.size()) + " values for " + std::to_string(columns.size()) +
                  " columns");
    }
    for (std::size_t i = 0; i < row.size(); ++i) {
      out << (i ? "," : "");
      if (std::isfinite(row[i])) out << row[i];
    }
    out << '\n';
  }
  write_file_atomically(path, out.str());
}

namespace {

/// The fields of one CSV line ("" quotes a quote inside a quoted field, and the quotes
/// around a field are not part of it); false when a quoted field is not closed.
bool split_fields(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += line[++i];
      } else {
        quoted = !quoted;
      }
    } else if (line[i] == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += line[i];
    }
  }
  return !quoted;
}

}  // namespace

std::vector<std::vector<std::string>> read_csv_table(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw Error(path + ": not a CSV table (no header line)");
  std::vector<std::vector<std::string>> table(1);
  split_fields(line, table.front());
  const std::size_t columns = table.front().size();
  std::vector<std::string> fields;
  for (long number = 2; std::getline(in, line); ++number) {
    const bool closed = split_fields(line, fields);
    if (!closed || fields.size() != columns) {
      throw Error(path + ": line " + std::to_string(number) + " has " +
                  (!closed ? std::string("an unclosed quote") : std::to_string(fields.size()) + " fields") +
                  " where the header has " + std::to_string(columns));
    }
    table.push_back(fields);
  }
  return table;
}

void check_csv_table(const std::string& path) { read_csv_table(path); }

}  // namespace socnav
