# The shaders' SPIR-V, embedded. The GLSL headers here are also compiled as C++ (see optics.h),
# so this folder is an include directory of the engine too.
add_library(strata_shaders STATIC embedded_shaders.cpp)
strata_add_shader(strata_shaders ray_cast.comp ray_cast_spv)
strata_add_shader(strata_shaders sampling_loop.comp sampling_loop_spv)
strata_add_shader(strata_shaders composite.comp composite_spv)
target_include_directories(strata_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(strata_shaders PUBLIC glm::glm)
