# hil_plant_registry: one entry per plant (name, plant id, default preset, loader, reference
# controller, judged quantity). The apps pick plants only through it.
add_library(hil_plant_registry src/registry.cpp)
target_include_directories(hil_plant_registry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_plant_registry PUBLIC hil_plant hil_fw_core)
hil_warnings(hil_plant_registry)
