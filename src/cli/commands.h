#pragma once
// Entry point of the command line; one file per command under src/cli/.
namespace rheo::cli {
int main(int argc, char** argv);
}
