// SPDX-License-Identifier: MIT
// Draws an experiment's figures: /usr/bin/python3 with Debian's matplotlib runs
// plot_experiment.py on the figure data the experiment wrote (figure CSVs in its folder).
#pragma once

#include <string>

#include "experiment.hpp"

namespace petmoco::experiment {

/// Draws figure `kind` (a function of plot_experiment.py) from the CSV files in the context's
/// folder into `png` (file name in that folder). Returns the PNG's name, or "" when it could not
/// be drawn (plots off, no python/matplotlib, a plotting error), with a note in the report.
std::string plot(Context& context, const std::string& kind, const std::string& png);

}  // namespace petmoco::experiment
