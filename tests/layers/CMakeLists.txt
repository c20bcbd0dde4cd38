# Every include points down the layers of docs/architecture.md.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME layers/includes_point_down COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py
                                                   ${PROJECT_SOURCE_DIR})
endif()
