#include "src/io/csv_rows.hpp"
#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace mpcflow::io {
std::string pad_csv_rows(const std::string& rows, const std::string& header) {
  const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  const auto want = fields(header);
  std::istringstream in(rows);
  std::string out, line;
  while (std::getline(in, line)) {
    const auto have = fields(line);
    if (have > want)
      throw std::runtime_error("time series row with " + std::to_string(have) + " columns, more than the " +
                               std::to_string(want) + " this mpcflow writes (" + header + ")");
    out += line + std::string(size_t(want - have), ',') + '\n';
  }
  return out;
}
}  // namespace mpcflow::io
