# Test-only Vulkan layers (docs/copy-engine.md): the queue-family shim, which presents lavapipe's one
# queue family as a compute family plus a transfer-only family, and the fault layer built from the same
# source, which drops the transfer family's release barriers so that a test can show validation catching
# it. Both are explicit layers; their manifests are generated next to the libraries, and
# tests/copy_engine_env.sh puts them in the loader's path and in order around the validation layer.
foreach(layer queue_family_shim drop_release)
  add_library(VkLayer_strata_${layer} MODULE queue_family_shim.cpp)
  target_link_libraries(VkLayer_strata_${layer} PRIVATE Vulkan::Headers)
  set_target_properties(VkLayer_strata_${layer} PROPERTIES CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(STRATA_LAYER_NAME VK_LAYER_STRATA_${layer})
  set(STRATA_LAYER_LIBRARY $<TARGET_FILE_NAME:VkLayer_strata_${layer}>)
  if(layer STREQUAL queue_family_shim)
    set(STRATA_LAYER_DESCRIPTION "Strata tests: one queue family presented as compute plus transfer-only")
  else()
    target_compile_definitions(VkLayer_strata_${layer} PRIVATE STRATA_QFSHIM_DROP_RELEASE)
    set(STRATA_LAYER_DESCRIPTION "Strata tests: drops release barriers from queue family 1 (fault injection)")
  endif()
  configure_file(layer.json.in ${CMAKE_CURRENT_BINARY_DIR}/${layer}.json.in @ONLY)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/VkLayer_strata_${layer}.json
       INPUT ${CMAKE_CURRENT_BINARY_DIR}/${layer}.json.in)
endforeach()
