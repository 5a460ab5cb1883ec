#pragma once
// The whole text of a file in one allocation of its size: logs are read back after every
// point, and a stringstream copy of a 100-KB log (grown by doubling, then copied out)
// faulted in three times its pages, a sixth of the orchestrator's page faults per point.
#include <filesystem>
#include <string>

namespace rheo {

// Empty when the file is missing or unreadable.
std::string read_file_text(const std::filesystem::path& path);

// Writes `text` as the whole file (created or truncated); std::runtime_error naming the
// path and the system's reason when it cannot be opened or written (a full disk, a name
// too long, a read-only folder): an unchecked write fails later, and misleadingly.
void write_file_text(const std::filesystem::path& path, const std::string& text);

}  // namespace rheo
