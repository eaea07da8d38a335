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

/// The fields of one CSV line ("" quotes a quote inside a quoted field), or -1 when a
/// quoted field is not closed.
long field_count(const std::string& line) {
  long fields = 1;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (line[i] == ',' && !quoted) {
      ++fields;
    }
  }
  return quoted ? -1 : fields;
}

}  // namespace

void check_csv_table(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw Error(path + ": not a CSV table (no header line)");
  const long columns = field_count(line);
  for (long number = 2; std::getline(in, line); ++number) {
    const long fields = field_count(line);
    if (fields != columns) {
      throw Error(path + ": line " + std::to_string(number) + " has " +
                  (fields < 0 ? std::string("an unclosed quote") : std::to_string(fields) + " fields") +
                  " where the header has " + std::to_string(columns));
    }
  }
}

}  // namespace socnav
