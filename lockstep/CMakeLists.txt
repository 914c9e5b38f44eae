add_executable(lockstep main.cc)
target_link_libraries(lockstep PRIVATE common)
