#pragma once
// Output files named on the command line (--plot, --csv): checked before any work is done,
// so that a figure that cannot be written does not cost a fit or leave half a result.
#include <string>

namespace rheo::cli {

// Throws InputError naming `option` and `path` when the file cannot be written: its folder
// is missing or not a folder, the path is a folder or another non-regular file (a FIFO, a
// device), or the folder or an existing file is not writable (a read-only mount).
void check_output_file(const char* option, const std::string& path);

}  // namespace rheo::cli
