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

}  // namespace socnav
