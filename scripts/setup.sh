# Shared by scripts/demo, scripts/test and scripts/make-images: install the Debian packages that are missing, then
# configure and build into build/. Sourced, not run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(
  cmake ninja-build g++ pkg-config
  mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers glslang-tools
  libglm-dev libglfw3-dev libopenexr-dev libgtest-dev
  xvfb xdotool  # the viewer's tests: a virtual X display, and keys and clicks sent to the window
  nlohmann-json3-dev libcli11-dev libpng-dev
  libopenmpi-dev openmpi-bin
  zlib1g-dev libnifti2-dev libnetcdf-dev netcdf-bin
  libgdcm-dev dcm2niix  # DICOM, and the independent converter its tests check against
  libimgui-dev  # the viewer's overlay (Dear ImGui with its GLFW and Vulkan backends compiled in)
  clang libclang-rt-14-dev
)
# A script that sources this one may name more packages first (scripts/make-images: its converters).
packages+=(${setup_extra_packages[@]+"${setup_extra_packages[@]}"})

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The Python module's build tools and test runner (python/requirements.txt, pinned) come from PyPI
# into a virtual environment of the build's own, never into the system's Python.
python_env=build/python-env
if ! cmp -s python/requirements.txt "$python_env/requirements.txt"; then
  echo "setup: installing python/requirements.txt into $python_env"
  mkdir -p build
  python3 -m venv "$python_env"
  "$python_env/bin/python" -m pip install -q --disable-pip-version-check -r python/requirements.txt
  cp python/requirements.txt "$python_env/requirements.txt"
fi
if ! cmp -s tests/data-requirements.txt "$python_env/data-requirements.txt"; then
  echo "setup: installing tests/data-requirements.txt (test data) into $python_env"
  "$python_env/bin/python" -m pip install -q --disable-pip-version-check --require-hashes --no-deps \
    -r tests/data-requirements.txt
  cp tests/data-requirements.txt "$python_env/data-requirements.txt"
fi

if [ ! -f build/build.ninja ] || ! grep -q '^STRATA_PYTHON:BOOL=ON' build/CMakeCache.txt; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRATA_PYTHON=ON \
        -DPython_EXECUTABLE="$PWD/$python_env/bin/python" >/dev/null
fi
cmake --build build
