#pragma once
// Files of a run directory are written to a temporary name and renamed into place, so an
// interrupted run never leaves a half-written file under the final name.
#include <string>

namespace mpcflow::io {
void write_file_atomic(const std::string& path, const std::string& content);
}  // namespace mpcflow::io
