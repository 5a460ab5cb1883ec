#pragma once
// point.json of a point's folder: the canonical point JSON (spec/point_hash.h), the text
// the point's hash is of. The runner and `render` write it, the worker reads it back.
#include <filesystem>

#include "spec/dimensionless_point.h"

namespace rheo {

// Writes dir/point.json; throws std::runtime_error naming the file when it cannot.
void write_point_file(const std::filesystem::path& dir, const DimensionlessPoint& point);

// The point of dir/point.json. Throws std::runtime_error when it is missing or malformed.
DimensionlessPoint read_point_file(const std::filesystem::path& dir);

}  // namespace rheo
