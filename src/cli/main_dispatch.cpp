#include <cstdio>

#include "cli/commands.h"

namespace rheo::cli {
int main(int, char**) {
  std::puts("rheo-campaign: not yet");
  return 0;
}
}  // namespace rheo::cli
