#pragma once
// The data of a figure: from a planned campaign's finished run files, the gnuplot-ready tables its
// script reads (figures/data/<tier>/<fig>/): per case <series>-<k>.ts.dat (v̄_x(t)), a cases.dat
// index of every case's parameters and scalar results, snapshot.dat (grains of the first case's
// final state), and figure.gp with the variables the script needs (tier, counts).
#include <string>

#include "campaign/plan.hpp"

namespace vibrochute {

void write_figure_data(const Plan& plan, const std::string& dir);

}  // namespace vibrochute
