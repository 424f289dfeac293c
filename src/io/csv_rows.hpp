#pragma once
// Rows of a CSV time series kept in a checkpoint: a run resumed by a newer mpcflow, whose table
// has more columns, pads the old rows with empty fields, so that the file stays rectangular.
#include <string>

namespace mpcflow::io {
// `rows` (newline-terminated lines, no header) with every line padded to the column count of
// `header`; a line with more fields than the header throws std::runtime_error (a checkpoint of
// a newer mpcflow).
std::string pad_csv_rows(const std::string& rows, const std::string& header);
}  // namespace mpcflow::io
