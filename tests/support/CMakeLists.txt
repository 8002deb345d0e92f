# Test-only helpers. hil_test_alloc_counter must be linked into an executable (it replaces the global
# allocation functions), so it is an OBJECT library.
add_library(hil_test_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(hil_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_library(hil_test_process process.cpp)
target_include_directories(hil_test_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_test_process PUBLIC hil_rt)
hil_warnings(hil_test_process)

# Interposes the pthread lock functions (see lock_counter.hpp); OBJECT for the same reason.
add_library(hil_test_lock_counter OBJECT lock_counter.cpp)
target_include_directories(hil_test_lock_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_test_lock_counter PUBLIC ${CMAKE_DL_LIBS})

# Header-only fakes (fake_clock.hpp).
add_library(hil_test_fakes INTERFACE)
target_include_directories(hil_test_fakes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_test_fakes INTERFACE hil_rt)
