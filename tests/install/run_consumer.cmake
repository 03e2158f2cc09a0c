# cmake -P script of the test install.consumer (tests/install/CMakeLists.txt). Installs BUILD_DIR
# into WORK_DIR/prefix, writes the ```cmake and ```cpp blocks of README.md's section "Using the
# libraries" (blocks without a backquote) as WORK_DIR/src/CMakeLists.txt and route.cpp,
# configures and builds them against the prefix (CXX_COMPILER, BUILD_TYPE, CXX_FLAGS, LAUNCHER
# as the build's) and runs the program on samples/six-rooms/six-rooms.yaml: it must exit 0 and
# print the route r3, r2, r1, r4.

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

file(READ ${SOURCE_DIR}/README.md readme)
string(FIND "${readme}" "\n## Using the libraries\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md has no section \"## Using the libraries\"")
endif()
string(SUBSTRING "${readme}" ${at} -1 section)
foreach(lang cmake cpp)
  if(NOT section MATCHES "\n```${lang}\n([^`]*)```")
    message(FATAL_ERROR "README.md, \"Using the libraries\": no ```${lang} block")
  endif()
  set(block_${lang} "${CMAKE_MATCH_1}")
endforeach()
file(WRITE ${WORK_DIR}/src/CMakeLists.txt "${block_cmake}")
file(WRITE ${WORK_DIR}/src/route.cpp "${block_cpp}")

# The build's flags (sanitizers) reach the consumer as a user's environment would give them:
# CMake takes CXXFLAGS and LDFLAGS as its initial compile and link flags.
set(configure ${CMAKE_COMMAND} -E env "CXXFLAGS=${CXX_FLAGS}" "LDFLAGS=${CXX_FLAGS}"
    ${CMAKE_COMMAND} -S ${WORK_DIR}/src -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
if(LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the consumer" ${configure})
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("the consumer" ${WORK_DIR}/build/route ${SOURCE_DIR}/samples/six-rooms/six-rooms.yaml)
if(NOT run_output MATCHES "^route r3, r2, r1, r4: ")
  message(FATAL_ERROR "the consumer printed \"${run_output}\", not the route r3, r2, r1, r4")
endif()
message(STATUS "consumer: ${run_output}")
