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

}  // namespace socnav
