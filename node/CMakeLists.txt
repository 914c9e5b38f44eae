add_executable(node main.cc)
target_link_libraries(node PRIVATE common)
