# The shaders' SPIR-V, embedded (strata_shaders). The GLSL headers here are also compiled as C++ (see
# optics.h): the optical model, the rays and the ray caster's bindings are one text for both sides.
add_library(strata_shaders STATIC embedded_shaders.cpp)
set_target_properties(strata_shaders PROPERTIES EXPORT_NAME shaders POSITION_INDEPENDENT_CODE ON)
strata_add_shader(strata_shaders ray_cast.comp ray_cast_spv)
strata_add_shader(strata_shaders sampling_loop.comp sampling_loop_spv)
strata_add_shader(strata_shaders composite.comp composite_spv)
target_include_directories(strata_shaders PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(strata_shaders PUBLIC glm::glm)
set_property(GLOBAL APPEND PROPERTY STRATA_LIBRARIES strata_shaders)
