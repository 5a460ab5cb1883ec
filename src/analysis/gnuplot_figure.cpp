#include "analysis/gnuplot_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace rheo::analysis {
namespace fs = std::filesystem;
namespace {

// POSIX shell single quoting, for the few paths that reach std::system.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void write_file(const fs::path& path, const std::string& content) {
  std::ofstream out(path);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string gnuplot_terminal_for(const fs::path& output) {
  const std::string ext = lower_extension(output);
  if (ext == ".png")
    return "set terminal pngcairo enhanced color size 1200,900 font 'Helvetica,22' "
           "linewidth 2 rounded";
  if (ext == ".svg")
    return "set terminal svg enhanced size 1200,900 dynamic font 'Helvetica,22' "
           "linewidth 2 rounded background rgb 'white'";
  if (ext == ".pdf")
    return "set terminal pdfcairo enhanced color size 6in,4.5in font 'Helvetica,11' "
           "linewidth 1.5 rounded";
  throw std::invalid_argument("plot file must end in .png, .svg or .pdf: " + output.string());
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "'";
}

GnuplotFigure::GnuplotFigure(fs::path output, fs::path sources_dir) : output_(std::move(output)) {
  gnuplot_terminal_for(output_);  // reject an unknown extension before doing any work
  const std::string name = output_.string();
  if (name.find_first_of("\n\r") != std::string::npos)
    throw std::invalid_argument("plot file name contains a line break");
  if (!sources_dir.empty()) {
    dir_ = std::move(sources_dir);
    keep_ = true;
    fs::create_directories(dir_);
    return;
  }
  std::string pattern = (fs::temp_directory_path() / "rheo-plot-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory");
  dir_ = pattern;
}

GnuplotFigure::~GnuplotFigure() {
  if (!keep_) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

std::string GnuplotFigure::data(const std::string& name, const std::string& content) {
  const fs::path path = dir_ / name;
  write_file(path, content);
  return gnuplot_quote(path.string());
}

void GnuplotFigure::render(const std::string& body) {
  std::ostringstream script;
  script << "set encoding utf8\n"
         << gnuplot_terminal_for(output_) << "\n"
         << "set output " << gnuplot_quote(fs::absolute(output_).string()) << "\n"
         << body << "\nunset output\n";
  const fs::path script_path = dir_ / "figure.gp";
  const fs::path log_path = dir_ / "gnuplot.log";
  write_file(script_path, script.str());

  std::error_code ec;
  fs::remove(output_, ec);
  const std::string command = "gnuplot " + shell_quote(script_path.string()) + " > " +
                              shell_quote(log_path.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log_in(log_path);
  std::stringstream log;
  log << log_in.rdbuf();
  if (status != 0 || !fs::exists(output_) || fs::file_size(output_) == 0) {
    throw std::runtime_error(fmt::format("gnuplot failed for {} (status {}): {}",
                                         output_.string(), status, log.str()));
  }
}

}  // namespace rheo::analysis
