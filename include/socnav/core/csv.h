#pragma once
/// @file
/// Tables of numbers as CSV files (a training run's metrics.csv).

#include <string>
#include <vector>

namespace socnav {

/// Writes `columns` as the header and one line per row, atomically: 9 significant digits,
/// a value that is not finite (NaN: not measured) left empty. Every row must have one
/// value per column.
void write_numbers_csv(const std::string& path, const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows);

/// Checks that `path` is a CSV table: a header, then rows of as many fields each (a quoted
/// field may hold commas). Throws socnav::Error naming the file and the first line that is
/// not one.
void check_csv_table(const std::string& path);

/// The table `check_csv_table` checks: the header's fields, then each row's (unquoted).
std::vector<std::vector<std::string>> read_csv_table(const std::string& path);

}  // namespace socnav
