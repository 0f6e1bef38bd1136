// Draws an experiment's curves.png with tools/plot.py (Debian's /usr/bin/python3 and
// matplotlib). The script is found through $LFGEN_PLOT_SCRIPT, the installed share/lfgen/plot.py
// beside the binary, or the source tree.
#pragma once

#include <string>

namespace lfgen::cli {

// Throws lfgen::Error when the script or Python is missing or the script fails.
void draw_curves(const std::string& experiment_dir, const std::string& png_path);

}  // namespace lfgen::cli
