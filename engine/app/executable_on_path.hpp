#pragma once
// Where a program is found, as a shell would find it: the first `name` on $PATH that this process may
// execute. The LAMMPS engine (app/lammps_run.cpp) looks for lmp and mpirun here, the parity tests too.
#include <string>

namespace vibrochute {

// The path of the first executable `name` in $PATH's folders (an empty entry is the current folder);
// empty when there is none.
std::string executable_on_path(const std::string& name);

}  // namespace vibrochute
