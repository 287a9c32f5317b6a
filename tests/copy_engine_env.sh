# Sourced: the environment that runs Strata on lavapipe as if the GPU had a copy engine
# (docs/copy-engine.md). $1: the build directory. The layers are explicit, found through VK_LAYER_PATH.
# Strata enables STRATA_LAYERS_BELOW_VALIDATION after VK_LAYER_KHRONOS_validation (nearer the driver);
# the loader puts VK_INSTANCE_LAYERS above every layer the application enables. The chain:
#   app -> [VK_LAYER_STRATA_drop_release when STRATA_DROP_RELEASE=1] -> validation -> queue-family shim -> lavapipe
# so validation sees two families and checks ownership transfers as on a GPU with a copy engine.
strata_layer_dir="$(cd "$1/tools/queue_family_shim" && pwd)"
export VK_LAYER_PATH="$strata_layer_dir:/usr/share/vulkan/explicit_layer.d"
export STRATA_LAYERS_BELOW_VALIDATION=VK_LAYER_STRATA_queue_family_shim
if [ "${STRATA_DROP_RELEASE:-0}" = 1 ]; then export VK_INSTANCE_LAYERS=VK_LAYER_STRATA_drop_release; fi
export STRATA_VALIDATION=1
