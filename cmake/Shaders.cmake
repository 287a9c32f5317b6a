# Compiles GLSL compute shaders to SPIR-V at build time and embeds them as C arrays.
# glslang writes a depfile, so editing an #included header rebuilds the shaders that use it.
function(strata_add_shader target source variable)
  get_filename_component(name ${source} NAME_WE)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/generated/${name}.spv.h)
  set(depfile ${CMAKE_CURRENT_BINARY_DIR}/generated/${name}.d)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.3 -I${CMAKE_CURRENT_SOURCE_DIR}
            --depfile ${depfile} --vn ${variable} -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    MAIN_DEPENDENCY ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    DEPFILE ${depfile}
    COMMENT "glslang ${source}"
    VERBATIM)
  target_sources(${target} PRIVATE ${header})
endfunction()
