add_executable(plant_sim main.cc)
target_link_libraries(plant_sim PRIVATE common)
