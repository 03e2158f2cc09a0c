# Warnings and sanitizers, set per target in one place.
function(sketchnav_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor
                                           -Wcast-align -Woverloaded-virtual)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wshadow=local)
  endif()
  if(SKETCHNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SKETCHNAV_SANITIZE)
    # float-cast-overflow is not part of GCC's `undefined` group (it is of Clang's): a double
    # beyond an integer's range cast to it, which hostile coordinates and options produce.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow
                                             -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined,float-cast-overflow)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow)
  endif()
  if(SKETCHNAV_BUILD_FUZZERS)
    # Coverage for libFuzzer in every target (the fuzz executables add -fsanitize=fuzzer when
    # linking), with the sanitizers that turn silent memory errors and UB into findings.
    # -fno-sanitize=vptr: CGAL's arrangement iterators downcast list nodes to the face type by
    # design, which Clang's vptr check reports on every DXF.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-sanitize=vptr -fno-sanitize-recover=undefined
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Declares a library module: lib/<name>/ becomes target sketchnav_<name>, alias sketchnav::<name>.
# `cmake --install` puts its library and lib/<name>/include/ under the prefix and exports it as
# sketchnav::<name> (sketchnavConfig.cmake), unless NO_INSTALL (test fixtures).
function(sketchnav_add_module name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sketchnav_${name} ${ARG_SOURCES})
  add_library(sketchnav::${name} ALIAS sketchnav_${name})
  set_target_properties(sketchnav_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(sketchnav_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sketchnav_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_features(sketchnav_${name} PUBLIC cxx_std_17)
  sketchnav_set_warnings(sketchnav_${name})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS sketchnav_${name} EXPORT sketchnavTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# Link options of an executable, for a short start: only the shared libraries it uses become
# NEEDED (Debian's GCC passes --as-needed by default, Clang and other toolchains do not), and the
# GNU hash table shortens every symbol lookup of the dynamic loader.
function(sketchnav_set_lean_linking target)
  target_link_options(${target} PRIVATE -Wl,--as-needed -Wl,-O1 -Wl,--hash-style=gnu)
endfunction()
