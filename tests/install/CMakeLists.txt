# install.consumer: `cmake --install` of this build into a staged prefix, then the consumer shown
# in README.md ("Using the libraries": its CMakeLists.txt and route.cpp) configured with
# find_package(sketchnav), built and run on the six-rooms sample (run_consumer.cmake).
set(consumer_flags "")
if(SKETCHNAV_SANITIZE)
  # The installed static libraries are instrumented: the consumer links the sanitizer runtimes.
  set(consumer_flags "-fsanitize=address,undefined,float-cast-overflow")
endif()
set(consumer_launcher "")
if(SKETCHNAV_CCACHE)
  set(consumer_launcher ${SKETCHNAV_CCACHE})
endif()
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 "-DCXX_FLAGS=${consumer_flags}" "-DLAUNCHER=${consumer_launcher}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 300)
