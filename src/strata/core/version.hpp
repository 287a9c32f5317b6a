#pragma once
// The engine's version, as the CMake package states it (find_package(Strata 0.2)).
#include <string>

namespace strata {

// "MAJOR.MINOR.PATCH" of the library linked, which may differ from the headers compiled against only
// if an application mixes installs. Any thread.
std::string version();

}  // namespace strata
