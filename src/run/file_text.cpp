#include "run/file_text.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rheo {

std::string read_file_text(const std::filesystem::path& path) {
  std::string text;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return text;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) text.reserve(size + 1);
  char buffer[1 << 16];
  std::size_t n;
  // Until end of file, not just `size`: a log may still grow while it is read.
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) text.append(buffer, n);
  std::fclose(file);
  return text;
}

void write_file_text(const std::filesystem::path& path, const std::string& text) {
  const auto fail = [&](int error) {
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(error));
  };
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) fail(errno);
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int write_error = errno;
  if (std::fclose(file) != 0) fail(errno);  // a delayed write error shows here
  if (!written) fail(write_error);
}

}  // namespace rheo
