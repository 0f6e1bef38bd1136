// Draws an experiment's curves.png, or a fidelity report's scatter, with tools/plot.py (Debian's
// /usr/bin/python3 and matplotlib). The script is found through $LFGEN_PLOT_SCRIPT, the
// installed share/lfgen/plot.py beside the binary, or the source tree.
#pragma once

#include <string>

namespace lfgen::cli {

// Throws lfgen::Error when the script or Python is missing or the script fails.
void draw_curves(const std::string& experiment_dir, const std::string& png_path);
// LF against HF steps to threshold per task (censored runs hollow, at their budget) and, with
// transfer pairs, LF against HF cost per pair, from DIR/fidelity.json.
void draw_fidelity_scatter(const std::string& fidelity_dir, const std::string& png_path);

}  // namespace lfgen::cli
