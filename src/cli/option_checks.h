#pragma once
// Checks of numeric command-line options, with messages a user can read (CLI11's own
// PositiveNumber prints the largest double in full, 300 digits), and the bound of --jobs.
#include <CLI/CLI.hpp>

#include <string>

namespace rheo::cli {

// The option's value is a finite number > 0 (positive) or >= 0 (non_negative).
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// `jobs` points of `ranks` ranks each, bounded by the cores this process may run on
// (sched_getaffinity: a Slurm allocation's, not the node's): more only slows every point
// down. Prints a warning when it lowers `jobs`.
int bounded_jobs(int jobs, int ranks, const char* option);

// Whether name is one of app's subcommands.
bool is_command(const CLI::App& app, const std::string& name);

// "unknown command 'rnu'; did you mean 'run'?; the commands are ..."
std::string unknown_command_message(const CLI::App& app, const std::string& name);

}  // namespace rheo::cli
