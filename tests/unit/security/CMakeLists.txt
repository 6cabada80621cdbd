# Issue 13: no shell entry point in the tracked sources (tests/ excepted).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME security.no_shell_in_sources
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_no_shell_in_sources.py)
