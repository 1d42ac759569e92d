# Compiler flags shared by every neuroshard target, collected on one interface target.
add_library(neuroshard_flags INTERFACE)
target_compile_options(neuroshard_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unused-parameter>)
if(NEUROSHARD_NATIVE)
  # The hot loops are written to auto-vectorise; the native instruction set decides how wide.
  target_compile_options(neuroshard_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
endif()
if(NEUROSHARD_SANITIZE)
  target_compile_options(neuroshard_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(neuroshard_flags INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS neuroshard_flags EXPORT neuroshardTargets)
