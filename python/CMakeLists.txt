# The `strata` Python package: the pure-Python half (strata/__init__.py) and the compiled module
# strata._strata, built with nanobind against the engine's installed API (<strata/...>). Built when
# STRATA_PYTHON is on: by scripts/setup.sh into build/python/strata (with its tests in ctest), and by
# `pip install .` through scikit-build-core (pyproject.toml) into a wheel.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_strata NB_STATIC src/module.cpp src/arrays.cpp src/scenes.cpp src/scene_renderer.cpp)
target_link_libraries(_strata PRIVATE strata::strata)

set(package_dir ${CMAKE_BINARY_DIR}/python/strata)
set_target_properties(_strata PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
add_custom_command(OUTPUT ${package_dir}/__init__.py
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/strata/__init__.py ${package_dir}/__init__.py
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/strata/__init__.py)
add_custom_target(strata_python_package ALL DEPENDS ${package_dir}/__init__.py)
add_dependencies(_strata strata_python_package)

if(SKBUILD)
  install(TARGETS _strata LIBRARY DESTINATION strata)
  install(FILES strata/__init__.py DESTINATION strata)
endif()
