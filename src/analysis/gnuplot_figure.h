#pragma once
// One figure rendered by gnuplot: data files and a script in a private directory, the
// terminal chosen from the output extension, gnuplot run on paths we generated only.
#include <filesystem>
#include <string>

namespace rheo::analysis {

bool gnuplot_available();

// "set terminal ..." for .png (pngcairo 1200x900), .svg and .pdf; std::invalid_argument
// for any other extension.
std::string gnuplot_terminal_for(const std::filesystem::path& output);

// A gnuplot single-quoted string literal: the only escape is '' for '.
std::string gnuplot_quote(const std::string& text);

class GnuplotFigure {
 public:
  // sources_dir empty: a temporary directory, removed afterwards; otherwise the script
  // (figure.gp) and data are written there and kept, for hand-tuning a figure.
  explicit GnuplotFigure(std::filesystem::path output, std::filesystem::path sources_dir = {});
  ~GnuplotFigure();
  GnuplotFigure(const GnuplotFigure&) = delete;
  GnuplotFigure& operator=(const GnuplotFigure&) = delete;

  // Writes a data file and returns its path as a quoted gnuplot string.
  std::string data(const std::string& name, const std::string& content);
  // Prepends terminal and output to `body`, runs gnuplot; throws std::runtime_error with
  // gnuplot's messages when it fails or leaves no (or an empty) output file.
  void render(const std::string& body);

 private:
  std::filesystem::path output_;
  std::filesystem::path dir_;
  bool keep_ = false;
};

}  // namespace rheo::analysis
