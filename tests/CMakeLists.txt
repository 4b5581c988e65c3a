find_package(GTest REQUIRED)
include(GoogleTest)

# unit: fast, analytic answers; physics: short simulations with measured quantities.
foreach(kind unit physics)
  file(GLOB ${kind}_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*.cpp)
  if(${kind}_SOURCES)
    add_executable(${kind}_tests ${${kind}_SOURCES})
    target_link_libraries(${kind}_tests PRIVATE vibrochute_engine GTest::gtest_main)
    target_compile_definitions(${kind}_tests PRIVATE
      VIBROCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      VIBROCHUTE_BINARY="$<TARGET_FILE:vibrochute>")
    add_dependencies(${kind}_tests vibrochute)
    gtest_discover_tests(${kind}_tests PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
