#pragma once
// Reading a spec file: a regular file of at most kMaxSpecBytes, read without blocking
// (a FIFO with no writer, /dev/zero or /dev/urandom as a spec hung the tool or ate the
// memory), its UTF-8 byte order mark dropped (it was stored in spec_json, where SQLite's
// json_extract then failed).
#include <cstddef>
#include <string>

namespace rheo {

// 16 MiB: a spec of 100 000 points written out one by one is about 10 MiB.
inline constexpr std::size_t kMaxSpecBytes = 16u << 20;

// The text of the spec file at `path` without a leading byte order mark. InputError
// ("spec", path, why) when it does not exist, is a directory, is not a regular file (a
// device, FIFO or socket), is larger than kMaxSpecBytes, or cannot be opened or read.
std::string read_spec_file(const std::string& path);

}  // namespace rheo
