add_executable(comm_probe main.cc)
target_link_libraries(comm_probe PRIVATE common)
