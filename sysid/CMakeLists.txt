add_executable(sysid main.cc)
target_link_libraries(sysid PRIVATE common)
