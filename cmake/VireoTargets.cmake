# Project-wide compile settings live on an interface target, not in global flags, so that
# every Vireo target gets them and third-party code does not.
add_library(vireo_options INTERFACE)
target_compile_options(vireo_options INTERFACE -Wall -Wextra -Wpedantic)
if(VIREO_WERROR)
  target_compile_options(vireo_options INTERFACE -Werror)
endif()
if(VIREO_SANITIZE)
  target_compile_options(vireo_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(vireo_options INTERFACE -fsanitize=address,undefined)
endif()
if(VIREO_FUZZ)
  # Coverage feedback comes from the code under test, not only from a target's own file: every
  # Vireo library is built with the fuzzer's instrumentation (without its main), under ASan+UBSan.
  target_compile_options(vireo_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                 -fno-sanitize-recover=undefined
                                                 -fno-omit-frame-pointer)
  target_link_options(vireo_options INTERFACE -fsanitize=address,undefined)
endif()
if(VIREO_TSAN)
  target_compile_options(vireo_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(vireo_options INTERFACE -fsanitize=thread)
endif()

# vireo_library(NAME folder SOURCES ... DEPS ...): one folder = one library target vireo::NAME.
function(vireo_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(vireo_${name} STATIC ${ARG_SOURCES})
  add_library(vireo::${name} ALIAS vireo_${name})
  # Headers are included as "<folder>/<file>.h" from the parent of the library's folder.
  get_filename_component(parent "${CMAKE_CURRENT_SOURCE_DIR}" DIRECTORY)
  target_include_directories(vireo_${name} PUBLIC "${parent}")
  target_link_libraries(vireo_${name} PUBLIC ${ARG_DEPS} PRIVATE vireo_options ${ARG_PRIVATE_DEPS})
endfunction()

# vireo_executable(NAME SOURCES ... DEPS ...): a thin main over the libraries.
function(vireo_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vireo_options ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE VIREO_VERSION="${PROJECT_VERSION}")
endfunction()
