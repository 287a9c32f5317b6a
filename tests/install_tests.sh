#!/usr/bin/env bash
# The installed package as another project sees it: `cmake --install` into a temporary prefix, the
# examples copied outside the repository and built there with find_package(Strata 0.2) against that
# prefix alone (never the build tree), then run: a borrowed array to an EXR, compositing with
# strata::compositor (which must pull in no Vulkan, netCDF or NIfTI library), and a frame on 2 MPI ranks.
# Usage: install_tests.sh BUILD_DIR SOURCE_DIR STRATA
set -uo pipefail
build="$1" source="$2" strata="$3"
source "$source/tests/check_helpers.sh"

prefix="$work/prefix"
check "cmake --install" cmake --install "$build" --prefix "$prefix"
check "strata.hpp installed" test -f "$prefix/include/strata/strata.hpp"
check "shader headers installed" test -f "$prefix/include/strata/shaders/optics.h"
check "config installed" test -f "$prefix/lib/cmake/Strata/StrataConfig.cmake"
check "version file installed" test -f "$prefix/lib/cmake/Strata/StrataConfigVersion.cmake"

cp -r "$source/examples" "$work/project"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# The build's own compiler flags (a sanitizer build's libraries need the sanitizer at link time too).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
check "examples configure against the prefix" cmake -S "$work/project" -B "$work/project/build" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DCMAKE_CXX_COMPILER="$(cache_value CMAKE_CXX_COMPILER)" -DCMAKE_CXX_FLAGS="$(cache_value CMAKE_CXX_FLAGS)" \
  -DCMAKE_EXE_LINKER_FLAGS="$(cache_value CMAKE_EXE_LINKER_FLAGS)"
check "examples build" cmake --build "$work/project/build" -j2
check "the package is the prefix's, not the build tree's" \
  grep -q "Strata_DIR:PATH=$prefix/lib/cmake/Strata" "$work/project/build/CMakeCache.txt"
sed 's/find_package(Strata 0.2 REQUIRED)/find_package(Strata 0.3 REQUIRED)/' "$work/project/CMakeLists.txt" > "$work/v03.txt"
mkdir -p "$work/v03src" && cp "$work/project"/*.cpp "$work/v03src/" && cp "$work/v03.txt" "$work/v03src/CMakeLists.txt"
check "find_package(Strata 0.3) fails on 0.2" bash -c "! cmake -S '$work/v03src' -B '$work/v03src/build' \
  -DCMAKE_PREFIX_PATH='$prefix' >/dev/null 2>&1"

bin="$work/project/build"
no_libraries() {  # no_libraries BINARY PATTERN: no NEEDED entry of the binary matches
  ! readelf -d "$1" | grep NEEDED | grep -qiE "$2"
}
check "composite_layers runs" "$bin/composite_layers"
check "composite_layers needs no Vulkan, netCDF or NIfTI" no_libraries "$bin/composite_layers" "vulkan|netcdf|nifti|znz|OpenEXR|png"
check "render_array needs Vulkan (the check can fail)" bash -c "readelf -d '$bin/render_array' | grep NEEDED | grep -q vulkan"
check "render_array runs" bash -c "cd '$work' && '$bin/render_array' '$work/array.exr'"
check "render_array wrote a finite image" "$strata" compare "$work/array.exr" "$work/array.exr"
mpi=(mpirun --allow-run-as-root --oversubscribe)
check "render_ranks runs on 2 ranks" "${mpi[@]}" -np 2 "$bin/render_ranks" "$work/ranks.exr"
check "render_ranks wrote a finite image" "$strata" compare "$work/ranks.exr" "$work/ranks.exr"

echo "install_tests: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
