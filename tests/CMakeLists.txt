include(GoogleTest)
# Each component's tests live in their own folder.
add_subdirectory(rt)
add_subdirectory(plant_emulator)
add_subdirectory(dut_link)
add_subdirectory(monitor)
add_subdirectory(firmware)
add_subdirectory(e2e)
