#pragma once
// The command line: one file per command under src/cli/, dispatched by main_dispatch.cpp.
namespace rheo::cli {
int main(int argc, char** argv);
int worker_main(int argc, char** argv);
}  // namespace rheo::cli
