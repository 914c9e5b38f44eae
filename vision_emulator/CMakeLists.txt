add_executable(vision_emulator main.cc)
target_link_libraries(vision_emulator PRIVATE common)
